/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The walk over the centres (§3.2-§5), independent of the point type: what
 * FanMeshReconstruction hands to the compiled library (src/fan_walk.cpp), which keeps
 * the walk's state to itself.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/fan_mesh/triangle_merge.h>
#include <pcl/surface/fan_mesh_statistics.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>
#include <pcl/Vertices.h>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief How a wide vertex angle is filled from further neighbours (§4.3). */
enum class InsertionRule : std::uint8_t {
  regular_split, ///< the paper: the nearest candidate that splits the angle into two
                 ///< regular ones
  empty_circle   ///< the local Delaunay choice, repeated across the gap (see
                 ///< TriangleFan::adjustNeighbors)
};

/** \brief When a point stops being a centre (§3.2). */
enum class CenterRule {
  edge_count,     ///< the paper: once fans gave it the centre-use limit (K-2) of edges
  closed_umbrella ///< edge_count, then a second walk where umbrellas are still open or
                  ///< next to a sparse patch
};

/** \brief The angle bounds and switches of the local remeshing (§4), in radians. */
struct FanParameters {
  /// a vertex angle below is dropped (§4.2)
  float min_angle = static_cast<float> (M_PI / 6.0);
  /// a vertex angle above is split (§4.3)
  float max_angle = static_cast<float> (3.0 * M_PI / 4.0);
  /// an inserted neighbour's angle to the plane
  float max_elevation = static_cast<float> (M_PI / 4.0);
  bool sharp_edge_rebuild = true; ///< §4.3: retry with the largest-eigenvalue plane
  InsertionRule insertion_rule = InsertionRule::empty_circle;
};

/** \brief Everything the walk is told (FanMeshReconstruction's setters document each).
 */
struct FanWalkParameters {
  FanParameters fan;
  int k = 8;
  int insertion_limit = 200;
  int center_use_limit = 0; ///< 0: K-2
  CenterRule center_rule = CenterRule::closed_umbrella;
  float umbrella_closure = 1.2f;
  bool use_tsr = true;
  bool skip_overlaps = false;
  unsigned int threads = 0;             ///< 0: all cores
  std::size_t points_per_batch = 0;     ///< the walk's batch size, > 0
  std::function<void (float)> progress; ///< empty for none
  /// when set: every fan triangle the Triangle Selection Record of its batch found a
  /// duplicate of, in walk order (how many fans proposed a triangle: its votes)
  TriangleList* duplicates = nullptr;
};

/** \brief The positions of a cloud's points without a copy: x, y and z are the first
 * three floats of every PCL point type with xyz (PCL_ADD_POINT4D), one point every
 * stride bytes. */
class PointPositions {
public:
  template <typename PointT>
  explicit PointPositions (const pcl::PointCloud<PointT>& cloud)
  : first_ (cloud.empty() ? nullptr
                          : reinterpret_cast<const std::uint8_t*> (&cloud[0].x))
  , stride_ (sizeof (PointT))
  , size_ (cloud.size())
  {}

  inline Eigen::Map<const Eigen::Vector3f>
  operator[] (index_t point) const
  {
    return (Eigen::Map<const Eigen::Vector3f> (reinterpret_cast<const float*> (
        first_ + static_cast<std::size_t> (point) * stride_)));
  }

  inline std::size_t
  size () const
  {
    return (size_);
  }

private:
  const std::uint8_t* first_;
  std::size_t stride_;
  std::size_t size_;
};

/** \brief The k nearest neighbours of a point of the cloud, by its cloud index: how the
 * walk asks the search it is given (a pcl::search::Search of the point type). */
class NeighborSearch {
public:
  virtual ~NeighborSearch() = default;

  /** \brief The \a k nearest points to point \a point (itself among them), as
   * pcl::search::Search::nearestKSearch returns them. */
  virtual int
  nearestKSearch (index_t point,
                  int k,
                  Indices& indices,
                  std::vector<float>& sqr_distances) const = 0;
};

/** \brief §3.2-§5 over the batches of \a walk (cloud indices in walk order; the walk is
 * cut into batches of parameters.points_per_batch consecutive points, meshed in
 * parallel and merged in batch order): the fans' triangles that the Triangle Selection
 * Record keeps, into \a triangles (what it held is overwritten). The fans' figures are
 * added to \a statistics. The triangles depend on the batch size, never on the thread
 * count. */
PCL_FAN_MESH_EXPORTS void
walkFans (const FanWalkParameters& parameters,
          const PointPositions& positions,
          const NeighborSearch& search,
          const Indices& walk,
          TriangleList& triangles,
          FanMeshStatistics& statistics);

/** \brief As walkFans into a TriangleList, into pcl::Vertices (prepared by prepareRoom
 * or not). */
PCL_FAN_MESH_EXPORTS void
walkFans (const FanWalkParameters& parameters,
          const PointPositions& positions,
          const NeighborSearch& search,
          const Indices& walk,
          std::vector<pcl::Vertices>& triangles,
          FanMeshStatistics& statistics);

/** \brief \a indices (finite points of \a positions) in Morton (Z-order) of their
 * positions in their bounding box, equal codes (coincident points only) by index: a
 * spatial order, cache friendly for work that visits each point's neighbours, and
 * independent of the input order's quirks. O(n) (radix sort). With \a copies, the
 * points that are copies of another (the same position as a point of a smaller index)
 * are left out of the order, and \a copies is set to their number. */
PCL_FAN_MESH_EXPORTS Indices
mortonOrder (const PointPositions& positions,
             const Indices& indices,
             std::size_t* copies = nullptr);
} // namespace fan_mesh
} // namespace pcl
