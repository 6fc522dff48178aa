/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * CellItemIndex, the uniform hashed cells behind meanSpacing and TriangleDistance:
 * cells holding ranges of items, ring searches around a query, and a k-d tree of the
 * occupied cells for queries far from every item.
 */

#pragma once

#include <pcl/search/kdtree.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <vector>

namespace fan_mesh_tools {
namespace detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr std::uint64_t kEmptyKey = ~std::uint64_t (0);
inline constexpr int kKeyBits = 21; // bits per axis of a cell key

using Index3 = Eigen::Array<std::int64_t, 3, 1>;

inline Eigen::Vector3d
vertex (const std::vector<Eigen::Vector3f>& v, std::uint32_t i)
{
  return v[i].cast<double>();
}

inline std::uint64_t
packKey (const Index3& c)
{
  return static_cast<std::uint64_t> (c.x()) |
         (static_cast<std::uint64_t> (c.y()) << kKeyBits) |
         (static_cast<std::uint64_t> (c.z()) << (2 * kKeyBits));
}

inline Index3
unpackKey (std::uint64_t key)
{
  const std::uint64_t m = (std::uint64_t (1) << kKeyBits) - 1;
  return Index3 (key & m, (key >> kKeyBits) & m, key >> (2 * kKeyBits));
}

inline std::uint64_t
hashKey (std::uint64_t key)
{
  key ^= key >> 31;
  key *= 0x9E3779B97F4A7C15ull;
  return key ^ (key >> 29);
}

/** Slot of key in an open-addressing table (capacity a power of two), inserted when
 * absent. */
inline std::size_t
insertKey (std::vector<std::uint64_t>& keys, std::uint64_t key, bool& inserted)
{
  const std::uint64_t mask = keys.size() - 1;
  std::uint64_t slot = hashKey (key) & mask;
  while (keys[slot] != key && keys[slot] != kEmptyKey)
    slot = (slot + 1) & mask;
  inserted = keys[slot] == kEmptyKey;
  keys[slot] = key;
  return static_cast<std::size_t> (slot);
}

/** Doubles the capacity of a table, keeping keys and counts. */
inline void
growTable (std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& counts)
{
  std::vector<std::uint64_t> old_keys (2 * keys.size(), kEmptyKey);
  std::vector<std::uint32_t> old_counts (2 * keys.size(), 0);
  old_keys.swap (keys);
  old_counts.swap (counts);
  bool inserted;
  for (std::size_t i = 0; i < old_keys.size(); ++i)
    if (old_keys[i] != kEmptyKey)
      counts[insertKey (keys, old_keys[i], inserted)] = old_counts[i];
}

/** A uniform grid whose occupied cells hold ranges of items (triangles or points),
 * found through an open-addressing table of cell keys at most half full. */
struct CellItemIndex {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double cell = 1.0;
  Index3 count = Index3::Zero();
  std::vector<std::uint64_t> keys;       ///< table slots, kEmptyKey when free
  std::vector<std::uint32_t> begin, end; ///< per slot: its range in items
  std::vector<std::uint32_t> items;

  CellItemIndex() = default;

  CellItemIndex (const Eigen::AlignedBox3d& box, double cell_size)
  : origin (box.min())
  , cell (cell_size)
  , count ((box.diagonal() / cell_size).array().floor().cast<std::int64_t>() + 1)
  {}

  Index3
  cellOf (const Eigen::Vector3d& p) const
  {
    return ((p - origin) / cell)
        .array()
        .floor()
        .cast<std::int64_t>()
        .max (0)
        .min (count - 1);
  }

  std::int64_t
  slotOf (std::uint64_t key) const
  {
    const std::uint64_t mask = keys.size() - 1;
    for (std::uint64_t slot = hashKey (key) & mask;; slot = (slot + 1) & mask) {
      if (keys[slot] == key)
        return static_cast<std::int64_t> (slot);
      if (keys[slot] == kEmptyKey)
        return -1;
    }
  }

  /** Squared distance of p to the box of cell c. */
  double
  gapSquared (const Index3& c, const Eigen::Vector3d& p) const
  {
    const Eigen::Array3d lo = origin.array() + cell * c.cast<double>();
    return (lo - p.array())
        .max (p.array() - lo - cell)
        .max (0.0)
        .matrix()
        .squaredNorm();
  }

