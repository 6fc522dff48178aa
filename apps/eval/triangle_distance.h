/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Exact distance of points to a triangle set, for the mesh metrics and the tests.
 */

#pragma once

#include <Eigen/Core>

#include "eval/triangle_soup.h"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace fan_mesh_tools {

/** \brief Exact point-to-triangle-set distance through a uniform hashed grid (cells
 * about one median edge long, wider when a few huge triangles would cover too many). A
 * triangle is registered in every cell of its bounding box that its plane crosses;
 * queries visit rings of cells until no nearer triangle can exist, so results are exact
 * for any triangle sizes. Queries still open after two rings (far from the surface)
 * visit the occupied cells by distance through a k-d tree of cell centres, built on
 * first need. Thread-safe queries; cheap to copy. Distance +inf without triangles.
 */
class TriangleDistance {
public:
  explicit TriangleDistance (const TriangleSoup& mesh);

  /** \brief Distance of p to the nearest triangle (float input, double math). */
  double
  distance (const Eigen::Vector3f& p) const;

  /** \brief True when some triangle lies within radius of p. */
  bool
  within (const Eigen::Vector3f& p, double radius) const;

private:
  struct TriangleCells;
  std::shared_ptr<const TriangleCells> cells_;
};

} // namespace fan_mesh_tools
