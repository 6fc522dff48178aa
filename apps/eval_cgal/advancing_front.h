/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * CGAL's advancing front surface reconstruction (CGAL 5.5,
 * CGAL::advancing_front_surface_reconstruction) run as its user runs it, on the cloud's
 * finite points: the second peer, beside GP3, that the compare tool measures
 * FanMeshReconstruction against. Built where CMake finds CGAL.
 */

#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/PolygonMesh.h>

#include <string>

namespace fan_mesh_tools {
/** \brief The parameters of one advancing front run (CGAL's defaults). */
struct AdvancingFrontParameters {
  /// candidates beside a surface triangle outside the beta wedge are refused when
  /// their radius is more than this many times the triangle's
  double radius_ratio_bound = 5.0;
  /// half the angle (radians) of the wedge in which only a candidate's radius counts
  double beta = 0.52;

  /** \brief One line naming every parameter. */
  std::string
  describe () const;
};

/** \brief Meshes the finite points of \a cloud into \a mesh: the Delaunay
 * triangulation of the points, then the surface grown from it triangle by triangle in
 * order of plausibility. \a mesh's cloud is \a cloud (x, y, z), its triangles index
 * it; without three finite points off one line, it has no triangle. */
void
advancingFront (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                const AdvancingFrontParameters& parameters,
                pcl::PolygonMesh& mesh);
} // namespace fan_mesh_tools
