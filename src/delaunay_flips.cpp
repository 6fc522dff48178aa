/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "delaunay_flips.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace manifold {
namespace {
using Triangle = std::array<index_t, 3>;

/** The triangles around each vertex, as they change with the flips. */
class VertexTriangles {
public:
  VertexTriangles (std::size_t vertices, const TriangleList& triangles)
  : around_ (vertices)
  {
    for (std::uint32_t t = 0; t < triangles.size(); ++t)
      for (const index_t v : triangles[t])
        around_[v].push_back (t);
  }

  /** The triangle other than \a t with the edge (\a a, \a b), or none. */
  std::uint32_t
  across (const TriangleList& triangles,
          std::uint32_t t,
          index_t a,
          index_t b) const
  {
    for (const std::uint32_t u : around_[a])
      if (u != t && contains (triangles[u], b))
        return (u);
    return (none);
  }

  bool
  hasEdge (const TriangleList& triangles, index_t a, index_t b) const
  {
    for (const std::uint32_t u : around_[a])
      if (contains (triangles[u], b))
        return (true);
    return (false);
  }

  void
  replace (index_t v, std::uint32_t from, std::uint32_t to)
  {
    for (std::uint32_t& u : around_[v])
      if (u == from) {
        u = to;
        return;
      }
  }

  void
  remove (index_t v, std::uint32_t t)
  {
    auto& list = around_[v];
    for (std::size_t i = 0; i < list.size(); ++i)
      if (list[i] == t) {
        list[i] = list.back();
        list.pop_back();
        return;
      }
  }

  void
  add (index_t v, std::uint32_t t)
  {
    around_[v].push_back (t);
  }

  static constexpr std::uint32_t none = ~0u;

private:
  static bool
  contains (const Triangle& t, index_t v)
  {
    return (t[0] == v || t[1] == v || t[2] == v);
  }

  std::vector<std::vector<std::uint32_t>> around_;
};

/** The angle at \a at between the points \a a and \a b. */
double
angleAt (const Eigen::Vector3d& at, const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  const Eigen::Vector3d u = a - at, w = b - at;
  return (std::atan2 (u.cross (w).norm(), u.dot (w)));
}

Eigen::Vector3d
normalOf (const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  return ((b - a).cross (c - a));
}
} // namespace

std::size_t
flipTowardsDelaunay (const PointPositions& positions,
                     TriangleList& triangles,
                     int passes)
{
  VertexTriangles around (positions.size(), triangles);
  std::size_t flips = 0;
  const auto point = [&] (index_t v) { return (positions[v].cast<double>()); };
  for (int pass = 0; pass < passes; ++pass) {
    std::size_t flipped = 0;
    for (std::uint32_t t = 0; t < triangles.size(); ++t)
      for (int i = 0; i < 3; ++i) {
        const Triangle& first = triangles[t];
        const index_t a = first[i], b = first[(i + 1) % 3], c = first[(i + 2) % 3];
        const std::uint32_t u = around.across (triangles, t, a, b);
        if (u == VertexTriangles::none || u < t)
          continue; // a border, or the pair seen from u
        const Triangle& second = triangles[u];
        index_t d = -1;
        for (const index_t x : second)
          if (x != a && x != b)
            d = x;
        if (d < 0 || d == c || around.hasEdge (triangles, c, d))
          continue;
        const Eigen::Vector3d pa = point (a), pb = point (b), pc = point (c),
                              pd = point (d);
        if (angleAt (pc, pa, pb) + angleAt (pd, pa, pb) <= M_PI + 1e-6)
          continue;
        // The flipped pair (a, d, c), (d, b, c) must fold no more than (a, b, c),
        // (b, a, d) did, and neither may turn over.
        const Eigen::Vector3d n1 = normalOf (pa, pb, pc), n2 = normalOf (pb, pa, pd);
        const Eigen::Vector3d m1 = normalOf (pa, pd, pc), m2 = normalOf (pd, pb, pc);
        const double l1 = n1.norm(), l2 = n2.norm(), k1 = m1.norm(), k2 = m2.norm();
        if (!(k1 > 0.0 && k2 > 0.0 && l1 > 0.0 && l2 > 0.0))
          continue;
        const Eigen::Vector3d before = n1 / l1 + n2 / l2;
        if (m1.dot (before) <= 0.0 || m2.dot (before) <= 0.0 ||
            m1.dot (m2) / (k1 * k2) < n1.dot (n2) / (l1 * l2))
          continue;
        triangles[t] = {a, d, c};
        triangles[u] = {d, b, c};
        around.remove (a, u); // a keeps t, b keeps u
        around.remove (b, t);
        around.add (c, u);
        around.add (d, t);
        ++flipped;
      }
    flips += flipped;
    if (flipped == 0)
      break;
  }
  return (flips);
}
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
