/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The way round of the components of a mesh made in pieces (pcl_fan_mesh_tiles): each
 * piece's triangles come in parts (a component of the piece's mesh), written as the
 * piece ran them; the parts are linked across the seams, each link saying whether the
 * two parts run the same way, and once all are written each component is turned by the
 * rule the in-memory mesh follows (pcl::fan_mesh::buildManifoldMesh).
 */

#pragma once

#include <pcl/fan_mesh/orientation_figures.h>
#include <pcl/fan_mesh/orientation_forest.h>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace fan_mesh_tools {
/** \brief A part's figures for the orientation rule. */
using PartFigures = pcl::fan_mesh::manifold::OrientationFigures;

/** \brief The parts, and the components the links make of them, each part knowing
 * whether it runs against its component (an orientation forest over the parts). */
class PartOrientation {
public:
  /** \brief A new part of \a figures, alone in its component. \return its number. */
  std::uint32_t
  add (const PartFigures& figures);

  /** \brief Link part \a a to part \a b, \a a running against \a b when \a against.
   * \return false when the two are one component already and run the other way
   * relative to each other (the link is then ignored). */
  bool
  link (std::uint32_t a, std::uint32_t b, bool against);

  /** \brief The root of \a part's component, and whether \a part runs against it. */
  std::pair<std::uint32_t, bool>
  find (std::uint32_t part);

  /** \brief Per part, whether it is to be turned so that its component faces as the
   * manifold mesh's components do: one that encloses a volume (its vector area under a
   * tenth of its area, as when closed) outward, any other its viewpoint. */
  std::vector<std::uint8_t>
  turns ();

  inline std::size_t
  size () const
  {
    return (figures_.size());
  }

private:
  pcl::fan_mesh::manifold::OrientationForest forest_{0};
  std::vector<PartFigures> figures_;
};
} // namespace fan_mesh_tools
