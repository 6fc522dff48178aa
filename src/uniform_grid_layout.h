/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The layout constants and key helpers of the uniform grid
 * (pcl::search::detail::UniformGridIndex), shared by its build (uniform_grid.cpp) and
 * its queries (uniform_grid_queries.cpp).
 */

#pragma once

#include <pcl/search/uniform_grid.h>

#include <cstddef>
#include <cstdint>

namespace pcl {
namespace search {
namespace detail {
namespace grid_layout {
using Grid = pcl::search::detail::UniformGridIndex;

/** \brief No column has ix = INT32_MIN (cells are within ±2^30), so this key marks a
 * free slot. */
constexpr std::uint64_t empty_key = std::uint64_t (0x80000000u) << 32;

/** \brief Cells along an axis are kept within ±2^29 of the origin's (the cell side is
 * raised). */
constexpr double max_cells_per_axis = 536870912.0;

/** \brief Rings always searched before a query may fall back to visiting all columns by
 * distance; beyond, rings go on while a ring's columns are few against all the grid's
 * (searchRings). */
constexpr std::int64_t max_ring = 6;

/** \brief Point-weighted mean points per cell that the automatic cell size aims at: a
 * cell side of about five spacings on a surface, so that the ring of radius 1 holds the
 * K nearest of a k-NN for the reconstruction's and the smoothing's K (8 to 16) nearly
 * always; measured on torus and noisy horse scans, 20-30 % faster queries than a cell
 * of two spacings (6 points). */
constexpr double target_occupancy = 36.0;

/** \brief Corrections of the automatic cell size at most, each a new assignment of the
 * cells: a surface needs none or one, points on lines (whose occupancy grows as the
 * cell side, not its square) a few. */
constexpr int max_corrections = 4;

/** \brief Lower bounds are shrunk by this relative amount: float distance sums may
 * round a point's squared distance below its exact value by a few ulps. */
constexpr double shrink = 1.0 - 1e-5;

inline std::uint64_t
columnKey (std::int64_t ix, std::int64_t iy)
{
  return ((std::uint64_t (static_cast<std::uint32_t> (ix)) << 32) |
          static_cast<std::uint32_t> (iy));
}

inline std::size_t
slotOf (std::uint64_t key, int shift)
{
  return (static_cast<std::size_t> ((key * 0x9E3779B97F4A7C15ull) >> shift));
}

/** \brief Origin of an axis with coordinates in [lo, hi] such that x - origin is exact
 * in float for all of them (Sterbenz: exact when origin / 2 ≤ x ≤ 2 origin): the nearer
 * end when the range lies within a factor 2 of it, as UTM-like coordinates do; else 0.
 */
inline float
exactOrigin (float lo, float hi)
{
  if (lo > 0.0f && hi <= 2.0f * lo)
    return (lo);
  if (hi < 0.0f && lo >= 2.0f * hi)
    return (hi);
  return (0.0f);
}

/** \brief Squared float distance bound from a lower bound in cell units. */
inline float
sqrBound (double cells, double cell_size)
{
  const double d = cells * cell_size;
  return (static_cast<float> (d * d * shrink));
}
} // namespace grid_layout
} // namespace detail
} // namespace search
} // namespace pcl
