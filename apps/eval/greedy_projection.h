/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * PCL's GreedyProjectionTriangulation run as a PCL user runs it (normals estimated
 * first), with its radius and mu derived from the cloud's spacing: the peer the
 * benchmarks and the compare tool measure FanMeshReconstruction against.
 */

#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/PolygonMesh.h>

#include <string>

namespace fan_mesh_tools {
/** \brief The parameters of one GP3 run; radius is in cloud units. */
struct GreedyProjectionParameters {
  int normal_k = 16;       ///< nearest neighbours of the normal estimation
  double radius = 0.0;     ///< search radius
  double mu = 2.5;         ///< multiplier of the nearest neighbour distance
  int max_neighbors = 100; ///< nearest neighbours searched
  double max_surface_angle_deg = 45.0, min_angle_deg = 10.0, max_angle_deg = 120.0;

  /** \brief One line naming every parameter, with the radius also in units of \a h. */
  std::string
  describe (double h) const;
};

/** \brief The defaults for a cloud of mean spacing \a h (meanSpacing, mesh_metrics.h):
 * radius 6 h (sparse patches on scans need edges of several h), mu 2.5. */
GreedyProjectionParameters
greedyProjectionParametersFor (double h);

/** \brief Estimates normals, then runs GP3 with \a parameters on \a cloud into \a mesh.
 */
void
greedyProjection (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                  const GreedyProjectionParameters& parameters,
                  pcl::PolygonMesh& mesh);
} // namespace fan_mesh_tools
