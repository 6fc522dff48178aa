/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/processing.h>
#include <pcl/PolygonMesh.h>

#include <cstddef>
#include <string>

namespace pcl {
/** \brief Removes duplicate triangles (the same vertex set in any order) and,
 * optionally, overlapping ones from any pcl::PolygonMesh with the Triangle Selection
 * Record: e.g. merged tiles of a large cloud, or the output of another reconstruction.
 * The first occurrence of a triangle is kept, with its vertex order; polygons that are
 * not triangles pass through unchanged; triangles with a repeated or out-of-range
 * vertex index are removed and counted.
 *
 * \code
 * pcl::TriangleSelectionFilter filter;
 * filter.setInputMesh (mesh);
 * pcl::PolygonMesh cleaned;
 * filter.process (cleaned);
 * \endcode
 * \ingroup surface
 */
class PCL_FAN_MESH_EXPORTS TriangleSelectionFilter : public MeshProcessing {
public:
  using Ptr = shared_ptr<TriangleSelectionFilter>;
  using ConstPtr = shared_ptr<const TriangleSelectionFilter>;

  /** \brief Also skip triangles overlapping a kept one across their first edge (§5).
   * Default off. */
  inline void
  setSkipOverlaps (bool enabled)
  {
    skip_overlaps_ = enabled;
  }
  inline bool
  getSkipOverlaps () const
  {
    return (skip_overlaps_);
  }

  /** \brief Duplicates removed by the last process (). */
  inline std::size_t
  getDuplicatesRemoved () const
  {
    return (duplicates_removed_);
  }
  /** \brief Overlapping triangles skipped by the last process (). */
  inline std::size_t
  getOverlapsSkipped () const
  {
    return (overlaps_skipped_);
  }
  /** \brief Triangles with a repeated or out-of-range vertex removed by the last
   * process (). */
  inline std::size_t
  getInvalidRemoved () const
  {
    return (invalid_removed_);
  }

protected:
  void
  performProcessing (pcl::PolygonMesh& output) override;
  std::string
  getClassName () const override
  {
    return ("TriangleSelectionFilter");
  }

private:
  bool skip_overlaps_{false};
  std::size_t duplicates_removed_{0};
  std::size_t overlaps_skipped_{0};
  std::size_t invalid_removed_{0};
};
} // namespace pcl
