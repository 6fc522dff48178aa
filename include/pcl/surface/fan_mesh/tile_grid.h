/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/fan_mesh/exports.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief The tile layout of a partitioned cloud (§6 of the paper: pieces meshed on
 * their own): a regular grid of cubic cells of side tileSize () from the lower corner
 * of the cloud's bounds. The piece of a tile is its core (the points in its cell; the
 * outer cells reach to infinity, so every point is in exactly one core) and its halo
 * (the points of other cells within halo () of the cell). Tiles are numbered x fastest,
 * then y, then z: that number is the fixed tile order. Shared by pcl::FanMeshTiler and
 * the out-of-core tool, so that both cut a cloud the same way.
 */
class PCL_FAN_MESH_EXPORTS TileGrid {
public:
  /** \brief Lay tiles of side \a tile_size over [lower, upper] with a halo of \a halo.
   * \return false (and an empty grid) for non-finite or inverted bounds, a tile size
   * that is not positive and finite, a negative halo, or more than maxTiles () tiles.
   */
  bool
  setup (const Eigen::Vector3f& lower,
         const Eigen::Vector3f& upper,
         double tile_size,
         double halo);

  /** \brief Number of tiles (0 before a successful setup ()). */
  inline std::size_t
  size () const
  {
    return (static_cast<std::size_t> (counts_[0]) * counts_[1] * counts_[2]);
  }

  inline const std::array<int, 3>&
  counts () const
  {
    return (counts_);
  }

  inline double
  tileSize () const
  {
    return (tile_size_);
  }

  inline double
  halo () const
  {
    return (halo_);
  }

  /** \brief The cell of \a tile: its index along each axis. */
  inline std::array<int, 3>
  cellOf (std::uint32_t tile) const
  {
    const std::size_t x = static_cast<std::size_t> (counts_[0]),
                      y = static_cast<std::size_t> (counts_[1]);
    return {static_cast<int> (tile % x),
            static_cast<int> (tile / x % y),
            static_cast<int> (tile / (x * y))};
  }

  /** \brief The centre of \a tile's cell, in the coordinates of the bounds. */
  inline Eigen::Vector3d
  tileCenter (std::uint32_t tile) const
  {
    const std::array<int, 3> cell = cellOf (tile);
    return (lower_ + tile_size_ * (Eigen::Vector3d (static_cast<double> (cell[0]),
                                                    static_cast<double> (cell[1]),
                                                    static_cast<double> (cell[2])) +
                                   Eigen::Vector3d::Constant (0.5)));
  }

  /** \brief Squared distance from \a p to \a tile's core (the outer tiles unbounded
   * outwards). */
  inline double
  sqrDistanceToTile (const Eigen::Vector3f& p, std::uint32_t tile) const
  {
    return (sqrDistanceToCell (p, cellOf (tile)));
  }

  /** \brief The tile whose core holds \a p. */
  std::uint32_t
  coreTile (const Eigen::Vector3f& p) const;

  /** \brief Call visit (tile, is_core) for every tile whose piece holds \a p, in
   * increasing tile order: once with is_core = true (its own cell), and for each other
   * cell within the halo. */
  template <typename Visit>
  void
  forEachPiece (const Eigen::Vector3f& p, Visit&& visit) const
  {
    std::array<int, 3> first, last, own;
    // Most points lie farther than the halo from every face of their cell that has a
    // cell beyond: in no other piece. The margin (far above rounding) leaves the ties
    // to the test below.
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      own[a] = cellAlong (a, p[a]);
      const double v = p[a], low = lower_[a] + own[a] * tile_size_;
      const double margin =
          halo_ + 1e-9 * (std::abs (lower_[a]) + (counts_[a] + 1) * tile_size_);
      inside = inside && (own[a] == 0 || v - low > margin) &&
               (own[a] == counts_[a] - 1 || low + tile_size_ - v > margin);
    }
    if (inside) {
      visit (tileOf (own), true);
      return;
    }
    for (int a = 0; a < 3; ++a) {
      first[a] = cellAlong (a, static_cast<double> (p[a]) - halo_);
      last[a] = cellAlong (a, static_cast<double> (p[a]) + halo_);
    }
    for (int z = first[2]; z <= last[2]; ++z)
      for (int y = first[1]; y <= last[1]; ++y)
        for (int x = first[0]; x <= last[0]; ++x) {
          const std::array<int, 3> cell{x, y, z};
          const bool core = cell == own;
          if (core || sqrDistanceToCell (p, cell) <= halo_ * halo_)
            visit (tileOf (cell), core);
        }
  }

  /** \brief The tile side at which the points of \a sample fill their occupied cells
   * with about \a points_per_tile points each (a bisection on the occupancy); 0 for
   * fewer than two distinct points. */
  static double
  tileSizeFor (const std::vector<Eigen::Vector3f>& sample, double points_per_tile);

  /** \brief Upper limit of size (). */
  static constexpr std::size_t
  maxTiles ()
  {
    return (std::size_t (1) << 24);
  }

private:
  /** \brief The number of the tile of \a cell. */
  inline std::uint32_t
  tileOf (const std::array<int, 3>& cell) const
  {
    return (static_cast<std::uint32_t> (
        (static_cast<std::size_t> (cell[2]) * counts_[1] + cell[1]) * counts_[0] +
        cell[0]));
  }

  /** \brief Cell along axis \a a of coordinate \a v, clamped to the grid. */
  inline int
  cellAlong (int a, double v) const
  {
    const double c = std::floor ((v - lower_[a]) / tile_size_);
    return (
        static_cast<int> (std::clamp (c, 0.0, static_cast<double> (counts_[a] - 1))));
  }

  /** \brief Squared distance from \a p to the box of \a cell (outer cells unbounded
   * outwards). */
  double
  sqrDistanceToCell (const Eigen::Vector3f& p, const std::array<int, 3>& cell) const;

  Eigen::Vector3d lower_{Eigen::Vector3d::Zero()};
  double tile_size_{0.0};
  double halo_{0.0};
  std::array<int, 3> counts_{0, 0, 0};
};
} // namespace fan_mesh
} // namespace pcl
