/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/fan_mesh/thread_count.h>
#include <pcl/surface/fan_mesh/near_copies.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace {
/** The neighbours of a point within the near-copy reach of it. */
class NearNeighbors {
public:
  NearNeighbors (const NeighborSearch& search, float ratio, int k)
  : search_ (search), ratio_ (ratio), k_ (k)
  {}

  /** The points within \a ratio times the distance from \a point to its k-th
   * neighbour (the farthest found, when fewer), \a point left out. */
  const Indices&
  of (index_t point)
  {
    near_.clear();
    const int found =
        search_.nearestKSearch (point, k_ + 1, neighbors_, sqr_distances_);
    if (found < 2)
      return (near_);
    const float reach = ratio_ * ratio_ * sqr_distances_[std::min (found, k_ + 1) - 1];
    for (int i = 0; i < found; ++i)
      if (neighbors_[i] != point && sqr_distances_[i] < reach)
        near_.push_back (neighbors_[i]);
    return (near_);
  }

private:
  const NeighborSearch& search_;
  float ratio_;
  int k_;
  Indices neighbors_, near_;
  std::vector<float> sqr_distances_;
};
} // namespace
} // namespace fan_mesh
} // namespace pcl

std::size_t
pcl::fan_mesh::removeNearCopies (const PointPositions& positions,
                                 const NeighborSearch& search,
                                 float ratio,
                                 int k,
                                 unsigned int threads,
                                 Indices& walk)
{
  if (!(ratio > 0.0f) || walk.size() < 2 || k < 1)
    return (0);
  // The sample first: most clouds have no near copy, and pay 1,024 searches for it.
  // Where fewer than 1 % of the sample have one (where a scan's views overlap), the
  // search for them all would cost more than they cost the walk.
  {
    constexpr std::size_t samples = 1024;
    const std::size_t step = std::max<std::size_t> (walk.size() / samples, 1);
    NearNeighbors near (search, ratio, k);
    std::size_t sampled = 0, near_ones = 0;
    for (std::size_t w = 0; w < walk.size(); w += step, ++sampled)
      near_ones += !near.of (walk[w]).empty();
    if (near_ones * 100 < sampled)
      return (0);
  }
  // Each point's near copies after it (by index), in parallel over runs of the walk.
  const int parts = threadCount (threads);
  std::vector<std::vector<std::pair<index_t, index_t>>> found (
      static_cast<std::size_t> (parts));
#pragma omp parallel for schedule(static, 1) num_threads(parts)
  for (int part = 0; part < parts; ++part) {
    NearNeighbors near (search, ratio, k);
    const std::size_t first = walk.size() * part / parts,
                      last = walk.size() * (part + 1) / parts;
    for (std::size_t w = first; w < last; ++w)
      for (const index_t other : near.of (walk[w]))
        if (other > walk[w])
          found[part].emplace_back (walk[w], other);
  }
  std::vector<std::pair<index_t, index_t>> pairs;
  for (const auto& list : found)
    pairs.insert (pairs.end(), list.begin(), list.end());
  // In index order, a point that is no near copy makes those after it near copies.
  std::sort (pairs.begin(), pairs.end());
  std::vector<std::uint8_t> removed (positions.size(), 0);
  std::size_t total = 0;
  for (const auto& [point, copy] : pairs)
    if (!removed[static_cast<std::size_t> (point)] &&
        !removed[static_cast<std::size_t> (copy)]) {
      removed[static_cast<std::size_t> (copy)] = 1;
      ++total;
    }
  if (total > 0)
    walk.erase (std::remove_if (walk.begin(),
                                walk.end(),
                                [&] (index_t i) {
                                  return (removed[static_cast<std::size_t> (i)] != 0);
                                }),
                walk.end());
  return (total);
}
