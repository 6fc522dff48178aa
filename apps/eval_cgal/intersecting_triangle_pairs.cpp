/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval_cgal/intersecting_triangle_pairs.h"

#include <CGAL/box_intersection_d.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <vector>

namespace fan_mesh_tools {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
/// the bounding box of a triangle, exact in float as its positions are; its handle is
/// the triangle (and its id the triangle's address)
using TriangleBox =
    CGAL::Box_intersection_d::Box_with_handle_d<float, 3, const Triangle*>;

bool
shareVertex (const Triangle& a, const Triangle& b)
{
  for (const std::uint32_t v : a)
    if (std::find (b.begin(), b.end(), v) != b.end())
      return (true);
  return (false);
}

Kernel::Triangle_3
shapeOf (const TriangleSoup& mesh, const Triangle& t)
{
  const auto point = [&mesh] (std::uint32_t v) {
    const Eigen::Vector3f& p = mesh.vertices[v];
    return (Kernel::Point_3 (p.x(), p.y(), p.z()));
  };
  return (Kernel::Triangle_3 (point (t[0]), point (t[1]), point (t[2])));
}
} // namespace

IntersectingTrianglePairs
countIntersectingTrianglePairs (const TriangleSoup& mesh)
{
  IntersectingTrianglePairs found;
  std::vector<TriangleBox> boxes;
  boxes.reserve (mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) {
    if (shapeOf (mesh, t).is_degenerate()) {
      ++found.degenerate;
      continue;
    }
    float low[3], high[3];
    for (int axis = 0; axis < 3; ++axis) {
      low[axis] = high[axis] = mesh.vertices[t[0]][axis];
      for (int k = 1; k < 3; ++k) {
        low[axis] = std::min (low[axis], mesh.vertices[t[k]][axis]);
        high[axis] = std::max (high[axis], mesh.vertices[t[k]][axis]);
      }
    }
    boxes.emplace_back (low, high, &t);
  }
  CGAL::box_self_intersection_d (
      boxes.begin(), boxes.end(), [&] (const TriangleBox& a, const TriangleBox& b) {
        if (!shareVertex (*a.handle(), *b.handle()) &&
            CGAL::do_intersect (shapeOf (mesh, *a.handle()),
                                shapeOf (mesh, *b.handle())))
          ++found.pairs;
      });
  return (found);
}
} // namespace fan_mesh_tools
