/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The fans of the triangles around a vertex: the groups of them joined across their
 * edges at the vertex.
 */

#pragma once

#include <pcl/types.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief The fans at \a v of \a n triangles around it, the i-th \a triangle (i) (three
 * indices, one of them \a v): two triangles sharing a vertex other than \a v are of one
 * fan (\a triangle (i) returns a copy, or a reference that stays valid while another
 * is asked for). \a fan_of[i] gets the i-th triangle's fan, the fans numbered from 0
 * in order of their first triangle. \return their number. */
template <typename TriangleOf>
std::size_t
fansAround (index_t v,
            std::size_t n,
            const TriangleOf& triangle,
            std::vector<std::uint32_t>& fan_of)
{
  fan_of.resize (n);
  std::iota (fan_of.begin(), fan_of.end(), 0u);
  const auto root = [&] (std::uint32_t i) {
    while (fan_of[i] != i)
      i = fan_of[i] = fan_of[fan_of[i]];
    return (i);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::array<index_t, 3>& a = triangle (i);
    for (std::size_t j = i + 1; j < n; ++j) {
      const std::array<index_t, 3>& b = triangle (j);
      bool shared = false; // a vertex other than v
      for (const index_t x : a)
        shared |= x != v && (b[0] == x || b[1] == x || b[2] == x);
      if (shared) {
        const std::uint32_t ri = root (static_cast<std::uint32_t> (i));
        const std::uint32_t rj = root (static_cast<std::uint32_t> (j));
        fan_of[std::max (ri, rj)] = std::min (ri, rj);
      }
    }
  }
  // A root is its fan's first triangle (a join keeps the smaller): in index order, a
  // root takes the next number and any other the number its root took before it.
  for (std::size_t i = 0; i < n; ++i)
    fan_of[i] = root (static_cast<std::uint32_t> (i));
  std::uint32_t fans = 0;
  for (std::size_t i = 0; i < n; ++i)
    fan_of[i] = fan_of[i] == i ? fans++ : fan_of[fan_of[i]];
  return (fans);
}
} // namespace fan_mesh
} // namespace pcl
