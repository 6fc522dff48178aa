/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/surface/fan_mesh_exports.h>
#include <pcl/PCLPointCloud2.h>

#include <Eigen/Core>

#include <vector>

namespace pcl
{
  namespace fan_mesh
  {
    /** \brief The x, y, z of every point of \a cloud, whatever their numeric type: meshes and clouds
      * written by other tools often hold doubles, which pcl::fromPCLPointCloud2 cannot map to the
      * float fields of the PCL point types. Empty when a coordinate field is missing or the data is
      * shorter than the cloud's size says. */
    PCL_FAN_MESH_EXPORTS std::vector<Eigen::Vector3f>
    positionsOf (const pcl::PCLPointCloud2& cloud);
  } // namespace fan_mesh
} // namespace pcl
