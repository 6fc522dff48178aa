/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The walk over the centres (§3.2-§5), private to the library: the state of a fan, of a
 * batch and of a thread, and the class FanWalk whose steps are defined in fan_walk.cpp
 * (the batches in parallel, their merge) and fan_walk_fans.cpp (one batch, fan by fan).
 */

#pragma once

#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/surface/triangle_selection_record.h>

#include "triangle_fan.h"

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace walk {
using Triangle = std::array<index_t, 3>;
using WalkPositions = LargeVector<std::uint32_t>;

/** Scratch space of one fan under construction, reused from fan to fan. */
struct FanWorkspace {
  explicit FanWorkspace (const FanParameters& parameters) : fan (parameters) {}
  TriangleFan fan;
  std::vector<Neighbor> neighbors;
  Indices search_indices;
  std::vector<float> search_sqr_distances;
  bool searched_far = false;     ///< the fan searched up to the insertion limit
  bool has_earlier_twin = false; ///< the centre has an exact copy of a smaller index
  FanMeshStatistics* statistics = nullptr; ///< of the batch being meshed
};

/** What the walk knows of the points of a batch, to tell whether one may still be a
 * centre (§3.2); by slot: the point's position in the walk less the batch's first. */
struct CenterRecord {
  explicit CenterRecord (std::size_t n)
  : edges (n, 0), umbrella (n, 0.0f), near_sparse (n, 0), is_center (n, 0)
  {}
  std::vector<std::int32_t> edges;       ///< edges that fans gave it
  std::vector<float> umbrella;           ///< angle its fans' triangles cover there
  std::vector<std::uint8_t> near_sparse; ///< in a fan that searched far
  std::vector<std::uint8_t> is_center;   ///< a centre already
};

/** One thread's state while it meshes batches; the record is reset batch by batch. */
struct BatchState {
  BatchState (std::size_t batch_points, const FanParameters& parameters)
  : record (batch_points), workspace (parameters)
  {}
  CenterRecord record;
  TriangleSelectionRecord selection;
  FanWorkspace workspace;
  /// per cloud index: its position in the walk
  const WalkPositions* position_of = nullptr;
  /// the batch being meshed: walk[begin, begin + size)
  std::size_t begin = 0, size = 0;
  /// walk steps of all batches, for the progress
  std::atomic<std::size_t>* steps_done = nullptr;
  std::size_t total_steps = 0;
  bool reports_progress = false;      ///< the thread that runs reconstruct ()
  TriangleList* duplicates = nullptr; ///< the batch's duplicates, when wanted

  /** The slot of \a point in the record, or none when it is not in the batch. */
  inline std::size_t
  slotOf (index_t point) const
  {
    const std::size_t slot =
        static_cast<std::size_t> ((*position_of)[point]) - begin; // wraps below begin
    return (slot < size ? slot : none);
  }
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
};

/** One walk: the parameters, the cloud's positions and the search, for the steps below.
 * The steps of a fan are inline: defined in fan_walk_fans.cpp, their only user, and
 * compiled into meshBatch there. */
class FanWalk {
public:
  FanWalk (const FanWalkParameters& parameters,
           const PointPositions& positions,
           const NeighborSearch& search)
  : parameters_ (parameters), positions_ (positions), search_ (search)
  {}

  /** §3.2-§5 over the batches of the walk, in parallel, then mergeBatches. */
  template <typename TriangleOutput>
  void
  run (const Indices& walk,
       TriangleOutput& triangles,
       FanMeshStatistics& statistics) const;

private:
  /** §3.2-§5 for one batch (walk[begin, end)): walk its points, build a fan at each
   * point still eligible as a centre, and keep the triangles the Triangle Selection
   * Record accepts. */
  void
  meshBatch (const Indices& walk,
             std::size_t begin,
             std::size_t end,
             BatchState& state,
             TriangleList& triangles) const;

  /** Concatenate the batches' triangles in batch order, dropping the duplicates between
   * batches (only a triangle with a vertex outside its batch can have one) and summing
   * the statistics. */
  template <typename TriangleOutput>
  void
  mergeBatches (const WalkPositions& position_of,
                std::size_t batch_points,
                std::vector<TriangleList>& batches,
                const std::vector<FanMeshStatistics>& batch_statistics,
                TriangleOutput& triangles,
                FanMeshStatistics& statistics) const;

  /** §3.2: whether the point in \a slot may still be a centre: the paper's edge count,
   * and in the umbrella pass of closed_umbrella also an open umbrella or a sparse
   * neighbourhood. */
  inline bool
  isCenterCandidate (const CenterRecord& record,
                     std::size_t slot,
                     bool umbrella_pass) const;

  /** §3.2: count the edges the fan just built gives its neighbours in the batch. */
  inline void
  recordEdges (BatchState& state) const;

  /** §3.3: the \a count nearest neighbours of \a center (itself excluded) with their
   * offsets, sorted by (distance, index) whatever order the search returns. Exact
   * copies of a point count once, as the copy of the smallest index (the search is
   * widened for the copies left out), so that no two triangles of the mesh lie on the
   * same three positions; copies of the centre are left out, and whether one has a
   * smaller index is kept in the workspace. */
  inline void
  searchNeighbors (index_t center, int count, FanWorkspace& workspace) const;

  /** §3.4-§4.3 for one centre: organise, remesh, adjust neighbours, rebuild the plane,
   * mark the boundary. \return false when no fan could be built. */
  inline bool
  buildFan (index_t center, FanWorkspace& workspace) const;

  /** §5: offer the fan's triangles to the Triangle Selection Record; keep the accepted
   * ones and add their corner angles to the umbrellas of their vertices in the batch.
   */
  inline void
  selectTriangles (index_t center, BatchState& state, TriangleList& triangles) const;

  const FanWalkParameters& parameters_;
  const PointPositions& positions_;
  const NeighborSearch& search_;
};
} // namespace walk
} // namespace fan_mesh
} // namespace pcl
