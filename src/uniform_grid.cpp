/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl::search::UniformGrid: the build of the grid and the explicit instantiation
 * for the XYZ point types.
 */

#include <pcl/fan_mesh/k_best.h>
#include <pcl/point_types.h>

#include <pcl/impl/instantiate.hpp>
#include <pcl/search/impl/uniform_grid.hpp>

#include "uniform_grid_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>

using namespace pcl::search::detail::grid_layout;

///////////////////////////////////////////////////////////////////////////////////////////
void
pcl::search::detail::UniformGridIndex::clear()
{
  *this = UniformGridIndex();
}

///////////////////////////////////////////////////////////////////////////////////////////
double
pcl::search::detail::UniformGridIndex::automaticCellSize (
    const SearchPoints& points) const
{
  // Robust extents (2nd to 98th percentile of a strided sample, huge outliers do not
  // count), the half surface of that box as the area of the surface, spacing = sqrt
  // (area / n); five spacings hold about target_occupancy points of a surface.
  const std::size_t n = points.size();
  const std::size_t samples = std::min<std::size_t> (n, 2048);
  double extent[3];
  std::vector<float> values (samples);
  for (int a = 0; a < 3; ++a) {
    for (std::size_t s = 0; s < samples; ++s)
      values[s] = points[s * n / samples].xyz[a] - origin_[a];
    const std::size_t lo = samples / 50, hi = samples - 1 - samples / 50;
    std::nth_element (values.begin(), values.begin() + lo, values.end());
    const float low = values[lo];
    std::nth_element (values.begin(), values.begin() + hi, values.end());
    extent[a] = (static_cast<double> (values[hi]) - low) / 0.96;
  }
  const double area =
      extent[0] * extent[1] + extent[1] * extent[2] + extent[2] * extent[0];
  const double longest = std::max ({extent[0], extent[1], extent[2]});
  const double spacing = area > 0.0 ? std::sqrt (area / static_cast<double> (n))
                                    : longest / static_cast<double> (n); // on a line
  return (5.0 * spacing);
}

