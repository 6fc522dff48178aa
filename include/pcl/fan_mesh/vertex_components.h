/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The vertices of a triangle set joined into its components.
 */

#pragma once

#include <pcl/types.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace manifold {
/** \brief Union-find over vertices: the triangles joined in are joined through their
 * vertices (where every vertex is one fan, the same as through their edges). A
 * component's root is its smallest vertex. */
class VertexComponents {
public:
  explicit VertexComponents (std::size_t vertices) : parent_ (vertices)
  {
    std::iota (parent_.begin(), parent_.end(), index_t (0));
  }

  index_t
  root (index_t v)
  {
    while (parent_[v] != v)
      v = parent_[v] = parent_[parent_[v]];
    return (v);
  }

  void
  join (const std::array<index_t, 3>& triangle)
  {
    for (int i = 1; i < 3; ++i) {
      const index_t a = root (triangle[0]), b = root (triangle[i]);
      if (a != b)
        parent_[std::max (a, b)] = std::min (a, b);
    }
  }

private:
  std::vector<index_t> parent_;
};
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