  /** for_each (visit) calls visit (key, item) for every registration of an item in a
   * cell; it is run twice (count, then fill). The table starts with room for about
   * expected_cells. */
  template <typename ForEach>
  void
  fill (ForEach for_each, std::size_t expected_cells)
  {
    std::size_t capacity = 1024;
    while (capacity < 2 * expected_cells)
      capacity *= 2;
    keys.assign (capacity, kEmptyKey);
    std::vector<std::uint32_t> counts (keys.size(), 0);
    std::size_t used = 0;
    bool inserted;
    for_each ([&] (std::uint64_t key, std::uint32_t) {
      ++counts[insertKey (keys, key, inserted)];
      if (inserted && 2 * ++used > keys.size())
        growTable (keys, counts);
    });
    begin.assign (keys.size(), 0);
    std::uint32_t offset = 0;
    for (std::size_t slot = 0; slot < keys.size(); ++slot) {
      begin[slot] = offset;
      offset += counts[slot];
    }
    end = begin;
    items.resize (offset);
    for_each ([this] (std::uint64_t key, std::uint32_t item) {
      items[end[slotOf (key)]++] = item;
    });
  }
};

/** Cells of grid g at Chebyshev index distance r from cell c. */
template <typename Visit>
void
forEachRingCell (const CellItemIndex& g, const Index3& c, std::int64_t r, Visit visit)
{
  const Index3 lo = (c - r).max (0), hi = (c + r).min (g.count - 1);
  for (std::int64_t x = lo.x(); x <= hi.x(); ++x)
    for (std::int64_t y = lo.y(); y <= hi.y(); ++y) {
      if (std::abs (x - c.x()) == r || std::abs (y - c.y()) == r) {
        for (std::int64_t z = lo.z(); z <= hi.z(); ++z)
          visit (Index3 (x, y, z));
        continue;
      }
      for (const std::int64_t z : {c.z() - r, c.z() + r})
        if (z >= 0 && z < g.count.z())
          visit (Index3 (x, y, z));
    }
}

/** Nearest-item search over rings of cells around p; visit (slot, best_squared) lowers
 * best_squared with the items of a table slot (-1: empty cell). True when the result is
 * final, false when rings beyond max_ring would be needed. */
template <typename Visit>
bool
ringSearch (const CellItemIndex& g,
            const Eigen::Vector3d& p,
            std::int64_t max_ring,
            double& best_squared,
            Visit visit)
{
  const Eigen::Array3d f = ((p - g.origin) / g.cell).array().max (-1e15).min (1e15);
  const Index3 c = f.floor().cast<std::int64_t>();
  // Cells in ring r lie at least (r - 1) cells + margin away from p.
  const double margin =
      (f - c.cast<double>()).min (c.cast<double>() + 1.0 - f).minCoeff() * g.cell;
  const std::int64_t first = (-c).max (c - (g.count - 1)).max (0).maxCoeff();
  const std::int64_t last = c.max (g.count - 1 - c).maxCoeff();
  for (std::int64_t r = first; r <= last; ++r) {
    const double bound = r == 0 ? 0.0 : static_cast<double> (r - 1) * g.cell + margin;
    if (bound * bound > best_squared)
      return true;
    if (r > max_ring)
      return false;
    forEachRingCell (g, c, r, [&] (const Index3& k) {
      if (g.gapSquared (k, p) <= best_squared)
        visit (g.slotOf (packKey (k)), best_squared);
    });
  }
  return true;
}

/** The occupied cells of a grid by distance: a k-d tree of their centres. */
struct CellTree {
  pcl::search::KdTree<pcl::PointXYZ> tree;
  std::vector<std::uint32_t> slots; ///< table slot of each centre

  explicit CellTree (const CellItemIndex& g)
  {
    auto centres = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (std::size_t s = 0; s < g.keys.size(); ++s)
      if (g.keys[s] != kEmptyKey) {
        const Eigen::Vector3d c =
            g.origin + g.cell * (unpackKey (g.keys[s]).cast<double>() + 0.5).matrix();
        centres->push_back (pcl::PointXYZ (static_cast<float> (c.x()),
                                           static_cast<float> (c.y()),
                                           static_cast<float> (c.z())));
        slots.push_back (static_cast<std::uint32_t> (s));
      }
    tree.setInputCloud (centres);
  }
};

/** The search for queries that the rings left open (far from every item): the two
 * nearest occupied cells, then every cell whose centre lies within the best distance +
 * half a cell diagonal (+ the float slack of the tree), nearest first. Returns the
 * final best distance. */
template <typename Visit>
double
farSearch (const CellItemIndex& g,
           const CellTree& cells,
           const Eigen::Vector3d& p,
           double best_squared,
           Visit visit)
{
  const pcl::PointXYZ q (static_cast<float> (p.x()),
                         static_cast<float> (p.y()),
                         static_cast<float> (p.z()));
  pcl::Indices found;
  std::vector<float> found_squared;
  cells.tree.nearestKSearch (q, 2, found, found_squared);
  for (const auto i : found)
    visit (cells.slots[i], best_squared);
  const double half_diagonal = 0.5 * std::sqrt (3.0) * g.cell;
  const double slack =
      1e-4 * g.cell + 1e-5 * (std::sqrt (best_squared) + p.norm() + g.origin.norm());
  cells.tree.radiusSearch (
      q, std::sqrt (best_squared) + half_diagonal + slack, found, found_squared);
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (std::sqrt (found_squared[i]) - half_diagonal - slack > std::sqrt (best_squared))
      break;
    const std::uint32_t slot = cells.slots[found[i]];
    if (g.gapSquared (unpackKey (g.keys[slot]), p) <= best_squared)
      visit (slot, best_squared);
  }
  return std::sqrt (best_squared);
}

} // namespace detail
} // namespace fan_mesh_tools
