/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * x, y, z read from text in double: XYZ files (a point a line), and OBJ's 'v' lines
 * again after PCL's float reader, so that values far from the origin (UTM coordinates
 * ...) keep their digits.
 */

#pragma once

#include <pcl/PCLPointCloud2.h>

#include <string>

namespace fan_mesh_tools {
/** \brief Load an XYZ text file (a point a line, x, y, z first; blank lines and #
 * comments skipped) into \a blob: x, y, z as double when float would round them by more
 * than a millionth of the cloud's extent, as float otherwise. False, with \a error
 * naming the line, when a line does not start with three numbers. */
bool
loadXyzText (const std::string& path, pcl::PCLPointCloud2& blob, std::string& error);

/** \brief \a blob as PCL read the OBJ file \a path (its vertices as float): when float
 * rounds the vertices by more than a millionth of their extent, the 'v' lines are read
 * again in double, and x, y, z become double fields in front of the file's others. */
void
keepObjVerticesDouble (const std::string& path, pcl::PCLPointCloud2& blob);
} // namespace fan_mesh_tools
