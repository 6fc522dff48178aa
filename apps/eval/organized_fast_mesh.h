/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * PCL's OrganizedFastMesh run as a PCL user runs it on an organized cloud (a depth
 * image): the peer the compare tool measures FanMeshReconstruction against where the
 * cloud is one.
 */

#pragma once

#include <pcl/surface/organized_fast_mesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/PolygonMesh.h>

#include <string>

namespace fan_mesh_tools {
/** \brief The parameters of one OrganizedFastMesh run; everything else is PCL's
 * default (angle tolerance 12.5 degrees, no distance tolerance, no maximum edge
 * length, neighbouring pixels joined), the viewpoint the cloud's sensor_origin_. */
struct OrganizedFastMeshParameters {
  using Type = pcl::OrganizedFastMesh<pcl::PointXYZ>::TriangulationType;
  /// The adaptive cut (of a full quad of pixels, the diagonal of the smaller depth
  /// difference), chosen by measuring the three triangulations with
  /// pcl_fan_mesh_compare -runs 1 (2026-12-23). On kinect_frame.pcd, adaptive / right
  /// / left cut: regular 73.1 / 67.9 / 64.3 %, spike ratio p99 3.93 / 4.26 / 4.36 and
  /// max 6.34 / 6.70 / 6.50, boundary loops 720 / 791 / 856, veil 0.13 / 0.04 /
  /// 0.08 %, 532551 / 531669 / 531854 triangles; on kinect_objects.pcd regular 75.4 /
  /// 65.1 / 67.2 %, spike p99 3.95 / 4.30 / 4.33, veil 0.07 / 0.06 / 0.01 %. The
  /// adaptive cut gives the better-shaped triangles and the lower spikes at the same
  /// time and triangle count; the veils of all three stay below 0.2 % (the angle
  /// tolerance drops them). QUAD_MESH makes quads, which the triangle metrics leave
  /// out.
  Type triangulation = Type::TRIANGLE_ADAPTIVE_CUT;

  /** \brief One line naming the triangulation and the defaults kept. */
  std::string
  describe () const;
};

/** \brief OrganizedFastMesh with \a parameters on \a cloud into \a mesh. The cloud is
 * used as it is, an image of width x height pixels with NaN where there is no depth, so
 * that the mesh's vertices are the cloud's pixels in their order (PCL writes 0 into
 * the x, y, z of the NaN ones, which no triangle uses). A cloud that is not organized
 * (height 1, or a size other than width x height) gives an empty mesh. */
void
organizedFastMesh (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                   const OrganizedFastMeshParameters& parameters,
                   pcl::PolygonMesh& mesh);
} // namespace fan_mesh_tools
