/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/point_types.h>

#include <pcl/impl/instantiate.hpp>
#include <pcl/surface/impl/fan_mesh_tiler.hpp>

std::vector<Eigen::Vector3f>
pcl::fan_mesh::frameAnchors (const Eigen::Vector3f& lower,
                             const Eigen::Vector3f& upper,
                             int k)
{
  const std::size_t copies = static_cast<std::size_t> (std::max (k, 0)) + 1;
  std::vector<Eigen::Vector3f> anchors (copies, lower);
  anchors.resize (2 * copies, upper);
  return (anchors);
}

PCL_INSTANTIATE (FanMeshTiler, PCL_XYZ_POINT_TYPES)
