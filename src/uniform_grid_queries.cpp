/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl::search::UniformGrid's queries: the ring search of the k nearest, the visit of
 * all columns by distance, and the radius search.
 */

#include <pcl/fan_mesh/k_best.h>

#include "uniform_grid_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <type_traits>

using namespace pcl::search::detail::grid_layout;

const pcl::search::detail::UniformGridIndex::Column*
pcl::search::detail::UniformGridIndex::findColumn (std::int64_t ix,
                                                   std::int64_t iy) const
{
  if (ix < cell_min_[0] || ix > cell_max_[0] || iy < cell_min_[1] || iy > cell_max_[1])
    return (nullptr);
  const std::uint64_t key = columnKey (ix, iy);
  const std::size_t mask = table_.size() - 1;
  for (std::size_t slot = slotOf (key, hash_shift_);; slot = (slot + 1) & mask) {
    if (table_[slot].key == key)
      return (&table_[slot]);
    if (table_[slot].key == empty_key)
      return (nullptr);
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
pcl::search::detail::UniformGridIndex::QueryCell
pcl::search::detail::UniformGridIndex::locate (const float point[3]) const
{
  QueryCell q;
  double largest = 0.0;
  q.far = false;
  for (int a = 0; a < 3; ++a) {
    const float relative = point[a] - origin_[a];
    // Clamped far beyond the cells: lower bounds from the clamped position are smaller
    // than the true ones, so they stay valid.
    const double t =
        std::clamp (static_cast<double> (relative) * inv_cell_size_, -1e15, 1e15);
    const double c = std::floor (t);
    q.cell[a] = static_cast<std::int64_t> (c);
    q.f[a] = t - c;
    largest = std::max (largest, std::abs (t));
    q.far = q.far || q.cell[a] < cell_min_[a] - max_ring ||
            q.cell[a] > cell_max_[a] + max_ring;
  }
  q.slack = 1e-6 + 1e-15 * largest;
  return (q);
}

///////////////////////////////////////////////////////////////////////////////////////////
inline double
pcl::search::detail::UniformGridIndex::gap (std::int64_t d, double f, double slack)
{
  const double g = d > 0   ? static_cast<double> (d) - f
                   : d < 0 ? f - static_cast<double> (d + 1)
                           : 0.0;
  return (std::max (0.0, g - slack));
}

///////////////////////////////////////////////////////////////////////////////////////////
inline void
pcl::search::detail::UniformGridIndex::withinBudget (
    double f, double budget, std::int64_t limit, std::int64_t& lo, std::int64_t& hi)
{
  lo = -limit;
  hi = limit;
  if (budget < static_cast<double> (limit) + 1.0) {
    lo = std::max (lo, static_cast<std::int64_t> (std::floor (f - budget)));
    hi = std::min (hi, static_cast<std::int64_t> (std::floor (f + budget)));
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
inline bool
pcl::search::detail::UniformGridIndex::columnCells (const QueryCell& q,
                                                    double gx,
                                                    double gy,
                                                    float sqr_bound,
                                                    std::int64_t limit,
                                                    std::int64_t& lo,
                                                    std::int64_t& hi) const
{
  const float gxy = sqrBound (std::sqrt (gx * gx + gy * gy), cell_size_);
  if (!(gxy < sqr_bound))
    return (false);
  const double budget = std::sqrt (static_cast<double> (sqr_bound - gxy) *
                                   inv_cell_size_ * inv_cell_size_) /
                            shrink +
                        q.slack;
  // Capped as collectRadius caps its x and y budgets (the cap lies far above a ring's
  // limit, so that searchRings is not affected).
  withinBudget (q.f[2], std::min (budget, 1e12), limit, lo, hi);
  return (true);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename BestT>
inline void
pcl::search::detail::UniformGridIndex::scanRange (std::size_t begin,
                                                  std::size_t end,
                                                  const float point[3],
                                                  BestT& best) const
{
  constexpr std::size_t chunk = detail::scan_chunk;
  float d2[chunk];
  float worst = best.worst();
  for (std::size_t first = begin; first < end; first += chunk) {
    const std::ptrdiff_t count =
        static_cast<std::ptrdiff_t> (std::min (chunk, end - first));
    for (std::uint32_t mask = detail::closerMask (coordinates (0) + first,
                                                  coordinates (1) + first,
                                                  coordinates (2) + first,
                                                  point,
                                                  count,
                                                  worst,
                                                  d2);
         mask != 0;
         mask &= mask - 1) {
      const int i = detail::lowestBit (mask);
      if (d2[i] < worst)
        worst = best.insert (d2[i],
                             static_cast<index_t> (first + i)); // an id: see write ()
    }
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename BestT>
inline void
pcl::search::detail::UniformGridIndex::scanColumn (const Column& column,
                                                   std::int64_t iz0,
                                                   std::int64_t iz1,
                                                   const float point[3],
                                                   BestT& best) const
{
  const std::int32_t* z = cell_z_.data();
  const std::int32_t* first = z + column.cell_begin;
  const std::int32_t* last = z + column.cell_end;
  if (last - first > 8) {
    first = std::lower_bound (first, last, iz0);
    last = std::upper_bound (first, last, iz1);
  }
  else {
    while (first < last && *first < iz0)
      ++first;
    const std::int32_t* end = first;
    while (end < last && *end <= iz1)
      ++end;
    last = end;
  }
  if (first < last)
    scanRange (cell_start_[first - z], cell_start_[last - z], point, best);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename BestT>
bool
pcl::search::detail::UniformGridIndex::searchRings (const float point[3],
                                                    const QueryCell& q,
                                                    BestT& best) const
{
  // Distance (cells) from the query to the nearest face of its own cell.
  double inner = 1.0;
  for (int a = 0; a < 3; ++a)
    inner = std::min ({inner, q.f[a], 1.0 - q.f[a]});
  inner = std::max (0.0, inner - q.slack);
  // Large k (e.g. the reconstruction's far insertion searches, k = 201) needs more
  // rings than a few; rings stay cheaper than visiting all columns while the square of
  // rings covers a quarter of them.
  const auto ring_limit = std::max<std::int64_t> (
      max_ring, static_cast<std::int64_t> (std::sqrt (columns_ / 4.0) / 2.0));
  for (std::int64_t r = 0; r <= ring_limit; ++r) {
    for (std::int64_t dx = -r; dx <= r; ++dx) {
      const double gx = gap (dx, q.f[0], q.slack);
      for (std::int64_t dy = -r; dy <= r; ++dy) {
        const bool boundary = dx == -r || dx == r || dy == -r || dy == r;
        const double gy = gap (dy, q.f[1], q.slack);
        std::int64_t lo, hi;
        if (!columnCells (q, gx, gy, best.worst(), r, lo, hi) || lo > hi ||
            (!boundary && lo > -r && hi < r))
          continue;
        const Column* column = findColumn (q.cell[0] + dx, q.cell[1] + dy);
        if (!column)
          continue;
        if (boundary)
          scanColumn (*column, q.cell[2] + lo, q.cell[2] + hi, point, best);
        else {
          if (lo == -r)
            scanColumn (*column, q.cell[2] - r, q.cell[2] - r, point, best);
          if (hi == r)
            scanColumn (*column, q.cell[2] + r, q.cell[2] + r, point, best);
        }
      }
    }
    if (best.worst() <= sqrBound (static_cast<double> (r) + inner, cell_size_))
      return (true);
  }
  return (false);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename BestT>
void
pcl::search::detail::UniformGridIndex::searchAllColumns (const float point[3],
                                                         const QueryCell& q,
                                                         BestT& best) const
{
  // (squared lower bound, slot) of every column as a min-heap: columns in order of
  // distance.
  std::vector<std::pair<float, std::uint32_t>> heap;
  heap.reserve (columns_);
  for (std::size_t slot = 0; slot < table_.size(); ++slot) {
    const Column& column = table_[slot];
    if (column.key == empty_key)
      continue;
    const auto ix = static_cast<std::int32_t> (column.key >> 32);
    const auto iy = static_cast<std::int32_t> (column.key & 0xffffffffu);
    const double gx = gap (ix - q.cell[0], q.f[0], q.slack);
    const double gy = gap (iy - q.cell[1], q.f[1], q.slack);
    const std::int64_t z0 = cell_z_[column.cell_begin] - q.cell[2];
    const std::int64_t z1 = cell_z_[column.cell_end - 1] - q.cell[2];
    const double gz = z0 > 0   ? gap (z0, q.f[2], q.slack)
                      : z1 < 0 ? gap (z1, q.f[2], q.slack)
                               : 0.0;
    heap.emplace_back (sqrBound (std::sqrt (gx * gx + gy * gy + gz * gz), cell_size_),
                       static_cast<std::uint32_t> (slot));
  }
  const auto later = std::greater<std::pair<float, std::uint32_t>>();
  std::make_heap (heap.begin(), heap.end(), later);
  while (!heap.empty() && heap.front().first < best.worst()) {
    const Column& column = table_[heap.front().second];
    std::pop_heap (heap.begin(), heap.end(), later);
    heap.pop_back();
    scanColumn (column,
                std::numeric_limits<std::int32_t>::min(),
                std::numeric_limits<std::int32_t>::max(),
                point,
                best);
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
void
pcl::search::detail::UniformGridIndex::appendInfinite (
    const float query[3],
    int k,
    Indices& k_indices,
    std::vector<float>& k_sqr_distances) const
{
  // Queries so far away that squared distances overflow: the k-best accepts only d2 <
  // inf, but the contract (and FLANN) gives k neighbours; any of those at infinity will
  // do.
  const float *x = coordinates (0), *y = coordinates (1), *z = coordinates (2);
  for (std::size_t id = 0;
       id < size() && k_indices.size() < static_cast<std::size_t> (k);
       ++id) {
    const float dx = query[0] - x[id], dy = query[1] - y[id], dz = query[2] - z[id];
    const float d2 = dx * dx + dy * dy + dz * dz;
    if (!(d2 < std::numeric_limits<float>::infinity())) {
      k_indices.push_back (index_[id]);
      k_sqr_distances.push_back (d2);
    }
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
int
pcl::search::detail::UniformGridIndex::nearestK (
    const float point[3],
    int k,
    float sqr_bound,
    Indices& k_indices,
    std::vector<float>& k_sqr_distances) const
{
  const float query[3] = {
      point[0] - origin_[0], point[1] - origin_[1], point[2] - origin_[2]};
  const QueryCell q = locate (point);
  return (detail::withKBest (k, sqr_bound, [&] (auto& best) {
    if (!q.far && searchRings (query, q, best))
      return (best.write (index_.data(), k_indices, k_sqr_distances));
    // A fresh start: searchAllColumns visits every column once.
    std::decay_t<decltype (best)> all (k, sqr_bound);
    searchAllColumns (query, q, all);
    const int found = all.write (index_.data(), k_indices, k_sqr_distances);
    if (found < k && sqr_bound == std::numeric_limits<float>::infinity())
      appendInfinite (query, k, k_indices, k_sqr_distances);
    return (static_cast<int> (k_indices.size()));
  }));
}

///////////////////////////////////////////////////////////////////////////////////////////
void
pcl::search::detail::UniformGridIndex::collectRadius (
    const float point[3],
    float sqr_radius,
    Indices& k_indices,
    std::vector<float>& k_sqr_distances) const
{
  // Collects into the outputs through the k-best interface: insert () appends.
  struct Collector {
    const UniformGridIndex& grid;
    float bound;
    Indices& indices;
    std::vector<float>& distances;
    inline float
    worst () const
    {
      return (bound);
    }
    inline float
    insert (float sqr_distance, index_t id)
    {
      indices.push_back (grid.index_[id]);
      distances.push_back (sqr_distance);
      return (bound);
    }
  } collector{*this, sqr_radius, k_indices, k_sqr_distances};

  const float query[3] = {
      point[0] - origin_[0], point[1] - origin_[1], point[2] - origin_[2]};
  const QueryCell q = locate (point);
  const double budget =
      std::sqrt (static_cast<double> (sqr_radius)) * inv_cell_size_ / shrink + q.slack;
  std::int64_t x0, x1, y0, y1;
  constexpr std::int64_t unlimited = std::int64_t (1) << 40;
  withinBudget (q.f[0], std::min (budget, 1e12), unlimited, x0, x1);
  withinBudget (q.f[1], std::min (budget, 1e12), unlimited, y0, y1);
  x0 = std::max (x0, cell_min_[0] - q.cell[0]);
  x1 = std::min (x1, cell_max_[0] - q.cell[0]);
  y0 = std::max (y0, cell_min_[1] - q.cell[1]);
  y1 = std::min (y1, cell_max_[1] - q.cell[1]);
  if (x0 > x1 || y0 > y1)
    return;
  const auto visit = [&] (const Column& column, std::int64_t dx, std::int64_t dy) {
    const double gx = gap (dx, q.f[0], q.slack), gy = gap (dy, q.f[1], q.slack);
    std::int64_t lo, hi;
    if (!columnCells (q, gx, gy, sqr_radius, unlimited, lo, hi))
      return;
    lo = std::max (lo,
                   std::int64_t (std::numeric_limits<std::int32_t>::min()) - q.cell[2]);
    hi = std::min (hi,
                   std::int64_t (std::numeric_limits<std::int32_t>::max()) - q.cell[2]);
    if (lo <= hi)
      scanColumn (column, q.cell[2] + lo, q.cell[2] + hi, query, collector);
  };
  if (static_cast<double> (x1 - x0 + 1) * static_cast<double> (y1 - y0 + 1) <=
      static_cast<double> (columns_)) {
    for (std::int64_t dx = x0; dx <= x1; ++dx)
      for (std::int64_t dy = y0; dy <= y1; ++dy)
        if (const Column* column = findColumn (q.cell[0] + dx, q.cell[1] + dy))
          visit (*column, dx, dy);
    return;
  }
  for (const Column& column : table_) // the ball covers more columns than there are
    if (column.key != empty_key)
      visit (column,
             static_cast<std::int32_t> (column.key >> 32) - q.cell[0],
             static_cast<std::int32_t> (column.key & 0xffffffffu) - q.cell[1]);
}
