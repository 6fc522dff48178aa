/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/organized_fast_mesh.h"

#include <cstddef>

std::string
fan_mesh_tools::OrganizedFastMeshParameters::describe() const
{
  const char* name = "quad mesh";
  switch (triangulation) {
  case Type::TRIANGLE_RIGHT_CUT:
    name = "right cut";
    break;
  case Type::TRIANGLE_LEFT_CUT:
    name = "left cut";
    break;
  case Type::TRIANGLE_ADAPTIVE_CUT:
    name = "adaptive cut";
    break;
  case Type::QUAD_MESH:
    break;
  }
  return (std::string (name) +
          ", PCL's defaults: angle tolerance 12.5 deg, no distance tolerance, no "
          "maximum edge length, pixel size 1; viewpoint the cloud's sensor origin");
}

void
fan_mesh_tools::organizedFastMesh (
    const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
    const OrganizedFastMeshParameters& parameters,
    pcl::PolygonMesh& mesh)
{
  mesh = pcl::PolygonMesh();
  // PCL indexes the pixels by width and height without checking them against the size.
  if (!cloud || cloud->height < 2 ||
      static_cast<std::size_t> (cloud->width) * cloud->height != cloud->size())
    return;
  pcl::OrganizedFastMesh<pcl::PointXYZ> ofm;
  ofm.setInputCloud (cloud);
  ofm.setTriangulationType (parameters.triangulation);
  ofm.setViewpoint (cloud->sensor_origin_.head<3>());
  ofm.reconstruct (mesh);
}
