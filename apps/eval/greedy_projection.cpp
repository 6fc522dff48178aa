/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/greedy_projection.h"

#include <pcl/common/io.h>
#include <pcl/features/normal_3d.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/gp3.h>

#include <cmath>
#include <cstdio>

std::string
fan_mesh_tools::GreedyProjectionParameters::describe (double h) const
{
  char line[256];
  std::snprintf (line,
                 sizeof (line),
                 "normals from %d nearest neighbours; radius %.6g (%.3g h), mu %.3g, "
                 "%d neighbours, "
                 "surface angle %.0f deg, angles %.0f to %.0f deg",
                 normal_k,
                 radius,
                 h > 0.0 ? radius / h : 0.0,
                 mu,
                 max_neighbors,
                 max_surface_angle_deg,
                 min_angle_deg,
                 max_angle_deg);
  return (line);
}

fan_mesh_tools::GreedyProjectionParameters
fan_mesh_tools::greedyProjectionParametersFor (double h)
{
  GreedyProjectionParameters parameters;
  parameters.radius = 6.0 * h;
  return (parameters);
}

void
fan_mesh_tools::greedyProjection (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                                  const GreedyProjectionParameters& parameters,
                                  pcl::PolygonMesh& mesh)
{
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree (new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  pcl::PointCloud<pcl::Normal> normals;
  estimation.setInputCloud (cloud);
  estimation.setSearchMethod (tree);
  estimation.setKSearch (parameters.normal_k);
  estimation.compute (normals);
  pcl::PointCloud<pcl::PointNormal>::Ptr with_normals (
      new pcl::PointCloud<pcl::PointNormal>);
  pcl::concatenateFields (*cloud, normals, *with_normals);

  constexpr double degrees = M_PI / 180.0;
  pcl::GreedyProjectionTriangulation<pcl::PointNormal> gp3;
  gp3.setInputCloud (with_normals);
  gp3.setSearchMethod (pcl::search::KdTree<pcl::PointNormal>::Ptr (
      new pcl::search::KdTree<pcl::PointNormal>));
  gp3.setSearchRadius (parameters.radius);
  gp3.setMu (parameters.mu);
  gp3.setMaximumNearestNeighbors (parameters.max_neighbors);
  gp3.setMaximumSurfaceAngle (parameters.max_surface_angle_deg * degrees);
  gp3.setMinimumAngle (parameters.min_angle_deg * degrees);
  gp3.setMaximumAngle (parameters.max_angle_deg * degrees);
  gp3.setNormalConsistency (false);
  gp3.reconstruct (mesh);
}
