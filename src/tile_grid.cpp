/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/surface/fan_mesh/tile_grid.h>

#include <unordered_set>

bool
pcl::fan_mesh::TileGrid::setup (const Eigen::Vector3f& lower,
                                const Eigen::Vector3f& upper,
                                double tile_size,
                                double halo)
{
  *this = TileGrid();
  if (!lower.allFinite() || !upper.allFinite() ||
      !(lower.array() <= upper.array()).all() || !(tile_size > 0.0) ||
      !std::isfinite (tile_size) || !(halo >= 0.0) || !std::isfinite (halo))
    return (false);
  std::array<int, 3> counts;
  double tiles = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double cells = std::max (
        1.0, std::ceil ((static_cast<double> (upper[a]) - lower[a]) / tile_size));
    tiles *= cells;
    if (tiles > static_cast<double> (maxTiles()))
      return (false);
    counts[a] = static_cast<int> (cells);
  }
  lower_ = lower.cast<double>();
  tile_size_ = tile_size;
  halo_ = halo;
  counts_ = counts;
  return (true);
}

std::uint32_t
pcl::fan_mesh::TileGrid::coreTile (const Eigen::Vector3f& p) const
{
  return (tileOf ({cellAlong (0, p[0]), cellAlong (1, p[1]), cellAlong (2, p[2])}));
}

double
pcl::fan_mesh::TileGrid::sqrDistanceToCell (const Eigen::Vector3f& p,
                                            const std::array<int, 3>& cell) const
{
  double sqr = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double v = p[a];
    const double low = lower_[a] + cell[a] * tile_size_, high = low + tile_size_;
    if (cell[a] > 0 && v < low)
      sqr += (low - v) * (low - v);
    else if (cell[a] < counts_[a] - 1 && v > high)
      sqr += (v - high) * (v - high);
  }
  return (sqr);
}

double
pcl::fan_mesh::TileGrid::tileSizeFor (const std::vector<Eigen::Vector3f>& sample,
                                      double points_per_tile)
{
  Eigen::Vector3f lower = Eigen::Vector3f::Constant (std::numeric_limits<float>::max());
  Eigen::Vector3f upper = -lower;
  for (const Eigen::Vector3f& p : sample) {
    lower = lower.cwiseMin (p);
    upper = upper.cwiseMax (p);
  }
  const double extent =
      sample.size() < 2 ? 0.0 : static_cast<double> ((upper - lower).maxCoeff());
  if (!(extent > 0.0) || !std::isfinite (extent))
    return (0.0);
  // Mean points per occupied cell grows with the cell side: bisect on the side's
  // logarithm.
  const auto occupancy = [&] (double side) {
    std::unordered_set<std::uint64_t> occupied;
    for (const Eigen::Vector3f& p : sample) {
      std::uint64_t key = 0;
      for (int a = 0; a < 3; ++a)
        key = key << 21 | static_cast<std::uint64_t> (std::min (
                              std::floor ((p[a] - lower[a]) / side), 2097151.0));
      occupied.insert (key);
    }
    return (static_cast<double> (sample.size()) /
            static_cast<double> (occupied.size()));
  };
  double low = std::log (extent / 2097151.0), high = std::log (extent * 2.0);
  for (int step = 0; step < 40 && high - low > 1e-3; ++step) {
    const double middle = 0.5 * (low + high);
    (occupancy (std::exp (middle)) < points_per_tile ? low : high) = middle;
  }
  return (std::exp (0.5 * (low + high)));
}
