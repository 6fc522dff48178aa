/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Exact point-to-triangle-set distance through a uniform hashed grid of the triangles.
 */

#include "eval/triangle_distance.h"

#include "eval/cell_item_index.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>

namespace fan_mesh_tools {
using namespace detail;
namespace {

double
segmentDistanceSquared (const Eigen::Vector3d& p,
                        const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b)
{
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp ((p - a).dot (ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).squaredNorm();
}

/** Closest-point regions of Ericson, Real-Time Collision Detection, 5.1.5; degenerate
 * triangles fall back to their edges. */
double
pointTriangleDistanceSquared (const Eigen::Vector3d& p,
                              const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c)
{
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  if (ab.cross (ac).squaredNorm() <= 0.0)
    return std::min ({segmentDistanceSquared (p, a, b),
                      segmentDistanceSquared (p, b, c),
                      segmentDistanceSquared (p, a, c)});
  const double d1 = ab.dot (ap), d2 = ac.dot (ap);
  if (d1 <= 0.0 && d2 <= 0.0)
    return ap.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot (bp), d4 = ac.dot (bp);
  if (d3 >= 0.0 && d4 <= d3)
    return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
    return (ap - (d1 / (d1 - d3)) * ab).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot (cp), d6 = ac.dot (cp);
  if (d6 >= 0.0 && d5 <= d6)
    return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
    return (ap - (d2 / (d2 - d6)) * ac).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return (bp - ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b)).squaredNorm();
  const double denom = va + vb + vc;
  if (!(denom > 0.0))
    return std::min ({segmentDistanceSquared (p, a, b),
                      segmentDistanceSquared (p, b, c),
                      segmentDistanceSquared (p, a, c)});
  return (ap - (vb / denom) * ab - (vc / denom) * ac).squaredNorm();
}

double
distanceSquared (const Eigen::Vector3d& p,
                 const std::vector<Eigen::Vector3f>& v,
                 const Triangle& t)
{
  return pointTriangleDistanceSquared (
      p, vertex (v, t[0]), vertex (v, t[1]), vertex (v, t[2]));
}

/** Keys of the cells of a triangle: those of its bounding box that its plane crosses
 * (all of the box when the triangle is too thin for a reliable normal). */
template <typename Visitor>
void
forEachTriangleCell (const CellItemIndex& g,
                     const Eigen::Vector3d& a,
                     const Eigen::Vector3d& b,
                     const Eigen::Vector3d& c,
                     Visitor visit)
{
  const Index3 lo = g.cellOf (a.cwiseMin (b).cwiseMin (c)),
               hi = g.cellOf (a.cwiseMax (b).cwiseMax (c));
  const Eigen::Vector3d n = (b - a).cross (c - a);
  const double longest2 =
      std::max ({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  const bool use_plane = n.norm() > 1e-6 * longest2;
  const double slack = n.cwiseAbs().sum() * g.cell * (0.5 + 1e-6);
  for (std::int64_t z = lo.z(); z <= hi.z(); ++z)
    for (std::int64_t y = lo.y(); y <= hi.y(); ++y)
      for (std::int64_t x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3d centre =
            g.origin + g.cell * Eigen::Vector3d (x + 0.5, y + 0.5, z + 0.5);
        if (!use_plane || std::abs (n.dot (centre - a)) <= slack)
          visit (packKey (Index3 (x, y, z)));
      }
}

/** Cell width: the median of the triangles' mean edge lengths, widened while their
 * bounding boxes would span more than 32 cells per triangle on average (a few huge
 * triangles among small ones). */
double
chooseCellSize (const std::vector<Eigen::Vector3f>& v,
                const std::vector<Triangle>& triangles,
                double extent)
{
  std::vector<float> edge (triangles.size());
  std::vector<Eigen::Vector3f> size (triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Eigen::Vector3f &a = v[triangles[i][0]], &b = v[triangles[i][1]],
                          &c = v[triangles[i][2]];
    edge[i] = ((b - a).norm() + (c - b).norm() + (a - c).norm()) / 3.0f;
    size[i] = a.cwiseMax (b).cwiseMax (c) - a.cwiseMin (b).cwiseMin (c);
  }
  std::nth_element (edge.begin(), edge.begin() + edge.size() / 2, edge.end());
  double cell = std::max<double> (edge[edge.size() / 2], extent / (1 << 20));
  if (!(cell > 0.0))
    return 1.0;
  for (;; cell *= 1.5) {
    double spanned = 0.0; // expected cells of the bounding boxes
    for (const auto& s : size)
      spanned += (s.x() / cell + 1.0) * (s.y() / cell + 1.0) * (s.z() / cell + 1.0);
    if (spanned <= 32.0 * triangles.size())
      return cell;
  }
}

} // namespace

struct TriangleDistance::TriangleCells {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Triangle> triangles; ///< valid ones, in cell order
  CellItemIndex cells;
  mutable std::once_flag tree_once;
  mutable std::unique_ptr<const CellTree> tree; ///< built on the first far query

  explicit TriangleCells (const TriangleSoup& mesh);

  void
  visitSlot (std::int64_t slot, const Eigen::Vector3d& p, double& best_squared) const
  {
    for (std::uint32_t i = slot < 0 ? 0 : cells.begin[slot];
         slot >= 0 && i < cells.end[slot];
         ++i)
      best_squared = std::min (
          best_squared, distanceSquared (p, vertices, triangles[cells.items[i]]));
  }
};

TriangleDistance::TriangleCells::TriangleCells (const TriangleSoup& mesh)
: vertices (mesh.vertices)
{
  Eigen::AlignedBox3d box;
  for (const auto& t : mesh.triangles)
    if (*std::max_element (t.begin(), t.end()) < vertices.size()) {
      triangles.push_back (t);
      for (const std::uint32_t i : t)
        box.extend (vertex (vertices, i));
    }
  if (triangles.empty())
    return;
  cells = CellItemIndex (
      box, chooseCellSize (vertices, triangles, box.diagonal().maxCoeff()));
  // Sorted by the cell of the centroid, so that the registrations stay cache-local.
  std::vector<std::pair<std::uint64_t, Triangle>> keyed (triangles.size());
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    const Eigen::Vector3d centroid =
        (vertex (vertices, t[0]) + vertex (vertices, t[1]) + vertex (vertices, t[2])) /
        3.0;
    keyed[i] = {packKey (cells.cellOf (centroid)), t};
  }
  std::sort (keyed.begin(), keyed.end());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    triangles[i] = keyed[i].second;
    distinct += (i == 0 || keyed[i].first != keyed[i - 1].first) ? 1 : 0;
  }
  keyed = {};
  cells.fill (
      [this] (auto visit) {
        for (std::uint32_t i = 0; i < triangles.size(); ++i) {
          const Triangle& t = triangles[i];
          forEachTriangleCell (cells,
                               vertex (vertices, t[0]),
                               vertex (vertices, t[1]),
                               vertex (vertices, t[2]),
                               [&] (std::uint64_t key) { visit (key, i); });
        }
      },
      distinct + distinct / 2);
}

TriangleDistance::TriangleDistance (const TriangleSoup& mesh)
: cells_ (std::make_shared<const TriangleCells> (mesh))
{}

double
TriangleDistance::distance (const Eigen::Vector3f& point) const
{
  const TriangleCells& g = *cells_;
  if (g.triangles.empty())
    return kInf;
  const Eigen::Vector3d p = point.cast<double>();
  double best_squared = kInf;
  const auto visit = [&g, &p] (std::int64_t slot, double& best) {
    g.visitSlot (slot, p, best);
  };
  if (ringSearch (g.cells, p, 2, best_squared, visit)) // else far from the surface
    return std::sqrt (best_squared);
  std::call_once (g.tree_once,
                  [&g] { g.tree = std::make_unique<const CellTree> (g.cells); });
  return farSearch (g.cells, *g.tree, p, best_squared, visit);
}

bool
TriangleDistance::within (const Eigen::Vector3f& point, double radius) const
{
  const TriangleCells& g = *cells_;
  if (g.triangles.empty() || !(radius >= 0.0))
    return false;
  const Eigen::Vector3d p = point.cast<double>();
  const Eigen::Array3d lo =
      ((p.array() - radius - g.cells.origin.array()) / g.cells.cell).floor();
  const Eigen::Array3d hi =
      ((p.array() + radius - g.cells.origin.array()) / g.cells.cell).floor();
  const Eigen::Array3d top = (g.cells.count - 1).cast<double>();
  if ((hi < 0.0).any() || (lo > top).any())
    return false;
  const Index3 from = lo.max (0.0).cast<std::int64_t>(),
               to = hi.min (top).cast<std::int64_t>();
  if ((to - from + 1).prod() >
      64) // a radius of several cells: the ring search is cheaper
    return distance (point) <= radius;
  const double r2 = radius * radius;
  for (std::int64_t z = from.z(); z <= to.z(); ++z)
    for (std::int64_t y = from.y(); y <= to.y(); ++y)
      for (std::int64_t x = from.x(); x <= to.x(); ++x) {
        const std::int64_t slot = g.cells.slotOf (packKey (Index3 (x, y, z)));
        for (std::uint32_t i = slot < 0 ? 0 : g.cells.begin[slot];
             slot >= 0 && i < g.cells.end[slot];
             ++i)
          if (distanceSquared (p, g.vertices, g.triangles[g.cells.items[i]]) <= r2)
            return true;
      }
  return false;
}

} // namespace fan_mesh_tools
