/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The walk over the centres (§3.2-§5): batches of the walk meshed in parallel, fan by
 * fan, their triangles kept by the Triangle Selection Record and merged in batch order.
 */

#include <pcl/fan_mesh/thread_count.h>
#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/surface/triangle_selection_record.h>

#include "triangle_fan.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

namespace {
using namespace pcl::fan_mesh;
using pcl::FanMeshStatistics;
using pcl::index_t;
using pcl::Indices;
using pcl::TriangleSelectionRecord;
using Triangle = std::array<index_t, 3>;
using WalkPositions = LargeVector<std::uint32_t>;

/** Neighbours fetched in the first search beyond the K of the fan, for cheap
 * insertions. */
constexpr int first_search_margin = 4;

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
  bool reports_progress = false; ///< the thread that runs reconstruct ()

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

/** One walk: the parameters, the cloud's positions and the search, for the steps below.
 */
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
  bool
  isCenterCandidate (const CenterRecord& record,
                     std::size_t slot,
                     bool umbrella_pass) const;

  /** §3.2: count the edges the fan just built gives its neighbours in the batch. */
  void
  recordEdges (BatchState& state) const;

  /** §3.3: the \a count nearest neighbours of \a center (itself excluded) with their
   * offsets, sorted by (distance, index) whatever order the search returns. Exact
   * copies of a point count once, as the copy of the smallest index (the search is
   * widened for the copies left out), so that no two triangles of the mesh lie on the
   * same three positions; copies of the centre are left out, and whether one has a
   * smaller index is kept in the workspace. */
  void
  searchNeighbors (index_t center, int count, FanWorkspace& workspace) const;

  /** §3.4-§4.3 for one centre: organise, remesh, adjust neighbours, rebuild the plane,
   * mark the boundary. \return false when no fan could be built. */
  bool
  buildFan (index_t center, FanWorkspace& workspace) const;

  /** §5: offer the fan's triangles to the Triangle Selection Record; keep the accepted
   * ones and add their corner angles to the umbrellas of their vertices in the batch.
   */
  void
  selectTriangles (index_t center, BatchState& state, TriangleList& triangles) const;

  const FanWalkParameters& parameters_;
  const PointPositions& positions_;
  const NeighborSearch& search_;
};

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
      TriangleList batch;
      state.workspace.statistics = &counted;
      const std::size_t begin = static_cast<std::size_t> (b) * batch_points;
      const std::size_t end = std::min (begin + batch_points, walk.size());
      meshBatch (walk, begin, end, state, batch);
      batch_statistics[b] = counted;
      batch_triangles[b].swap (batch);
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
  mergeBatches (position_of,
                batch_points,
                batch_triangles,
                batch_statistics,
                triangles,
                statistics);
}

