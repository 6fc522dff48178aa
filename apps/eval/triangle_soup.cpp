/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/triangle_soup.h"

#include <pcl/surface/fan_mesh/cloud_positions.h>

#include <algorithm>

fan_mesh_tools::TriangleSoup
fan_mesh_tools::toTriangleSoup (const pcl::PolygonMesh& mesh,
                                const Eigen::Vector3d& origin)
{
  TriangleSoup soup;
  soup.vertices = pcl::fan_mesh::positionsOf (mesh.cloud, origin);
  soup.triangles.reserve (mesh.polygons.size());
  for (const auto& polygon : mesh.polygons) {
    if (polygon.vertices.size() != 3)
      continue;
    const Triangle t{
        static_cast<std::uint32_t> (polygon.vertices[0]), // negative -> huge: dropped
        static_cast<std::uint32_t> (polygon.vertices[1]),
        static_cast<std::uint32_t> (polygon.vertices[2])};
    if (*std::max_element (t.begin(), t.end()) < soup.vertices.size())
      soup.triangles.push_back (t);
  }
  return (soup);
}
