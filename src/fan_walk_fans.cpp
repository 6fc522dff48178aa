/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The walk of one batch (§3.2-§5), fan by fan: which points may still be centres, the
 * neighbours of a centre, its fan, and the triangles the Triangle Selection Record
 * keeps.
 */

#include <pcl/fan_mesh/nearest_ties.h>
#include <pcl/surface/triangle_selection_record.h>

#include "fan_walk_state.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pcl {
namespace fan_mesh {
namespace walk {
namespace {
/** Neighbours fetched in the first search beyond the K of the fan, for cheap
 * insertions. */
constexpr int first_search_margin = 4;
} // namespace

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
  // The centre, count neighbours and one beyond, which tells whether the count-th is
  // tied with a point the search left out; wider while the farthest point found is tied
  // with the count-th (nearest_ties.h), up to 8 times as many.
  const int limit = 8 * (count + 2);
  for (int wanted = count + 2;;) {
    search_.nearestKSearch (
        center, wanted, workspace.search_indices, workspace.search_sqr_distances);
    neighbors.clear();
    workspace.has_earlier_twin = false;
    float farthest = 0.0f;
    for (const index_t index : workspace.search_indices) {
      if (index == center)
        continue;
      if (same (index, origin)) {
        workspace.has_earlier_twin = workspace.has_earlier_twin || index < center;
        continue;
      }
      const Eigen::Vector3f offset = positions_[index] - origin;
      neighbors.push_back ({index, offset, offset.squaredNorm()});
      farthest = std::max (farthest, neighbors.back().sqr_distance);
    }
    // Distances are recomputed from the offsets and ties broken by index, so that every
    // exact search yields the same fan.
    std::sort (neighbors.begin(), neighbors.end(), nearerOrLowerIndex<Neighbor>);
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
    const std::size_t returned = workspace.search_indices.size();
    const bool enough =
        kept >= static_cast<std::size_t> (count) &&
        !tieAtCut (returned,
                   static_cast<std::size_t> (wanted),
                   farthest,
                   neighbors[static_cast<std::size_t> (count) - 1].sqr_distance);
    if (enough || returned < static_cast<std::size_t> (wanted) || wanted >= limit)
      break;
    wanted = std::min (limit,
                       kept >= static_cast<std::size_t> (count)
                           ? 2 * wanted
                           : wanted + (count - static_cast<int> (kept)));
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
    if (outcome == TriangleSelectionRecord::Outcome::duplicate && state.duplicates)
      state.duplicates->push_back (t);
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
} // namespace walk
} // namespace fan_mesh
} // namespace pcl
