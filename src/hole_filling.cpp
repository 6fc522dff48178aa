/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "hole_filling.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl {
namespace fan_mesh {
namespace manifold {
namespace {
using Triangle = std::array<index_t, 3>;

/** (l1² + l2² + l3²) / (4 √3 area): 1 for an equilateral triangle, growing as it thins;
 * infinite when degenerate. */
double
irregularity (const PointPositions& positions, index_t a, index_t b, index_t c)
{
  const Eigen::Vector3d pa = positions[a].cast<double>();
  const Eigen::Vector3d ab = positions[b].cast<double>() - pa;
  const Eigen::Vector3d ac = positions[c].cast<double>() - pa;
  const double area = 0.5 * ab.cross (ac).norm();
  const double squares = ab.squaredNorm() + ac.squaredNorm() + (ac - ab).squaredNorm();
  return (area > 0.0 ? squares / (4.0 * std::sqrt (3.0) * area)
                     : std::numeric_limits<double>::infinity());
}

/** Whether the segment from \a p to \a q crosses the triangle (\a a, \a b, \a c) inside
 * both: away from the segment's ends and from the triangle's border. */
bool
segmentCrossesTriangle (const Eigen::Vector3d& p,
                        const Eigen::Vector3d& q,
                        const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c)
{
  constexpr double margin = 1e-6;
  const Eigen::Vector3d d = q - p, e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross (e2);
  const double det = e1.dot (h);
  if (!(std::abs (det) > 1e-12 * d.norm() * e1.norm() * e2.norm()))
    return (false); // parallel, or degenerate
  const Eigen::Vector3d s = p - a;
  const double u = s.dot (h) / det;
  if (u <= margin || u >= 1.0 - margin)
    return (false);
  const Eigen::Vector3d r = s.cross (e1);
  const double v = d.dot (r) / det;
  const double t = e2.dot (r) / det;
  return (v > margin && u + v < 1.0 - margin && t > margin && t < 1.0 - margin);
}

/** Whether the corners of \a y that \a x does not have lie on one side of \a x's plane
 * (or in it): then no edge of either crosses the other. */
bool
oneSideOf (const PointPositions& positions, const Triangle& x, const Triangle& y)
{
  const Eigen::Vector3d a = positions[x[0]].cast<double>();
  const Eigen::Vector3d normal =
      (positions[x[1]].cast<double>() - a).cross (positions[x[2]].cast<double>() - a);
  bool above = false, below = false;
  for (const index_t v : y)
    if (v != x[0] && v != x[1] && v != x[2]) {
      const double side = normal.dot (positions[v].cast<double>() - a);
      above = above || side > 0.0;
      below = below || side < 0.0;
    }
  return (!(above && below));
}

/** Whether the triangles \a x and \a y cross: an edge of one through the other, away
 * from what they share. */
bool
trianglesCross (const PointPositions& positions, const Triangle& x, const Triangle& y)
{
  if (oneSideOf (positions, x, y) || oneSideOf (positions, y, x))
    return (false);
  const auto point = [&] (index_t v) { return (positions[v].cast<double>()); };
  for (int i = 0; i < 3; ++i)
    if (segmentCrossesTriangle (point (x[i]),
                                point (x[(i + 1) % 3]),
                                point (y[0]),
                                point (y[1]),
                                point (y[2])) ||
        segmentCrossesTriangle (point (y[i]),
                                point (y[(i + 1) % 3]),
                                point (x[0]),
                                point (x[1]),
                                point (x[2])))
      return (true);
  return (false);
}

/** Whether a triangle of \a closing crosses another of it, or one the mesh has at a
 * vertex of \a loop. */
bool
crossesItselfOrAround (const VertexFans& fans,
                       const PointPositions& positions,
                       const std::vector<index_t>& loop,
                       const TriangleList& closing)
{
  for (std::size_t i = 0; i < closing.size(); ++i)
    for (std::size_t j = i + 1; j < closing.size(); ++j)
      if (trianglesCross (positions, closing[i], closing[j]))
        return (true);
  std::vector<std::uint32_t> around, taken;
  for (const index_t v : loop) {
    fans.takenAt (v, around);
    taken.insert (taken.end(), around.begin(), around.end());
  }
  std::sort (taken.begin(), taken.end());
  taken.erase (std::unique (taken.begin(), taken.end()), taken.end());
  for (const std::uint32_t t : taken)
    for (const Triangle& c : closing)
      if (trianglesCross (positions, fans.candidate (t), c))
        return (true);
  return (false);
}
} // namespace

bool
closeLoop (const VertexFans& fans,
           const PointPositions& positions,
           const std::vector<index_t>& loop,
           LoopFit fit,
           const TriangleScreen* screen,
           TriangleList& triangles)
{
  const std::size_t n = loop.size();
  if (n < 3)
    return (false);
  constexpr double none = std::numeric_limits<double>::infinity();
  const auto at = [n] (std::size_t i, std::size_t j) { return (i * n + j); };
  const auto point = [&] (index_t v) { return (positions[v].cast<double>()); };
  // Which chords the mesh has already (a loop edge is in the mesh's triangle only).
  std::vector<std::uint8_t> taken_chord (n * n, 0);
  std::uint32_t on_edge[2];
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j)
      if (!(i == 0 && j == n - 1) && fans.takenOnEdge (loop[i], loop[j], on_edge) > 0)
        taken_chord[at (i, j)] = 1;
  // Around each loop vertex, in the tangent plane of its normal: the direction to each
  // other loop vertex, and the gap its triangles leave, counter-clockwise from the
  // previous loop vertex to the next.
  constexpr double turn = 2.0 * M_PI;
  const auto ccw = [turn] (double from, double to) {
    const double a = std::fmod (to - from, turn);
    return (a < 0.0 ? a + turn : a);
  };
  std::vector<double> direction, gap;
  if (fit == LoopFit::in_gaps) {
    direction.resize (n * n);
    gap.resize (n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::array<Eigen::Vector3f, 2> frame = fans.frame (loop[k]);
      const Eigen::Vector3f p = positions[loop[k]];
      for (std::size_t o = 0; o < n; ++o) {
        const Eigen::Vector3f d = Eigen::Vector3f (positions[loop[o]]) - p;
        direction[at (k, o)] = std::atan2 (d.dot (frame[1]), d.dot (frame[0]));
      }
      gap[k] = ccw (direction[at (k, (k + n - 1) % n)], direction[at (k, (k + 1) % n)]);
    }
  }
  // Whether the corner at loop vertex x of a triangle running x, y, z
  // (counter-clockwise from y to z) lies in x's gap.
  constexpr double slack = 1e-4;
  const auto inGap = [&] (std::size_t x, std::size_t y, std::size_t z) {
    const double start = direction[at (x, (x + n - 1) % n)];
    const double from = y == (x + n - 1) % n ? 0.0 : ccw (start, direction[at (x, y)]);
    const double to = z == (x + 1) % n ? gap[x] : ccw (start, direction[at (x, z)]);
    return (from < to && to - from < M_PI && to <= gap[x] + slack);
  };
  // The triangles run against the loop: (j, m, i) for i < m < j.
  const auto fitsGaps = [&] (std::size_t i, std::size_t m, std::size_t j) {
    return (inGap (j, m, i) && inGap (m, i, j) && inGap (i, j, m));
  };
  const auto unitNormal = [&] (index_t a, index_t b, index_t c) {
    return ((point (b) - point (a)).cross (point (c) - point (a)).normalized());
  };
  // For the folds: the unit normal of the mesh's triangle along each loop edge i (from
  // loop[i] to the next), as it runs; zero where there is none.
  std::vector<Eigen::Vector3d> edge_normal;
  if (fit == LoopFit::least_folding) {
    edge_normal.assign (n, Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < n; ++i) {
      const index_t a = loop[i], b = loop[(i + 1) % n];
      if (fans.takenOnEdge (a, b, on_edge) == 1)
        for (const index_t x : fans.candidate (on_edge[0]))
          if (x != a && x != b)
            edge_normal[i] = unitNormal (a, b, x);
    }
  }
  // The best triangulation of the polygon loop[i..j]: fold[i][j], the largest fold
  // (1 - the cosine between two normals) across one of its edges (0 when the fit is
  // in_gaps), then cost[i][j], the sum of its irregularities, are the least there
  // are; split[i][j] is its apex, and normal[i][j] the unit normal of its triangle on
  // the chord (i, j).
  std::vector<double> cost (n * n, 0.0), fold (n * n, 0.0);
  std::vector<std::uint32_t> split (n * n, 0);
  std::vector<Eigen::Vector3d> normal (fit == LoopFit::least_folding ? n * n : 0);
  const auto foldOn = [&] (const Eigen::Vector3d& own, std::size_t i, std::size_t j) {
    const Eigen::Vector3d& other = j == i + 1 ? edge_normal[i] : normal[at (i, j)];
    return (other.isZero() ? 0.0 : 1.0 - own.dot (other));
  };
  for (std::size_t length = 2; length < n; ++length)
    for (std::size_t i = 0; i + length < n; ++i) {
      const std::size_t j = i + length;
      double best = none, best_fold = none;
      if (!taken_chord[at (i, j)])
        for (std::size_t m = i + 1; m < j; ++m) {
          const double below = cost[at (i, m)] + cost[at (m, j)];
          double folds = 0.0;
          Eigen::Vector3d own = Eigen::Vector3d::Zero();
          if (fit == LoopFit::least_folding) {
            own = unitNormal (loop[j], loop[m], loop[i]);
            folds = std::max ({fold[at (i, m)],
                               fold[at (m, j)],
                               foldOn (own, i, m),
                               foldOn (own, m, j),
                               length == n - 1 && !edge_normal[j].isZero()
                                   ? 1.0 - own.dot (edge_normal[j])
                                   : 0.0});
          }
          if (folds > best_fold || (folds == best_fold && !(below < best)))
            continue;
          const double sum =
              below + irregularity (positions, loop[i], loop[m], loop[j]);
          if (!(sum < none) || (folds == best_fold && !(sum < best)) ||
              (fit == LoopFit::in_gaps && !fitsGaps (i, m, j)) ||
              (screen && !screen->admits ({loop[j], loop[m], loop[i]})))
            continue;
          best = sum;
          best_fold = folds;
          split[at (i, j)] = static_cast<std::uint32_t> (m);
          if (fit == LoopFit::least_folding)
            normal[at (i, j)] = own;
        }
      cost[at (i, j)] = best;
      fold[at (i, j)] = best_fold;
    }
  if (!(cost[at (0, n - 1)] < none))
    return (false);
  // A closing folds no more than the mesh's triangles along the loop differ already.
  if (fit == LoopFit::least_folding) {
    double spread = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (!edge_normal[i].isZero() && !edge_normal[j].isZero())
          spread = std::max (spread, 1.0 - edge_normal[i].dot (edge_normal[j]));
    if (fold[at (0, n - 1)] > spread)
      return (false);
  }
  // The loop runs along its edges as the mesh's triangles do: the new ones run back.
  TriangleList closing;
  std::vector<std::pair<std::size_t, std::size_t>> pending{{0, n - 1}};
  while (!pending.empty()) {
    const auto [i, j] = pending.back();
    pending.pop_back();
    if (j - i < 2)
      continue;
    const std::size_t m = split[at (i, j)];
    closing.push_back ({loop[j], loop[m], loop[i]});
    pending.emplace_back (i, m);
    pending.emplace_back (m, j);
  }
  if (crossesItselfOrAround (fans, positions, loop, closing))
    return (false);
  triangles.insert (triangles.end(), closing.begin(), closing.end());
  return (true);
}

void
traceBoundaryLoops (const std::vector<index_t>& next,
                    std::size_t max_edges,
                    std::vector<std::vector<index_t>>& loops,
                    std::vector<index_t>& long_starts)
{
  loops.clear();
  long_starts.clear();
  const std::size_t vertices = next.size();
  std::vector<std::uint8_t> visited (vertices, 0);
  std::vector<index_t> loop;
  for (std::size_t start = 0; start < vertices; ++start) {
    if (next[start] < 0 || visited[start])
      continue;
    loop.clear();
    index_t v = static_cast<index_t> (start);
    while (v >= 0 && !visited[v]) {
      visited[v] = 1;
      if (loop.size() <= max_edges)
        loop.push_back (v);
      v = next[v];
    }
    const bool closed = v == static_cast<index_t> (start);
    if (closed && loop.size() <= max_edges)
      loops.push_back (loop);
    else
      long_starts.push_back (static_cast<index_t> (start));
  }
}
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
