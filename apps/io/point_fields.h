/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The real-valued fields of a pcl::PCLPointCloud2 (x, y, z as float or double ...):
 * finding them, reading a value (through pcl::fan_mesh::fieldValue), the origin a
 * double axis is meshed relative to, and moving the points in their own precision.
 */

#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace fan_mesh_tools {
/** \brief Coordinates (relative to their origin) beyond which float no longer holds a
 * file's double values finely: 2^16 units out it rounds them to 2^-8 (4 mm in metres).
 * The tiles tool meshes the pieces of a cloud reaching further relative to their own
 * centres, and pcl_fan_mesh warns of it. */
constexpr float float_exact_reach = 65536.0f;

/** \brief The FLOAT32 or FLOAT64 field \a name of \a blob, or nullptr. */
const pcl::PCLPointField*
realField (const pcl::PCLPointCloud2& blob, const std::string& name);

/** \brief The value of \a field (FLOAT32 or FLOAT64, of \a blob) at \a point, as
 * double. */
double
realAt (const pcl::PCLPointCloud2& blob,
        const pcl::PCLPointField& field,
        std::size_t point);

/** \brief The origin a double axis (UTM coordinates ...) is meshed relative to, from
 * \a values (its finite values, or a sample of them; reordered): the whole units of
 * their median, the data's centre, which a stray first point or a few far returns do
 * not move. 0 when \a values is empty. */
double
axisOrigin (std::vector<double>& values);

/** \brief Move the points of \a blob by \a to - \a from (clouds of its size, e.g.
 * positions before and after smoothing), in the numeric type of its x, y, z fields
 * (float or double: a double field, e.g. UTM coordinates, keeps its precision); the
 * other fields stay. False when the sizes or the fields do not fit. */
bool
movePositions (pcl::PCLPointCloud2& blob,
               const pcl::PointCloud<pcl::PointXYZ>& from,
               const pcl::PointCloud<pcl::PointXYZ>& to);
} // namespace fan_mesh_tools
