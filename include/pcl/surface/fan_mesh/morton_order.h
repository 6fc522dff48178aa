/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/surface/fan_mesh/huge_pages.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstdint>
#include <iterator>
#include <limits>
#include <utility>

namespace pcl
{
  namespace fan_mesh
  {
    /** \brief \a indices (finite points of \a cloud) in Morton (Z-order) of their positions in their
      * bounding box, equal codes (coincident points only) by index: a spatial order, cache friendly
      * for work that visits each point's neighbours, and independent of the input order's quirks.
      * O(n) (LSD radix sort). */
    template <typename PointT> Indices
    mortonOrder (const pcl::PointCloud<PointT>& cloud, const Indices& indices)
    {
      Eigen::Vector3d lower = Eigen::Vector3d::Constant (std::numeric_limits<double>::max ());
      Eigen::Vector3d upper = -lower;
      for (const index_t index : indices)
      {
        const Eigen::Vector3d p = cloud[index].getVector3fMap ().template cast<double> ();
        lower = lower.cwiseMin (p);
        upper = upper.cwiseMax (p);
      }
      constexpr double cells = (1u << 21) - 1;  // 21 bits per axis fill a 63-bit Morton code
      const double extent = (upper - lower).maxCoeff ();
      const double scale = extent > 0.0 ? cells / extent : 0.0;
      const auto spread = [] (std::uint64_t v)
      {
        v &= 0x1fffff;
        v = (v | v << 32) & 0x1f00000000ffffULL;
        v = (v | v << 16) & 0x1f0000ff0000ffULL;
        v = (v | v << 8) & 0x100f00f00f00f00fULL;
        v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return (v);
      };
      LargeVector<std::pair<std::uint64_t, index_t>> keyed;
      keyed.reserve (indices.size ());
      for (const index_t index : indices)
      {
        const Eigen::Vector3d cell = (cloud[index].getVector3fMap ().template cast<double> () - lower) * scale;
        keyed.emplace_back (spread (static_cast<std::uint64_t> (cell.x ())) |
                            spread (static_cast<std::uint64_t> (cell.y ())) << 1 |
                            spread (static_cast<std::uint64_t> (cell.z ())) << 2, index);
      }
      // Stable LSD radix sort on the 63-bit key (several times faster than std::sort on millions of
      // points), then equal keys (coincident points only) ordered by index: the (key, index) order.
      LargeVector<std::pair<std::uint64_t, index_t>> buffer (keyed.size ());
      for (int shift = 0; shift < 64; shift += 8)
      {
        std::array<std::size_t, 257> start {};
        for (const auto& k : keyed)
          ++start[((k.first >> shift) & 0xff) + 1];
        if (std::any_of (start.begin () + 1, start.end (), [&] (std::size_t c) { return (c == keyed.size ()); }))
          continue;  // every key has the same byte here
        for (std::size_t b = 1; b < start.size (); ++b)
          start[b] += start[b - 1];
        for (const auto& k : keyed)
          buffer[start[(k.first >> shift) & 0xff]++] = k;
        keyed.swap (buffer);
      }
      for (std::size_t i = 0, j; i < keyed.size (); i = j)
      {
        for (j = i + 1; j < keyed.size () && keyed[j].first == keyed[i].first; ++j) {}
        if (j - i > 1)
          std::sort (keyed.begin () + i, keyed.begin () + j);
      }
      Indices order;
      reserveOnHugePages (order, keyed.size ());
      std::transform (keyed.begin (), keyed.end (), std::back_inserter (order), [] (const auto& k) { return (k.second); });
      return (order);
    }
  } // namespace fan_mesh
} // namespace pcl
