/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * A PLY writer for meshes that keeps every field of the mesh's cloud. PCL's savePLYFile
 * for a PolygonMesh writes only x, y, z, colour, normals and curvature; a scan's
 * intensity, labels or any other field would be lost.
 */

#pragma once

#include <pcl/PolygonMesh.h>

#include <string>

namespace fan_mesh_tools {
/** \brief Write \a mesh to \a path as PLY (binary little-endian, or text when \a
 * ascii), every point of mesh.cloud a vertex (non-finite ones too, so that polygon
 * indices stay valid) with all its fields: x, y, z and any other; rgb / rgba as the PLY
 * convention's red, green, blue (alpha) bytes, normal_x/y/z as nx, ny, nz, a field of
 * several values as name_0, name_1 ..., PCL's padding fields ("_") left out. False with
 * \a error set when the mesh is inconsistent (data shorter than its size, a polygon
 * naming a missing vertex) or the file cannot be written. */
bool
writePlyMesh (const std::string& path,
              const pcl::PolygonMesh& mesh,
              bool ascii,
              std::string& error);

/** \brief Whether writePlyMesh can write every field of \a cloud (PLY has no 64-bit
 * integer type); \a error names the first field it cannot. For a check before the
 * meshing. */
bool
checkPlyFields (const pcl::PCLPointCloud2& cloud, std::string& error);
} // namespace fan_mesh_tools
