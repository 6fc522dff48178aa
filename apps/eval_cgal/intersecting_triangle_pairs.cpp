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
/// the bounding box of a triangle, with its position in the mesh
using TriangleBox = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t>;

bool
shareVertex (const Triangle& a, const Triangle& b)
{
  for (const std::uint32_t v : a)
    if (std::find (b.begin(), b.end(), v) != b.end())
      return (true);
  return (false);
}
} // namespace

IntersectingTrianglePairs
countIntersectingTrianglePairs (const TriangleSoup& mesh)
{
  IntersectingTrianglePairs found;
  std::vector<Kernel::Triangle_3> shapes;
  std::vector<TriangleBox> boxes;
  shapes.reserve (mesh.triangles.size());
  boxes.reserve (mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) {
    const auto point = [&mesh] (std::uint32_t v) {
      const Eigen::Vector3f& p = mesh.vertices[v];
      return (Kernel::Point_3 (p.x(), p.y(), p.z()));
    };
    const Kernel::Triangle_3 shape (point (t[0]), point (t[1]), point (t[2]));
    if (shape.is_degenerate()) {
      ++found.degenerate;
      shapes.emplace_back(); // keeps shapes[i] the i-th triangle's
      continue;
    }
    boxes.emplace_back (shape.bbox(), shapes.size());
    shapes.push_back (shape);
  }
  CGAL::box_self_intersection_d (
      boxes.begin(), boxes.end(), [&] (const TriangleBox& a, const TriangleBox& b) {
        if (!shareVertex (mesh.triangles[a.info()], mesh.triangles[b.info()]) &&
            CGAL::do_intersect (shapes[a.info()], shapes[b.info()]))
          ++found.pairs;
      });
  return (found);
}
} // namespace fan_mesh_tools
