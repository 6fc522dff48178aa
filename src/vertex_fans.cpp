/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "vertex_fans.h"

#include <pcl/fan_mesh/fans_around.h>
#include <pcl/surface/fan_mesh/triangle_screen.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace pcl {
namespace fan_mesh {
namespace manifold {
namespace {
/** The direction of (x, y) as a pseudo-angle (monotonic in the angle, 0 at +x, a full
 * turn 65536), without trigonometry. */
inline Direction
directionOf (float x, float y)
{
  const float ax = std::abs (x), ay = std::abs (y);
  const float r = ay / (ax + ay); // 0 .. 1 within a quadrant
  float turn;                     // 0 .. 4
  if (y >= 0.0f)
    turn = x >= 0.0f ? r : 2.0f - r;
  else
    turn = x < 0.0f ? 2.0f + r : 4.0f - r;
  // Rounded to nearest by truncation (turn is not negative): no call to lround.
  return (static_cast<Direction> (static_cast<std::uint32_t> (turn * 16384.0f + 0.5f) &
                                  0xFFFFu));
}

/** A unit vector perpendicular to the unit vector \a n. */
inline Eigen::Vector3f
perpendicularTo (const Eigen::Vector3f& n)
{
  const Eigen::Vector3f axis = std::abs (n.x()) < 0.6f   ? Eigen::Vector3f::UnitX()
                               : std::abs (n.y()) < 0.6f ? Eigen::Vector3f::UnitY()
                                                         : Eigen::Vector3f::UnitZ();
  return (n.cross (axis).normalized());
}
} // namespace

VertexFans::VertexFans (const PointPositions& positions, const TriangleList& candidates)
: positions_ (positions), candidates_ (candidates)
{
  const std::size_t n = positions.size();
  first_.assign (n + 1, 0);
  for (const Triangle& t : candidates)
    for (const index_t v : t)
      ++first_[static_cast<std::size_t> (v) + 1];
  for (std::size_t v = 0; v < n; ++v)
    first_[v + 1] += first_[v];
  entries_.resize (first_[n]);
  {
    std::vector<std::size_t> next (first_.begin(), first_.end() - 1);
    for (std::size_t t = 0; t < candidates.size(); ++t)
      for (int i = 0; i < 3; ++i) {
        entries_[next[candidates[t][i]]++].triangle = static_cast<std::uint32_t> (t);
      }
  }
  taken_.assign (candidates.size(), 0);
  taken_at_.assign (n, 0);
}

void
VertexFans::frameVertices (const std::vector<std::uint8_t>& left_out, int threads)
{
  const std::size_t n = positions_.size();
  const PointPositions& positions = positions_;
  normals_.resize (n);
#pragma omp parallel for schedule(dynamic, 4096) num_threads(threads)
  for (long long v = 0; v < static_cast<long long> (n); ++v) {
    Eigen::Vector3f normal = Eigen::Vector3f::Zero(), reference = normal;
    const Eigen::Vector3f p0 = positions[static_cast<index_t> (v)];
    for (std::size_t e = first_[v]; e < first_[v + 1]; ++e) {
      if (!left_out.empty() && left_out[entries_[e].triangle])
        continue;
      const auto others = othersOf (static_cast<index_t> (v), entries_[e].triangle);
      const Eigen::Vector3f cross = (Eigen::Vector3f (positions[others[0]]) - p0)
                                        .cross (positions[others[1]] - p0);
      if (reference.isZero())
        reference = cross;
      normal += reference.dot (cross) < 0.0f ? -cross : cross;
    }
    const float length = normal.norm();
    setNormal (static_cast<index_t> (v),
               length > 0.0f && std::isfinite (length)
                   ? Eigen::Vector3f (normal / length)
                   : Eigen::Vector3f::UnitZ());
  }
}

std::vector<float>
VertexFans::edgeSpacings (int threads) const
{
  return (medianEdgeLengths (
      positions_,
      [&] (index_t v, const auto& add) {
        for (std::size_t e = first_[v]; e < first_[v + 1]; ++e)
          for (const index_t u : othersOf (v, entries_[e].triangle))
            add (u);
      },
      threads));
}

void
VertexFans::setNormal (index_t v, const Eigen::Vector3f& normal)
{
  normals_[v] = normal;
  const std::array<Eigen::Vector3f, 2> frame = frameOf (normal);
  for (std::size_t e = first_[v]; e < first_[v + 1]; ++e) {
    Entry& entry = entries_[e];
    const auto others = othersOf (v, entry.triangle);
    entry.corner = cornerAt (v, frame, others[0], others[1]);
  }
}

std::array<Eigen::Vector3f, 2>
VertexFans::frameOf (const Eigen::Vector3f& normal)
{
  const Eigen::Vector3f first = perpendicularTo (normal);
  return {first, normal.cross (first)};
}

Corner
VertexFans::cornerAt (index_t vertex,
                      const std::array<Eigen::Vector3f, 2>& frame,
                      index_t a,
                      index_t b) const
{
  const Eigen::Vector3f p = positions_[vertex];
  const Eigen::Vector3f to_a = Eigen::Vector3f (positions_[a]) - p;
  const Eigen::Vector3f to_b = Eigen::Vector3f (positions_[b]) - p;
  const float ax = to_a.dot (frame[0]), ay = to_a.dot (frame[1]);
  const float bx = to_b.dot (frame[0]), by = to_b.dot (frame[1]);
  const float cross = ax * by - ay * bx;
  Corner corner;
  if (!(std::abs (cross) > 1e-6f * (ax * ax + ay * ay + bx * bx + by * by)))
    return (corner); // no width (or not finite)
  const Direction da = directionOf (ax, ay), db = directionOf (bx, by);
  corner.start = cross > 0.0f ? da : db;
  corner.width = static_cast<Direction> (cross > 0.0f ? db - da : da - db);
  return (corner);
}

std::size_t
VertexFans::locate (index_t vertex, std::uint32_t t) const
{
  std::size_t e = first_[vertex];
  while (entries_[e].triangle != t)
    ++e;
  return (e);
}

std::uint32_t
VertexFans::find (index_t a, index_t b, index_t c) const
{
  if (a == b || b == c || c == a)
    return (none);
  for (std::size_t e = first_[a]; e < first_[a + 1]; ++e) {
    const std::uint32_t t = entries_[e].triangle;
    if (hasVertex (t, b) && hasVertex (t, c))
      return (t);
  }
  return (none);
}

void
VertexFans::releaseIndex()
{
  decltype (first_)().swap (first_);
  decltype (taken_at_)().swap (taken_at_);
  decltype (entries_)().swap (entries_);
  decltype (normals_)().swap (normals_);
}

void
VertexFans::take (std::uint32_t t)
{
  taken_[t] = 1;
  for (const index_t v : candidates_[t]) // to the end of the row's taken ones
    std::swap (entries_[locate (v, t)], entries_[first_[v] + taken_at_[v]++]);
}

void
VertexFans::drop (std::uint32_t t)
{
  taken_[t] = 0;
  for (const index_t v : candidates_[t])
    std::swap (entries_[locate (v, t)], entries_[first_[v] + --taken_at_[v]]);
}

std::size_t
VertexFans::takenFans (index_t vertex, std::vector<std::uint32_t>& fan_of) const
{
  const std::size_t first = first_[vertex];
  return (fansAround (
      vertex,
      taken_at_[vertex],
      [&] (std::size_t i) -> const Triangle& {
        return (candidates_[entries_[first + i].triangle]);
      },
      fan_of));
}

int
VertexFans::takenOnEdge (index_t a, index_t b, std::uint32_t* triangles) const
{
  int found = 0;
  const std::size_t end = first_[a] + taken_at_[a];
  for (std::size_t e = first_[a]; e < end && found < 2; ++e)
    if (hasVertex (entries_[e].triangle, b))
      triangles[found++] = entries_[e].triangle;
  return (found);
}

void
VertexFans::takenAt (index_t vertex, std::vector<std::uint32_t>& triangles) const
{
  triangles.clear();
  const std::size_t end = first_[vertex] + taken_at_[vertex];
  for (std::size_t e = first_[vertex]; e < end; ++e)
    triangles.push_back (entries_[e].triangle);
}

Corner
VertexFans::cornerOf (std::uint32_t t, index_t vertex) const
{
  return (entries_[locate (vertex, t)].corner);
}

Fit
VertexFans::fitAt (index_t vertex,
                   const Corner& corner,
                   index_t other,
                   std::uint32_t& on_edge) const
{
  on_edge = none;
  if (corner.width == 0)
    return (Fit::degenerate);
  int on_edges = 0;
  bool overlap = false;
  // A triangle on the edge to other has a side of its corner where this corner has one
  // (the same direction, worked out the same way): only such a triangle, or one whose
  // corner has no sides, is read.
  const Direction sides[2] = {corner.start,
                              static_cast<Direction> (corner.start + corner.width)};
  const std::size_t end = first_[vertex] + taken_at_[vertex];
  for (std::size_t e = first_[vertex]; e < end; ++e) {
    const Entry& entry = entries_[e];
    const Direction start = entry.corner.start,
                    stop = static_cast<Direction> (start + entry.corner.width);
    if ((entry.corner.width == 0 || start == sides[0] || start == sides[1] ||
         stop == sides[0] || stop == sides[1]) &&
        hasVertex (entry.triangle, other)) {
      if (on_edges++ == 0)
        on_edge = entry.triangle;
    }
    overlap |= entry.corner.overlaps (corner);
  }
  return (on_edges >= 2 ? Fit::edge : overlap ? Fit::overlap : Fit::fits);
}

Fit
VertexFans::fit (std::uint32_t t, std::uint32_t* on_edges) const
{
  const Triangle& v = candidates_[t];
  Fit worst = Fit::fits;
  std::uint32_t on_edge[3];
  for (int i = 0; i < 3 && worst != Fit::edge; ++i) {
    const Fit at =
        fitAt (v[i], entries_[locate (v[i], t)].corner, v[(i + 1) % 3], on_edge[i]);
    if (at != Fit::fits && (worst == Fit::fits || at == Fit::edge))
      worst = at;
  }
  if (worst == Fit::fits && on_edges)
    std::copy (on_edge, on_edge + 3, on_edges);
  return (worst);
}

} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
