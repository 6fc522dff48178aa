/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Cloud and mesh files for the tools: loading by extension, and saving through a temporary file in
 * the target's folder renamed into place, so that a failed write never leaves a partial file.
 */

#pragma once

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>

namespace fan_mesh_tools
{
  /** \brief Lower-case extension of \a path without the dot ("" when none). */
  std::string
  extensionOf (const std::string& path);

  /** \brief Load the xyz of a PCD, PLY, OBJ or XYZ-text file. \a error tells what failed. */
  bool
  loadCloud (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error);

  /** \brief Save a mesh as PLY (binary unless \a ascii), VTK, OBJ or STL by extension, atomically. */
  bool
  saveMesh (const std::string& path, const pcl::PolygonMesh& mesh, bool ascii, std::string& error);
} // namespace fan_mesh_tools
