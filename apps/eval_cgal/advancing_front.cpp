/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval_cgal/advancing_front.h"

#include <pcl/common/point_tests.h>
#include <pcl/conversions.h>

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <cstdio>
#include <iterator>
#include <vector>

namespace {
using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;

/** Whether \a points hold three that are not collinear: CGAL's reconstruction of fewer
 * dimensions makes no triangle and says "not 3D" on std::cerr. */
bool
spansAPlane (const std::vector<Point>& points)
{
  std::size_t second = 1;
  while (second < points.size() && points[second] == points[0])
    ++second;
  for (std::size_t i = second + 1; i < points.size(); ++i)
    if (!CGAL::collinear (points[0], points[second], points[i]))
      return (true);
  return (false);
}
} // namespace

std::string
fan_mesh_tools::AdvancingFrontParameters::describe() const
{
  char line[128];
  std::snprintf (line,
                 sizeof (line),
                 "radius ratio bound %.3g, beta %.3g rad",
                 radius_ratio_bound,
                 beta);
  return (line);
}

void
fan_mesh_tools::advancingFront (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                                const AdvancingFrontParameters& parameters,
                                pcl::PolygonMesh& mesh)
{
  std::vector<Point> points;
  pcl::Indices cloud_index; // of each point given to CGAL
  points.reserve (cloud->size());
  cloud_index.reserve (cloud->size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const pcl::PointXYZ& p = (*cloud)[i];
    if (!pcl::isFinite (p))
      continue;
    points.emplace_back (p.x, p.y, p.z);
    cloud_index.push_back (static_cast<pcl::index_t> (i));
  }
  std::vector<std::array<std::size_t, 3>> faces;
  if (spansAPlane (points))
    CGAL::advancing_front_surface_reconstruction (points.begin(),
                                                  points.end(),
                                                  std::back_inserter (faces),
                                                  parameters.radius_ratio_bound,
                                                  parameters.beta);
  pcl::toPCLPointCloud2 (*cloud, mesh.cloud);
  mesh.header = cloud->header;
  mesh.polygons.resize (faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    mesh.polygons[f].vertices.resize (3);
    for (int k = 0; k < 3; ++k)
      mesh.polygons[f].vertices[k] =
          static_cast<pcl::uindex_t> (cloud_index[faces[f][k]]);
  }
}