void
FanWalk::meshBatch (const Indices& walk,
                    std::size_t begin,
                    std::size_t end,
                    BatchState& state,
                    TriangleList& triangles) const
{
  CenterRecord& record = state.record;
  state.begin = begin;
  state.size = end - begin;
  triangles.reserve ((end - begin) * 4);
  const std::size_t passes =
      parameters_.center_rule == CenterRule::closed_umbrella ? 2 : 1;
  const std::size_t steps = passes * (end - begin);
  const std::size_t report_every = std::max<std::size_t> (state.total_steps / 100, 1);
  // closed_umbrella walks twice: the paper's rule first, then only where umbrellas are
  // still open, so that no fan is built at a point the first pass would still have
  // closed.
  for (std::size_t step = 0; step < steps; ++step) {
    const std::size_t slot = step % (end - begin);
    const index_t center = walk[begin + slot];
    if (parameters_.progress && (step + 1) % report_every == 0) {
      const std::size_t done =
          state.steps_done->fetch_add (report_every) + report_every;
      if (state.reports_progress)
        parameters_.progress (std::min (
            1.0f, static_cast<float> (done) / static_cast<float> (state.total_steps)));
    }
    if (record.is_center[slot] ||
        !isCenterCandidate (record, slot, step >= end - begin) ||
        !buildFan (center, state.workspace))
      continue;
    record.is_center[slot] = 1;
    ++state.workspace.statistics->centers;
    recordEdges (state);
    selectTriangles (center, state, triangles);
  }
  // Reset the record for the thread's next batch.
  std::fill_n (record.edges.begin(), end - begin, 0);
  std::fill_n (record.umbrella.begin(), end - begin, 0.0f);
  std::fill_n (record.near_sparse.begin(), end - begin, std::uint8_t (0));
  std::fill_n (record.is_center.begin(), end - begin, std::uint8_t (0));
  state.selection.clear();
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

bool
FanWalk::isCenterCandidate (const CenterRecord& record,
                            std::size_t slot,
                            bool umbrella_pass) const
{
  const int use_limit = parameters_.center_use_limit > 0 ? parameters_.center_use_limit
                                                         : parameters_.k - 2;
  if (record.edges[slot] < use_limit)
    return (true);
  // The umbrella pass: a point is spent only once the triangles around it close its
  // umbrella (their corner angles there sum to umbrella_closure turns: more than one,
  // since overlapping triangles of neighbouring fans count twice), and a point next to
  // a sparse patch (in a fan that had to reach far) stays a centre.
  return (umbrella_pass && (record.near_sparse[slot] ||
                            record.umbrella[slot] < static_cast<float> (2.0 * M_PI) *
                                                        parameters_.umbrella_closure));
}

void
FanWalk::recordEdges (BatchState& state) const
{
  const TriangleFan& fan = state.workspace.fan;
  for (std::size_t i = 0; i < fan.size(); ++i) {
    const std::size_t slot = state.slotOf (fan.neighborIndex (i));
    if (slot == BatchState::none)
      continue; // never a centre of this batch
    state.record.edges[slot] += static_cast<std::int32_t> (fan.edgesAt (i));
    state.record.near_sparse[slot] |= state.workspace.searched_far;
  }
}

void
FanWalk::searchNeighbors (index_t center, int count, FanWorkspace& workspace) const
{
  const Eigen::Vector3f origin = positions_[center];
  std::vector<Neighbor>& neighbors = workspace.neighbors;
  const auto same = [&] (index_t index, const Eigen::Vector3f& position) {
    return (positions_[index] == position);
  };
  // Wider while copies left out leave fewer than count, up to 8 times as many as asked
  // for.
  for (int wanted = count + 1;;) {
    search_.nearestKSearch (
        center, wanted, workspace.search_indices, workspace.search_sqr_distances);
    neighbors.clear();
    workspace.has_earlier_twin = false;
    for (const index_t index : workspace.search_indices) {
      if (index == center)
        continue;
      if (same (index, origin)) {
        workspace.has_earlier_twin = workspace.has_earlier_twin || index < center;
        continue;
      }
      const Eigen::Vector3f offset = positions_[index] - origin;
      neighbors.push_back ({index, offset, offset.squaredNorm()});
    }
    // Distances are recomputed from the offsets and ties broken by index, so that every
    // search method that finds the same neighbours yields the same fan.
    std::sort (
        neighbors.begin(), neighbors.end(), [] (const Neighbor& a, const Neighbor& b) {
          return (a.sqr_distance < b.sqr_distance ||
                  (a.sqr_distance == b.sqr_distance && a.index < b.index));
        });
    // Copies share a distance: each is dropped after the copy of a smaller index in its
    // run of ties.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < neighbors.size(); ++i) {
      bool copy = false;
      for (std::size_t j = kept;
           j-- > 0 && neighbors[j].sqr_distance == neighbors[i].sqr_distance && !copy;)
        copy = same (neighbors[j].index, positions_[neighbors[i].index]);
      if (!copy)
        neighbors[kept++] = neighbors[i];
    }
    neighbors.resize (kept);
    const bool all_found =
        workspace.search_indices.size() < static_cast<std::size_t> (wanted);
    if (kept >= static_cast<std::size_t> (count) || all_found ||
        wanted >= 8 * (count + 1))
      break;
    wanted = std::min (8 * (count + 1), wanted + (count - static_cast<int> (kept)));
  }
  if (neighbors.size() > static_cast<std::size_t> (count))
    neighbors.resize (count);
}

