/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "delaunay_flips.h"

#include <pcl/fan_mesh/huge_pages.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace manifold {
namespace {
using Triangle = std::array<index_t, 3>;

/** The triangles around each vertex, as they change with the flips: a row per vertex
 * with room for a few more than it starts with. */
class VertexTriangles {
public:
  VertexTriangles (std::size_t vertices, const TriangleList& triangles)
  : first_ (vertices + 1, 0), count_ (vertices, 0)
  {
    for (const Triangle& t : triangles)
      for (const index_t v : t)
        ++count_[v];
    for (std::size_t v = 0; v < vertices; ++v)
      first_[v + 1] = first_[v] + count_[v] + (count_[v] > 0 ? room : 0);
    slots_.resize (first_[vertices]);
    std::fill (count_.begin(), count_.end(), 0);
    for (std::uint32_t t = 0; t < triangles.size(); ++t)
      for (const index_t v : triangles[t])
        slots_[first_[v] + count_[v]++] = t;
  }

  /** The triangle other than \a t with the edge (\a a, \a b), or none. */
  std::uint32_t
  across (const TriangleList& triangles, std::uint32_t t, index_t a, index_t b) const
  {
    for (std::size_t s = first_[a]; s < first_[a] + count_[a]; ++s)
      if (slots_[s] != t && contains (triangles[slots_[s]], b))
        return (slots_[s]);
    return (none);
  }

  bool
  hasEdge (const TriangleList& triangles, index_t a, index_t b) const
  {
    for (std::size_t s = first_[a]; s < first_[a] + count_[a]; ++s)
      if (contains (triangles[slots_[s]], b))
        return (true);
    return (false);
  }

  /** Whether \a v has room for one more triangle. */
  bool
  hasRoom (index_t v) const
  {
    return (first_[v] + count_[v] < first_[v + 1]);
  }

  void
  remove (index_t v, std::uint32_t t)
  {
    for (std::size_t s = first_[v]; s < first_[v] + count_[v]; ++s)
      if (slots_[s] == t) {
        slots_[s] = slots_[first_[v] + --count_[v]];
        return;
      }
  }

  void
  add (index_t v, std::uint32_t t)
  {
    slots_[first_[v] + count_[v]++] = t;
  }

  static constexpr std::uint32_t none = ~0u;

private:
  static constexpr std::uint32_t room = 4;

  static bool
  contains (const Triangle& t, index_t v)
  {
    return (t[0] == v || t[1] == v || t[2] == v);
  }

  LargeVector<std::size_t> first_;
  LargeVector<std::uint32_t> count_;
  LargeVector<std::uint32_t> slots_;
};

/** Whether the angles at \a c and \a d opposite the edge (\a a, \a b) sum to more
 * than pi: sin (alpha + beta) < 0, without trigonometry. Two angles of at most a right
 * angle each (most edges) do not, which their cosines tell first. */
bool
opposedAnglesExceedPi (const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c,
                       const Eigen::Vector3d& d)
{
  const Eigen::Vector3d ca = a - c, cb = b - c, da = a - d, db = b - d;
  if (ca.dot (cb) >= 0.0 && da.dot (db) >= 0.0)
    return (false);
  const double sine =
      ca.cross (cb).norm() * da.dot (db) + ca.dot (cb) * da.cross (db).norm();
  return (sine < -1e-12 * ca.norm() * cb.norm() * da.norm() * db.norm());
}

Eigen::Vector3d
normalOf (const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  return ((b - a).cross (c - a));
}

/** The flips of flipTowardsDelaunay over the triangles \a order (ascending), \a passes
 * passes, starting from those \a changed marks (per triangle; \a next all 0, as both
 * are left for the triangles of \a order); with \a part (per triangle), only the edges
 * whose two triangles are of one part (a part's own edges). Returns the number of
 * flips. Runs beside calls for other parts: it changes only its own triangles, and the
 * rows of their vertices. */
std::size_t
flipPasses (const PointPositions& positions,
            TriangleList& triangles,
            VertexTriangles& around,
            const LargeVector<std::uint32_t>& order,
            int passes,
            std::size_t fixed,
            const LargeVector<std::uint32_t>* part,
            LargeVector<std::uint8_t>& changed,
            LargeVector<std::uint8_t>& next)
{
  std::size_t flips = 0;
  const auto point = [&] (index_t v) { return (positions[v].cast<double>()); };
  for (int pass = 0; pass < passes; ++pass) {
    std::size_t flipped = 0;
    for (const std::uint32_t t : order)
      for (int i = 0; i < 3 && changed[t]; ++i) {
        const Triangle& first = triangles[t];
        const index_t a = first[i], b = first[(i + 1) % 3], c = first[(i + 2) % 3];
        const std::uint32_t u = around.across (triangles, t, a, b);
        if (u == VertexTriangles::none || u < fixed || (u < t && changed[u]) ||
            (part && (*part)[u] != (*part)[t]))
          continue; // a border, a fixed triangle, the pair seen from u, another part's
        const Triangle& second = triangles[u];
        index_t d = -1;
        for (const index_t x : second)
          if (x != a && x != b)
            d = x;
        if (d < 0 || d == c || !around.hasRoom (c) || !around.hasRoom (d))
          continue;
        const Eigen::Vector3d pa = point (a), pb = point (b), pc = point (c),
                              pd = point (d);
        if (!opposedAnglesExceedPi (pa, pb, pc, pd) || around.hasEdge (triangles, c, d))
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
        next[t] = next[u] = 1;
        ++flipped;
      }
    flips += flipped;
    for (const std::uint32_t t : order) {
      changed[t] = next[t];
      next[t] = 0;
    }
    if (flipped == 0)
      break;
  }
  for (const std::uint32_t t : order)
    changed[t] = 0;
  return (flips);
}
} // namespace

