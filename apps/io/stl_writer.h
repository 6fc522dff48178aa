/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * STL through PCL's writer (VTK's), which reads x, y, z as float: double ones are
 * narrowed first.
 */

#pragma once

#include <pcl/PolygonMesh.h>

#include <string>

namespace fan_mesh_tools {
/** \brief Write \a mesh to \a path as STL (binary unless \a ascii) through
 * pcl::io::savePolygonFile, double x, y, z turned into float first, VTK's error output
 * silenced. False with \a error set when the write fails. */
bool
writeStlMesh (const std::string& path,
              const pcl::PolygonMesh& mesh,
              bool ascii,
              std::string& error);
} // namespace fan_mesh_tools
