/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/PCLPointCloud2.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief The x, y, z of every point of \a cloud, whatever their numeric type: meshes
 * and clouds written by other tools often hold doubles, which pcl::fromPCLPointCloud2
 * cannot map to the float fields of the PCL point types. Empty when a coordinate field
 * is missing, of no known type or not within a point (point_step), or the data is
 * shorter than the cloud's size and layout say. The positions are
 * relative to \a origin, subtracted in double, so that a cloud of doubles far from zero
 * (UTM coordinates) keeps its precision. */
PCL_FAN_MESH_EXPORTS std::vector<Eigen::Vector3f>
positionsOf (const pcl::PCLPointCloud2& cloud,
             const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

/** \brief The value of numeric \a field (any PCLPointField type; its first element) of
 * the point whose bytes start at \a point, as double. */
PCL_FAN_MESH_EXPORTS double
fieldValue (const std::uint8_t* point, const pcl::PCLPointField& field);
} // namespace fan_mesh
} // namespace pcl
