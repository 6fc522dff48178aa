/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The sorted-axis K-nearest-neighbour search of the Fan-Meshes paper (§3.3).
 */

#pragma once

#include <pcl/console/print.h>
#include <pcl/fan_mesh/k_best.h>
#include <pcl/search/sorted_axis.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
pcl::search::SortedAxis<PointT>::SortedAxis (bool sorted) : Base ("SortedAxis", sorted)
{}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
void
pcl::search::SortedAxis<PointT>::setWindowSize (int window_size)
{
  if (window_size < 1) {
    PCL_ERROR ("[pcl::search::%s::setWindowSize] Window size must be ≥ 1, got %d; "
               "keeping %d.\n",
               this->getName().c_str(),
               window_size,
               window_size_);
    return;
  }
  window_size_ = window_size;
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
void
pcl::search::SortedAxis<PointT>::clearPoints()
{
  for (auto& table : tables_)
    table = AxisTable();
  spacing_ = 0.0f;
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
void
pcl::search::SortedAxis<PointT>::buildFrom (detail::SearchPoints& points)
{
  // Sorted in turn by x, y and z (stable: the order of ties is deterministic).
  detail::SearchPoints buffer;
  for (int axis = 0; axis < 3; ++axis) {
    detail::sortByCoordinate (points, axis, buffer);
    buildTable (axis, points);
  }
  estimateSpacing();
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
void
pcl::search::SortedAxis<PointT>::buildTable (int axis,
                                             const detail::SearchPoints& sorted)
{
  const std::size_t n = sorted.size();
  AxisTable& table = tables_[axis];
  table.index.resize (n);
  for (auto& c : table.coord)
    c.resize (n);
  for (std::size_t rank = 0; rank < n; ++rank) {
    for (int c = 0; c < 3; ++c)
      table.coord[c][rank] = sorted[rank].xyz[c];
    table.index[rank] = sorted[rank].index;
  }

  // About 4 points per bucket; bucketOf is monotone, so a value's rank lies in its
  // bucket.
  const float* key = table.coord[axis].data();
  const std::size_t buckets = std::max<std::size_t> (1, n / 4);
  const float extent = key[n - 1] - key[0];
  table.origin = key[0];
  table.inv_bucket_width = extent > 0.0f ? static_cast<float> (buckets) / extent : 0.0f;
  table.bucket_start.assign (buckets + 1, static_cast<uindex_t> (n));
  for (std::size_t rank = n; rank-- > 0;)
    table.bucket_start[bucketOf (table, key[rank])] = static_cast<uindex_t> (rank);
  for (std::size_t b = buckets; b-- > 0;) // empty buckets start where the next one does
    table.bucket_start[b] = std::min (table.bucket_start[b], table.bucket_start[b + 1]);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
void
pcl::search::SortedAxis<PointT>::estimateSpacing()
{
  // Median distance to the nearest other point over an evenly spread sample of ranks.
  const std::size_t n = size();
  if (n < 2)
    return;
  const std::size_t samples = std::min<std::size_t> (n, 101);
  std::vector<float> nearest;
  nearest.reserve (samples);
  Indices k_indices;
  std::vector<float> k_sqr_distances;
  const AxisTable& table = tables_[0];
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t s = 0; s < samples; ++s) {
    const std::size_t rank = s * (n - 1) / std::max<std::size_t> (1, samples - 1);
    const float query[3] = {
        table.coord[0][rank], table.coord[1][rank], table.coord[2][rank]};
    const int axis = chooseAxis (query, 0.0f);
    const auto scan = [&] (auto& best) { scanOutward (query, axis, best); };
    if (keepBest (2, inf, nullptr, k_indices, k_sqr_distances, scan) == 2)
      nearest.push_back (k_sqr_distances[1]);
  }
  if (nearest.empty())
    return;
  auto median = nearest.begin() + nearest.size() / 2;
  std::nth_element (nearest.begin(), median, nearest.end());
  spacing_ = std::sqrt (*median);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
inline std::size_t
pcl::search::SortedAxis<PointT>::bucketOf (const AxisTable& table, float value) const
{
  const float b = (value - table.origin) * table.inv_bucket_width;
  const std::size_t last = table.bucket_start.size() - 2;
  if (!(b > 0.0f))
    return (0);
  return (b >= static_cast<float> (last) ? last : static_cast<std::size_t> (b));
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
inline std::size_t
pcl::search::SortedAxis<PointT>::rankOf (int axis, float value) const
{
  const AxisTable& table = tables_[axis];
  const std::size_t b = bucketOf (table, value);
  const float* key = table.coord[axis].data();
  return (std::lower_bound (
              key + table.bucket_start[b], key + table.bucket_start[b + 1], value) -
          key);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
inline std::size_t
pcl::search::SortedAxis<PointT>::slabPopulation (int axis, float lo, float hi) const
{
  const AxisTable& table = tables_[axis];
  return (table.bucket_start[bucketOf (table, hi) + 1] -
          table.bucket_start[bucketOf (table, lo)]);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
inline int
pcl::search::SortedAxis<PointT>::chooseAxis (const float query[3],
                                             float half_width) const
{
  int best_axis = 0;
  std::size_t best_population = std::numeric_limits<std::size_t>::max();
  for (int axis = 0; axis < 3; ++axis) {
    const std::size_t population =
        slabPopulation (axis, query[axis] - half_width, query[axis] + half_width);
    if (population < best_population) {
      best_population = population;
      best_axis = axis;
    }
  }
  return (best_axis);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
template <typename ScanT>
int
pcl::search::SortedAxis<PointT>::keepBest (int k,
                                           float sqr_bound,
                                           const index_t* id_to_index,
                                           Indices& k_indices,
                                           std::vector<float>& k_sqr_distances,
                                           const ScanT& scan) const
{
  return (detail::withKBest (k, sqr_bound, [&] (auto& best) {
    scan (best);
    return (best.write (id_to_index, k_indices, k_sqr_distances));
  }));
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
template <typename BestT>
void
pcl::search::SortedAxis<PointT>::scanOutward (const float query[3],
                                              int axis,
                                              BestT& best) const
{
  // Ranks are visited in order of increasing gap |key - q| (two fronts, a chunk at a
  // time). Every point has sqr distance ≥ its sqr gap (float sums of non-negative terms
  // are monotone), so once the nearer front's sqr gap reaches worst () nothing closer
  // is left.
  constexpr std::ptrdiff_t chunk = detail::scan_chunk;
  constexpr float inf = std::numeric_limits<float>::infinity();
  const AxisTable& table = tables_[axis];
  const float* x = table.coord[0].data();
  const float* y = table.coord[1].data();
  const float* z = table.coord[2].data();
  const float* key = table.coord[axis].data();
  const float q = query[axis];
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t> (size());
  std::ptrdiff_t up =
      static_cast<std::ptrdiff_t> (rankOf (axis, q)); // next rank upward
  std::ptrdiff_t down = up;                           // one past next downward
  float d2[chunk];
  float worst = best.worst();
  while (true) {
    const float gap_up = up < n ? key[up] - q : inf;
    const float gap_down = down > 0 ? q - key[down - 1] : inf;
    std::ptrdiff_t begin, end;
    if (gap_up <= gap_down) {
      if (gap_up * gap_up >= worst)
        break;
      begin = up;
      end = up = std::min (up + chunk, n);
    }
    else {
      if (gap_down * gap_down >= worst)
        break;
      end = down;
      begin = down = std::max<std::ptrdiff_t> (down - chunk, 0);
    }
    for (std::uint32_t mask = detail::closerMask (
             x + begin, y + begin, z + begin, query, end - begin, worst, d2);
         mask != 0;
         mask &= mask - 1) {
      const int i = detail::lowestBit (mask);
      if (d2[i] < worst)
        worst = best.insert (
            d2[i], static_cast<index_t> (begin + i)); // a rank: see SortedBest
    }
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
template <typename BestT>
void
pcl::search::SortedAxis<PointT>::scanWindows (const float query[3], BestT& best) const
{
  constexpr std::ptrdiff_t chunk = detail::scan_chunk;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t> (size());
  const std::ptrdiff_t w = std::min<std::ptrdiff_t> (window_size_, n);
  float d2[chunk];
  for (int axis = 0; axis < 3; ++axis) {
    const AxisTable& table = tables_[axis];
    const std::ptrdiff_t rank =
        static_cast<std::ptrdiff_t> (rankOf (axis, query[axis]));
    const std::ptrdiff_t first = std::clamp<std::ptrdiff_t> (rank - w / 2, 0, n - w);
    for (std::ptrdiff_t begin = first; begin < first + w; begin += chunk) {
      const std::ptrdiff_t count = std::min (chunk, first + w - begin);
      for (std::uint32_t mask = detail::closerMask (table.coord[0].data() + begin,
                                                    table.coord[1].data() + begin,
                                                    table.coord[2].data() + begin,
                                                    query,
                                                    count,
                                                    best.worst(),
                                                    d2);
           mask != 0;
           mask &= mask - 1) {
        const int i = detail::lowestBit (mask);
        if (d2[i] >= best.worst())
          continue;
        if (axis == 0) // the first window cannot repeat a point
          best.insert (d2[i], table.index[begin + i]);
        else // the windows overlap
          best.insertUnique (d2[i], table.index[begin + i]);
      }
    }
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
int
pcl::search::SortedAxis<PointT>::nearestFinite (
    const float query[3],
    int k,
    Indices& k_indices,
    std::vector<float>& k_sqr_distances) const
{
  const float inf = std::numeric_limits<float>::infinity();
  if (mode_ == Mode::paper)
    return (keepBest (k, inf, nullptr, k_indices, k_sqr_distances, [&] (auto& best) {
      scanWindows (query, best);
    }));
  // Slab half-width where about k points lie on a surface sampled at spacing_.
  const float half_width = spacing_ * std::sqrt (static_cast<float> (k) / 3.0f);
  const int axis = chooseAxis (query, half_width);
  return (keepBest (
      k, inf, tables_[axis].index.data(), k_indices, k_sqr_distances, [&] (auto& best) {
        scanOutward (query, axis, best);
      }));
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
int
pcl::search::SortedAxis<PointT>::nearestWithin (
    const float query[3],
    double radius,
    float sqr_radius,
    int max_nn,
    Indices& k_indices,
    std::vector<float>& k_sqr_distances) const
{
  const int axis = chooseAxis (query, static_cast<float> (radius));
  return (keepBest (max_nn,
                    sqr_radius,
                    tables_[axis].index.data(),
                    k_indices,
                    k_sqr_distances,
                    [&] (auto& best) { scanOutward (query, axis, best); }));
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
void
pcl::search::SortedAxis<PointT>::collectWithin (
    const float query[3],
    double radius,
    float sqr_radius,
    Indices& k_indices,
    std::vector<float>& k_sqr_distances) const
{
  const int axis = chooseAxis (query, static_cast<float> (radius));
  const AxisTable& table = tables_[axis];
  const float* key = table.coord[axis].data();
  const float q = query[axis];
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t> (size());
  const std::ptrdiff_t rank = static_cast<std::ptrdiff_t> (rankOf (axis, q));
  // The slab: the same gap test as scanOutward, so no point closer than the radius is
  // missed.
  std::ptrdiff_t begin = rank, end = rank;
  while (begin > 0 && (q - key[begin - 1]) * (q - key[begin - 1]) < sqr_radius)
    --begin;
  while (end < n && (key[end] - q) * (key[end] - q) < sqr_radius)
    ++end;
  constexpr std::ptrdiff_t chunk = detail::scan_chunk;
  float d2[chunk];
  for (std::ptrdiff_t first = begin; first < end; first += chunk) {
    for (std::uint32_t mask = detail::closerMask (table.coord[0].data() + first,
                                                  table.coord[1].data() + first,
                                                  table.coord[2].data() + first,
                                                  query,
                                                  std::min (chunk, end - first),
                                                  sqr_radius,
                                                  d2);
         mask != 0;
         mask &= mask - 1) {
      const int i = detail::lowestBit (mask);
      k_indices.push_back (table.index[first + i]);
      k_sqr_distances.push_back (d2[i]);
    }
  }
}

#define PCL_INSTANTIATE_SortedAxis(T)                                                  \
  template class PCL_FAN_MESH_EXPORTS pcl::search::SortedAxis<T>;