bool
FanWalk::buildFan (index_t center, FanWorkspace& workspace) const
{
  const int k = parameters_.k, insertion_limit = parameters_.insertion_limit;
  FanMeshStatistics& statistics = *workspace.statistics;
  TriangleFan& fan = workspace.fan;
  const std::vector<Neighbor>& neighbors = workspace.neighbors;
  searchNeighbors (
      center, std::min (k + first_search_margin, insertion_limit), workspace);
  // An exact copy of a point with a smaller index stands for this one: no second fan at
  // one place.
  if (workspace.has_earlier_twin)
    return (false);
  if (!fan.organizeNeighbors (neighbors, static_cast<std::size_t> (k)))
    return (false);
  const bool dropped = fan.remeshWithinFan();
  std::size_t inserted = 0;
  workspace.searched_far = false;
  if (fan.hasWideGap()) {
    inserted += fan.adjustNeighbors (neighbors, static_cast<std::size_t> (k));
    const std::size_t searched = neighbors.size();
    if (fan.hasWideGap() && insertion_limit > k + first_search_margin) {
      searchNeighbors (center, insertion_limit, workspace);
      workspace.searched_far = true;
      ++statistics.fans_searched_far;
      inserted +=
          fan.adjustNeighbors (neighbors, std::min (searched, neighbors.size()));
    }
  }
  const bool sharp_edge_tried = parameters_.fan.sharp_edge_rebuild && fan.hasWideGap();
  const bool sharp_edge = sharp_edge_tried && fan.rebuildPlane();
  if (sharp_edge)
    fan.remeshWithinFan();
  const bool boundary = fan.markBoundary() > 0;
  statistics.fans_dropped += dropped;
  statistics.fans_inserted += inserted > 0;
  statistics.fans_sharp_edge_tried += sharp_edge_tried;
  statistics.fans_sharp_edge += sharp_edge;
  statistics.fans_boundary += boundary;
  return (true);
}

void
FanWalk::selectTriangles (index_t center,
                          BatchState& state,
                          TriangleList& triangles) const
{
  const TriangleFan& fan = state.workspace.fan;
  FanMeshStatistics& statistics = *state.workspace.statistics;
  const auto same_side =
      [this] (index_t x, index_t y, index_t z_recorded, index_t z_new) {
        return (TriangleSelectionRecord::sameSide (
            positions_[x], positions_[y], positions_[z_recorded], positions_[z_new]));
      };
  const auto never = [] (index_t, index_t, index_t, index_t) { return (false); };
  for (std::size_t i = 0; i < fan.size(); ++i) {
    if (!fan.emits (i))
      continue;
    ++statistics.triangles_before_tsr;
    const Triangle t = fan.triangle (center, i);
    auto outcome = TriangleSelectionRecord::Outcome::inserted;
    if (parameters_.use_tsr)
      outcome = parameters_.skip_overlaps
                    ? state.selection.insert (t[0], t[1], t[2], same_side)
                    : state.selection.insert (t[0], t[1], t[2], never);
    statistics.duplicates_removed +=
        outcome == TriangleSelectionRecord::Outcome::duplicate;
    statistics.overlaps_skipped += outcome == TriangleSelectionRecord::Outcome::overlap;
    if (outcome != TriangleSelectionRecord::Outcome::inserted)
      continue;
    // Only a triangle new to the mesh adds to the umbrellas of its corners.
    const std::array<float, 3> corners = fan.cornerAngles (i);
    for (int c = 0; c < 3; ++c) {
      const std::size_t slot = state.slotOf (t[c]);
      if (slot != BatchState::none)
        state.record.umbrella[slot] += corners[c];
    }
    triangles.push_back (t);
  }
}
} // namespace

void
pcl::fan_mesh::walkFans (const FanWalkParameters& parameters,
                         const PointPositions& positions,
                         const NeighborSearch& search,
                         const Indices& walk,
                         TriangleList& triangles,
                         FanMeshStatistics& statistics)
{
  FanWalk (parameters, positions, search).run (walk, triangles, statistics);
}

void
pcl::fan_mesh::walkFans (const FanWalkParameters& parameters,
                         const PointPositions& positions,
                         const NeighborSearch& search,
                         const Indices& walk,
                         std::vector<pcl::Vertices>& triangles,
                         FanMeshStatistics& statistics)
{
  FanWalk (parameters, positions, search).run (walk, triangles, statistics);
}
