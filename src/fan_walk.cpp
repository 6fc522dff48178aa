/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The walk over the centres (§3.2-§5): batches of the walk meshed in parallel (each fan
 * by fan, fan_walk_fans.cpp), their triangles merged in batch order.
 */

#include <pcl/fan_mesh/thread_count.h>
#include <pcl/surface/fan_mesh/fan_walk.h>

#include "fan_walk_state.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>

namespace pcl {
namespace fan_mesh {
namespace walk {
namespace {
/** What the threads have meshed so far. */
struct FinishedBatches {
  std::atomic<std::size_t> batches{0}, points{0}, triangles{0};
  std::atomic<bool> preparing{false}; ///< a thread is making room for the output

  void
  add (std::size_t batch_points, std::size_t batch_triangles)
  {
    points += batch_points;
    triangles += batch_triangles;
    ++batches;
  }

  /** The output's size, extrapolated from the batches done to a walk of \a walk_points.
   */
  std::size_t
  expectedTriangles (std::size_t walk_points) const
  {
    const std::size_t done = points.load();
    return (done == 0
                ? 0
                : static_cast<std::size_t> (static_cast<double> (triangles.load()) /
                                            static_cast<double> (done) *
                                            static_cast<double> (walk_points)));
  }
};
} // namespace

template <typename TriangleOutput>
void
FanWalk::run (const Indices& walk,
              TriangleOutput& triangles,
              FanMeshStatistics& statistics) const
{
  const std::size_t batch_points =
      std::max<std::size_t> (parameters_.points_per_batch, 1);
  const std::size_t batches = (walk.size() + batch_points - 1) / batch_points;
  WalkPositions position_of (positions_.size(),
                             std::numeric_limits<std::uint32_t>::max());
  for (std::size_t w = 0; w < walk.size(); ++w)
    position_of[walk[w]] = static_cast<std::uint32_t> (w);
  std::vector<TriangleList> batch_triangles (batches);
  std::vector<TriangleList> batch_duplicates (parameters_.duplicates ? batches : 0);
  std::vector<FanMeshStatistics> batch_statistics (batches);
  std::atomic<std::size_t> steps_done{0};
  FinishedBatches finished;
  const std::size_t passes =
      parameters_.center_rule == CenterRule::closed_umbrella ? 2 : 1;
  // A batch's result depends on the batch alone, so any thread may mesh it: the output
  // does not depend on the thread count. Each thread keeps its own state; batches write
  // only their own slots.
  const auto meshBatches = [&] (bool reports_progress, bool shared) {
    BatchState state (std::min (walk.size(), batch_points), parameters_.fan);
    state.position_of = &position_of;
    state.steps_done = &steps_done;
    state.total_steps = passes * walk.size();
    state.reports_progress = reports_progress;
    state.selection.reserve (positions_.size(),
                             std::min (walk.size(), batch_points) * 4);
    const auto meshOne = [&] (long long b) {
      // Counted and stored in the thread's own objects, moved to the batch's slots when
      // it is done: neighbouring slots share cache lines, and threads mesh neighbouring
      // batches at the same time.
      FanMeshStatistics counted;
      TriangleList batch, duplicates;
      state.workspace.statistics = &counted;
      state.duplicates = parameters_.duplicates ? &duplicates : nullptr;
      const std::size_t begin = static_cast<std::size_t> (b) * batch_points;
      const std::size_t end = std::min (begin + batch_points, walk.size());
      meshBatch (walk, begin, end, state, batch);
      batch_statistics[b] = counted;
      batch_triangles[b].swap (batch);
      if (parameters_.duplicates)
        batch_duplicates[b].swap (duplicates);
      finished.add (end - begin, batch_triangles[b].size());
    };
    if (!shared) {
      for (long long b = 0; b < static_cast<long long> (batches); ++b)
        meshOne (b);
      return;
    }
#pragma omp for schedule(dynamic, 1) nowait
    for (long long b = 0; b < static_cast<long long> (batches); ++b)
      meshOne (b);
    // The first thread out of batches, while the others still mesh, makes room for the
    // output.
    if (!finished.preparing.exchange (true)) {
      const std::size_t expected = finished.expectedTriangles (walk.size());
      prepareRoom (triangles, expected, expected + expected / 16, [&] {
        return (finished.batches.load() < batches);
      });
    }
  };
  // One thread runs outside any OpenMP region: a search that opens regions of its own
  // per query (FLANN does) would pay for nested ones at every query.
  const int team =
      std::min<int> (threadCount (parameters_.threads),
                     static_cast<int> (std::max<std::size_t> (batches, 1)));
  if (team <= 1)
    meshBatches (true, false);
  else {
#pragma omp parallel num_threads(team)
    {
#ifdef _OPENMP
      meshBatches (omp_get_thread_num() == 0, true);
#endif
    }
  }
  if (parameters_.duplicates)
    concatenate (
        batch_duplicates, *parameters_.duplicates, threadCount (parameters_.threads));
  mergeBatches (position_of,
                batch_points,
                batch_triangles,
                batch_statistics,
                triangles,
                statistics);
}
template <typename TriangleOutput>
void
FanWalk::mergeBatches (const WalkPositions& position_of,
                       std::size_t batch_points,
                       std::vector<TriangleList>& batches,
                       const std::vector<FanMeshStatistics>& batch_statistics,
                       TriangleOutput& triangles,
                       FanMeshStatistics& statistics) const
{
  for (const FanMeshStatistics& s : batch_statistics)
    statistics += s;
  statistics.batches = batches.size();
  // Only a triangle with a vertex outside its batch can also come from another batch
  // (every triangle holds the centre of its fan): the threads find those seam
  // triangles, then Triangle Selection Records take them in batch order
  // (markRepeatedTriangles); the first of a duplicate is kept.
  const int threads = threadCount (parameters_.threads);
  std::vector<std::vector<std::uint32_t>> seam_of (batches.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long long b = 0; b < static_cast<long long> (batches.size()); ++b)
    for (std::size_t i = 0; i < batches[b].size(); ++i) {
      const Triangle& v = batches[b][i];
      const auto batch = static_cast<std::size_t> (b);
      if (position_of[v[0]] / batch_points != batch ||
          position_of[v[1]] / batch_points != batch ||
          position_of[v[2]] / batch_points != batch)
        seam_of[b].push_back (static_cast<std::uint32_t> (i));
    }
  std::vector<std::size_t> removed (batches.size(), 0);
  if (parameters_.use_tsr)
    removed = markRepeatedTriangles (batches, &seam_of, positions_.size(), threads);
  for (const std::size_t r : removed)
    statistics.seam_duplicates_removed += r;
  concatenate (batches, triangles, threads, &removed);
  if (parameters_.progress)
    parameters_.progress (1.0f);
}
} // namespace walk
} // namespace fan_mesh
} // namespace pcl

void
pcl::fan_mesh::walkFans (const FanWalkParameters& parameters,
                         const PointPositions& positions,
                         const NeighborSearch& search,
                         const Indices& walk,
                         TriangleList& triangles,
                         FanMeshStatistics& statistics)
{
  walk::FanWalk (parameters, positions, search).run (walk, triangles, statistics);
}

void
pcl::fan_mesh::walkFans (const FanWalkParameters& parameters,
                         const PointPositions& positions,
                         const NeighborSearch& search,
                         const Indices& walk,
                         std::vector<pcl::Vertices>& triangles,
                         FanMeshStatistics& statistics)
{
  walk::FanWalk (parameters, positions, search).run (walk, triangles, statistics);
}
