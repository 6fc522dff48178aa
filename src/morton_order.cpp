/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/fan_mesh/radix_sort.h>
#include <pcl/surface/fan_mesh/fan_walk.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace pcl {
namespace fan_mesh {
Indices
mortonOrder (const PointPositions& positions,
             const Indices& indices,
             std::size_t* copies)
{
  Eigen::Vector3d lower =
      Eigen::Vector3d::Constant (std::numeric_limits<double>::max());
  Eigen::Vector3d upper = -lower;
  for (const index_t index : indices) {
    const Eigen::Vector3d p = positions[index].cast<double>();
    lower = lower.cwiseMin (p);
    upper = upper.cwiseMax (p);
  }
  constexpr double cells = (1u << 21) - 1; // 21 bits per axis fill a 63-bit Morton code
  const double extent = (upper - lower).maxCoeff();
  const double scale = extent > 0.0 ? cells / extent : 0.0;
  const auto spread = [] (std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return (v);
  };
  LargeVector<std::pair<std::uint64_t, index_t>> keyed;
  keyed.reserve (indices.size());
  for (const index_t index : indices) {
    const Eigen::Vector3d cell = (positions[index].cast<double>() - lower) * scale;
    keyed.emplace_back (spread (static_cast<std::uint64_t> (cell.x())) |
                            spread (static_cast<std::uint64_t> (cell.y())) << 1 |
                            spread (static_cast<std::uint64_t> (cell.z())) << 2,
                        index);
  }
  // Stable LSD radix sort on the 63-bit key (several times faster than std::sort on
  // millions of points), then equal keys (coincident points only) ordered by index: the
  // (key, index) order.
  LargeVector<std::pair<std::uint64_t, index_t>> buffer;
  radixSort<8> (keyed, buffer, 64, [] (const std::pair<std::uint64_t, index_t>& k) {
    return (k.first);
  });
  // Copies of a position share its code: in each run of equal codes, the points are
  // sorted by (position, index), and those after the first of a position are copies.
  constexpr index_t copy = -1;
  std::vector<std::pair<std::array<float, 3>, std::size_t>> run;
  if (copies)
    *copies = 0;
  for (std::size_t i = 0, j; i < keyed.size(); i = j) {
    for (j = i + 1; j < keyed.size() && keyed[j].first == keyed[i].first; ++j) {
    }
    if (j - i < 2)
      continue;
    std::sort (keyed.begin() + i, keyed.begin() + j);
    if (!copies)
      continue;
    run.clear();
    for (std::size_t r = i; r < j; ++r) {
      const auto p = positions[keyed[r].second];
      run.push_back ({{p.x(), p.y(), p.z()}, r}); // r: in index order within the run
    }
    std::sort (run.begin(), run.end());
    for (std::size_t r = 1; r < run.size(); ++r)
      if (run[r].first == run[r - 1].first) {
        keyed[run[r].second].second = copy;
        ++*copies;
      }
  }
  Indices order;
  reserveOnHugePages (order, keyed.size() - (copies ? *copies : 0));
  for (const auto& k : keyed)
    if (k.second != copy)
      order.push_back (k.second);
  return (order);
}
} // namespace fan_mesh
} // namespace pcl
