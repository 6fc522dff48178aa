/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Cloud and mesh files for the tools, by extension: loading (after the header checks)
 * and saving (atomically, through the writers that keep every field and digit). The
 * headers included here are the rest of what the tools use of io.
 */

#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/PolygonMesh.h>

#include <Eigen/Core>

#include "io/atomic_file.h"
#include "io/file_names.h"
#include "io/header_checks.h"
#include "io/point_fields.h"

#include <string>

namespace fan_mesh_tools {
/** \brief Load a PCD, PLY, OBJ or XYZ-text file: \a blob gets every field of the file
 * (colour, intensity, normals ...), \a cloud the x, y, z of every point of \a blob in
 * the same order (non-finite points kept, so that an index into one is an index into
 * the other). \a error tells what failed. With \a origin, an axis stored as double (UTM
 * coordinates ...) is given in \a cloud relative to *origin (the median of the finite
 * points' values, in whole units; 0 for float axes), subtracted in double, so that the
 * float cloud keeps the file's precision; \a blob keeps the file's values. \a cloud's
 * sensor_origin_ (relative to *origin) and sensor_orientation_ are a PCD's VIEWPOINT or
 * a PLY's camera element, the identity for other files. */
bool
loadCloud (const std::string& path,
           pcl::PCLPointCloud2& blob,
           pcl::PointCloud<pcl::PointXYZ>& cloud,
           std::string& error,
           Eigen::Vector3d* origin = nullptr);

/** \brief Load the xyz of a PCD, PLY, OBJ or XYZ-text file. \a error tells what failed.
 */
bool
loadCloud (const std::string& path,
           pcl::PointCloud<pcl::PointXYZ>& cloud,
           std::string& error);

/** \brief Load a PLY mesh (text or binary, with faces) after the header checks of
 * checkCloudFile; \a error tells what failed. */
bool
loadMesh (const std::string& path, pcl::PolygonMesh& mesh, std::string& error);

/** \brief Save a mesh as PLY (binary unless \a ascii; every field of mesh.cloud kept),
 * VTK (the same), OBJ or STL by extension, atomically: a failed write leaves no file.
 */
bool
saveMesh (const std::string& path,
          const pcl::PolygonMesh& mesh,
          bool ascii,
          std::string& error);

/** \brief Whether saveMesh can write a mesh of \a cloud's fields to \a path's format,
 * in text when \a ascii (PLY holds no 64-bit integer field, text VTK no NaN or infinite
 * value; OBJ and STL keep x, y, z only); \a error says why not. For a check before the
 * meshing, so that a cloud the output cannot hold fails at once. */
bool
checkMeshFields (const std::string& path,
                 const pcl::PCLPointCloud2& cloud,
                 bool ascii,
                 std::string& error);
} // namespace fan_mesh_tools
