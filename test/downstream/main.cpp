/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

// The README's "use it from C++" example, built against the installed module.
#include <pcl/surface/fan_mesh.h>
#include <pcl/point_types.h>

#include <cstdio>

int
main ()
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  for (int j = 0; j < 50; ++j)
    for (int i = 0; i < 50; ++i)
      cloud->push_back (pcl::PointXYZ (0.01f * i, 0.01f * j, 0.001f * ((i * j) % 7)));

  pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
  fan_mesh.setInputCloud (cloud);
  fan_mesh.setK (8);
  pcl::PolygonMesh mesh;
  fan_mesh.reconstruct (mesh);

  const auto& statistics = fan_mesh.getStatistics();
  std::printf ("%zu triangles, %.1f %% of the points used as centres\n",
               mesh.polygons.size(),
               100.0 * statistics.centerFraction());
  // A 50 x 50 grid has 2 * 49 * 49 cells' worth of triangles at least.
  return (mesh.polygons.size() >= 2u * 49u * 49u ? 0 : 1);
}