///////////////////////////////////////////////////////////////////////////////////////////
void
pcl::search::detail::UniformGridIndex::build (const SearchPoints& points,
                                              double cell_size)
{
  clear();
  if (points.empty())
    return;
  float lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
    lo[a] = hi[a] = points.front().xyz[a];
  for (const auto& p : points)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min (lo[a], p.xyz[a]);
      hi[a] = std::max (hi[a], p.xyz[a]);
    }
  double longest = 0.0;
  for (int a = 0; a < 3; ++a) {
    origin_[a] = exactOrigin (lo[a], hi[a]);
    longest = std::max ({longest,
                         std::abs (static_cast<double> (lo[a]) - origin_[a]),
                         std::abs (static_cast<double> (hi[a]) - origin_[a])});
  }
  const bool automatic = !(cell_size > 0.0);
  if (automatic)
    cell_size = automaticCellSize (points);
  // Cells within ±2^29 along each axis, and a usable cell side for degenerate clouds.
  const double smallest = std::max (longest / max_cells_per_axis, 1e-30);
  if (!(cell_size >= smallest) || !std::isfinite (cell_size))
    cell_size = longest > 0.0
                    ? std::max (smallest, cell_size > 0.0 ? cell_size : longest)
                    : 1.0;
  assignCells (points, cell_size);
  if (!automatic)
    return;
  // The surface estimate is rough (3-D clouds, curved or hidden surfaces, lines):
  // corrections towards the target occupancy, assuming occupancy grows as the square of
  // the cell side (a line's grows as the side: it takes more than one).
  for (int correction = 0; correction < max_corrections; ++correction) {
    const double occupancy = meanOccupancy();
    if (occupancy >= target_occupancy / 2.5 && occupancy <= target_occupancy * 2.5)
      break;
    const double factor =
        std::clamp (std::sqrt (target_occupancy / occupancy), 0.25, 4.0);
    const double corrected = std::max (smallest, cell_size_ * factor);
    if (corrected == cell_size_)
      break;
    assignCells (points, corrected);
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
double
pcl::search::detail::UniformGridIndex::meanOccupancy() const
{
  double sum = 0.0;
  for (std::size_t c = 0; c < cell_z_.size(); ++c) {
    const double count = cell_start_[c + 1] - cell_start_[c];
    sum += count * count;
  }
  return (sum / static_cast<double> (size()));
}

///////////////////////////////////////////////////////////////////////////////////////////
void
pcl::search::detail::UniformGridIndex::assignCells (const SearchPoints& points,
                                                    double cell_size)
{
  const std::size_t n = points.size();
  cell_size_ = cell_size;
  inv_cell_size_ = 1.0 / cell_size;
  // Cell of each point, from the exact relative coordinates.
  pcl::fan_mesh::LargeVector<std::int32_t> cell (3 * n);
  for (int a = 0; a < 3; ++a) {
    cell_min_[a] = std::numeric_limits<std::int64_t>::max();
    cell_max_[a] = std::numeric_limits<std::int64_t>::min();
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      const float relative = points[i].xyz[a] - origin_[a];
      const auto c = static_cast<std::int32_t> (std::floor (relative * inv_cell_size_));
      cell[3 * i + a] = c;
      cell_min_[a] = std::min<std::int64_t> (cell_min_[a], c);
      cell_max_[a] = std::max<std::int64_t> (cell_max_[a], c);
    }

  // Column ids in order of first appearance, through a growing open-addressing table.
  std::vector<std::uint64_t> keys (16, empty_key);
  std::vector<std::uint32_t> ids (16);
  int shift = 60;
  pcl::fan_mesh::LargeVector<std::uint32_t> column_of (n);
  std::vector<std::uint32_t> column_count;
  std::vector<std::uint64_t> column_key;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t key = columnKey (cell[3 * i], cell[3 * i + 1]);
    std::size_t slot = slotOf (key, shift);
    const std::size_t mask = keys.size() - 1;
    while (keys[slot] != key && keys[slot] != empty_key)
      slot = (slot + 1) & mask;
    if (keys[slot] == empty_key) {
      keys[slot] = key;
      ids[slot] = static_cast<std::uint32_t> (column_key.size());
      column_key.push_back (key);
      column_count.push_back (0);
      if (2 * column_key.size() > keys.size()) // grow: load ≤ 1/2
      {
        keys.assign (2 * keys.size(), empty_key);
        ids.resize (keys.size());
        --shift;
        for (std::uint32_t id = 0; id < column_key.size(); ++id) {
          std::size_t s = slotOf (column_key[id], shift);
          while (keys[s] != empty_key)
            s = (s + 1) & (keys.size() - 1);
          keys[s] = column_key[id];
          ids[s] = id;
        }
        slot = std::numeric_limits<std::size_t>::max();
      }
    }
    const std::uint32_t id = slot == std::numeric_limits<std::size_t>::max()
                                 ? static_cast<std::uint32_t> (column_key.size() - 1)
                                 : ids[slot];
    column_of[i] = id;
    ++column_count[id];
  }
  keys = std::vector<std::uint64_t>();
  ids = std::vector<std::uint32_t>();
  columns_ = column_key.size();

  // Counting sort by column, then by iz within each column (ties: input order).
  std::vector<std::uint32_t> column_start (columns_ + 1, 0);
  for (std::size_t c = 0; c < columns_; ++c)
    column_start[c + 1] = column_start[c] + column_count[c];
  pcl::fan_mesh::LargeVector<std::uint32_t> order (n);
  {
    std::vector<std::uint32_t> next (column_start.begin(), column_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      order[next[column_of[i]]++] = static_cast<std::uint32_t> (i);
  }
  column_of = pcl::fan_mesh::LargeVector<std::uint32_t>();
  index_.resize (n);
  xyz_.resize (3 * n);
  float* const x = xyz_.data();
  float* const y = x + n;
  float* const z = y + n;
  cell_z_.clear();
  cell_start_.clear();
  std::size_t capacity = 16;
  while (capacity < 2 * columns_)
    capacity *= 2;
  table_.assign (capacity, Column{empty_key, 0, 0});
  hash_shift_ = 64;
  for (std::size_t c = capacity; c > 1; c /= 2)
    --hash_shift_;
  for (std::size_t c = 0; c < columns_; ++c) {
    const auto first = order.begin() + column_start[c],
               last = order.begin() + column_start[c + 1];
    std::stable_sort (first, last, [&] (std::uint32_t a, std::uint32_t b) {
      return (cell[3 * a + 2] < cell[3 * b + 2]);
    });
    Column column{column_key[c], static_cast<std::uint32_t> (cell_z_.size()), 0};
    for (auto it = first; it != last; ++it) {
      const std::uint32_t id = static_cast<std::uint32_t> (it - order.begin());
      const std::int32_t iz = cell[3 * *it + 2];
      if (it == first || iz != cell_z_.back()) {
        cell_z_.push_back (iz);
        cell_start_.push_back (id);
      }
      const UniformGridPoint& p = points[*it];
      x[id] = p.xyz[0] - origin_[0];
      y[id] = p.xyz[1] - origin_[1];
      z[id] = p.xyz[2] - origin_[2];
      index_[id] = p.index;
    }
    column.cell_end = static_cast<std::uint32_t> (cell_z_.size());
    std::size_t slot = slotOf (column.key, hash_shift_);
    while (table_[slot].key != empty_key)
      slot = (slot + 1) & (capacity - 1);
    table_[slot] = column;
  }
  cell_start_.push_back (static_cast<std::uint32_t> (n));
}

///////////////////////////////////////////////////////////////////////////////////////////
PCL_INSTANTIATE (UniformGrid, PCL_XYZ_POINT_TYPES)
