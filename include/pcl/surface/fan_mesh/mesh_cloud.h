/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The cloud of an output mesh, converted from the points it indexes.
 */

#pragma once

#include <pcl/conversions.h>
#include <pcl/point_cloud.h>

#include <cstddef>
#include <cstdint>

namespace pcl {
namespace fan_mesh {
/** \brief Converts \a cloud to \a msg as pcl::toPCLPointCloud2 does, except for a
 * layout that does not fit the points (width x height other than the size, as a cloud
 * resized by hand has): PCL's conversion keeps that layout (and asserts), so the
 * message would claim points its data lacks; here it is flat, width the size and height
 * 1, as the walk meshes such a cloud. Only that case copies the points. */
template <typename PointT>
inline void
toMeshCloud (const pcl::PointCloud<PointT>& cloud, pcl::PCLPointCloud2& msg)
{
  if (static_cast<std::size_t> (cloud.width) * cloud.height == cloud.size()) {
    pcl::toPCLPointCloud2 (cloud, msg);
    return;
  }
  pcl::PointCloud<PointT> flat (cloud);
  flat.width = static_cast<std::uint32_t> (flat.size());
  flat.height = 1;
  pcl::toPCLPointCloud2 (flat, msg);
}
} // namespace fan_mesh
} // namespace pcl
