/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * An OBJ writer for meshes that keeps every digit of the points' float or double x, y,
 * z (PCL's goes through float).
 */

#pragma once

#include <pcl/PolygonMesh.h>

#include <string>

namespace fan_mesh_tools {
/** \brief Write \a mesh to \a path as OBJ: its points (with every digit of their float
 * or double x, y, z) and its polygons, through a stream whose state is checked (a full
 * disk is a failure). False with \a error set when the mesh has no float or double x,
 * y, z or the write fails. */
bool
writeObjMesh (const std::string& path,
              const pcl::PolygonMesh& mesh,
              std::string& error);
} // namespace fan_mesh_tools