std::size_t
flipTowardsDelaunay (const PointPositions& positions,
                     TriangleList& triangles,
                     int passes,
                     std::size_t fixed,
                     const std::vector<std::uint32_t>* part_of,
                     int threads)
{
  VertexTriangles around (positions.size(), triangles);
  const std::uint32_t count = static_cast<std::uint32_t> (triangles.size());
  const std::uint32_t first =
      static_cast<std::uint32_t> (std::min<std::size_t> (fixed, count));
  LargeVector<std::uint8_t> changed (count, 0), next (count, 0);
  std::size_t flips = 0;
  LargeVector<std::uint32_t> rest;
  if (part_of) {
    // Per triangle, its part: that of its points when they share one (none otherwise,
    // and for the fixed ones); the triangles of each part, and the points at a
    // border, those of a triangle in none.
    constexpr std::uint32_t none = ~0u;
    LargeVector<std::uint32_t> part (count, none);
    LargeVector<std::uint8_t> border (positions.size(), 0);
    std::uint32_t parts = 0;
    for (std::uint32_t t = 0; t < count; ++t) {
      const Triangle& v = triangles[t];
      const std::uint32_t p = (*part_of)[v[0]];
      if (t >= first && p != none && (*part_of)[v[1]] == p && (*part_of)[v[2]] == p) {
        part[t] = p;
        parts = std::max (parts, p + 1);
      }
      else
        for (const index_t x : v)
          border[x] = 1;
    }
    std::vector<LargeVector<std::uint32_t>> of_part (parts);
    for (std::uint32_t t = 0; t < count; ++t)
      if (part[t] != none) {
        of_part[part[t]].push_back (t);
        changed[t] = 1;
      }
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : flips) num_threads(threads)
    for (long long p = 0; p < static_cast<long long> (parts); ++p)
      flips += flipPasses (positions,
                           triangles,
                           around,
                           of_part[p],
                           passes,
                           fixed,
                           &part,
                           changed,
                           next);
    // Then the triangles with a point at a border, and what their flips change.
    for (std::uint32_t t = first; t < count; ++t) {
      const Triangle& v = triangles[t];
      changed[t] = border[v[0]] || border[v[1]] || border[v[2]];
    }
  }
  else
    std::fill (changed.begin() + first, changed.end(), 1);
  rest.resize (count);
  std::iota (rest.begin(), rest.end(), 0u);
  flips += flipPasses (
      positions, triangles, around, rest, passes, fixed, nullptr, changed, next);
  return (flips);
}
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
