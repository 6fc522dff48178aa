/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * A legacy VTK writer for meshes that keeps the points' precision. PCL's
 * savePolygonFile goes through a vtkPolyData of float points, and VTK's legacy text
 * writer prints 6 significant digits: double x, y, z (UTM coordinates, ~5e6) lose their
 * decimals, and a float text file its last digits.
 */

#pragma once

#include <pcl/PolygonMesh.h>

#include <string>

namespace fan_mesh_tools {
/** \brief Write \a mesh to \a path as a legacy VTK POLYDATA file (big-endian binary, or
 * text when \a ascii): every point of mesh.cloud (non-finite ones too, so that polygon
 * indices stay valid), its x, y, z as double when the cloud stores any of them as
 * double and as float otherwise, with every digit (9 significant digits for float, 17
 * for double in text); rgb / rgba as the "Colors" COLOR_SCALARS and normal_x/y/z as
 * NORMALS, as PCL's VTK reader expects them; every other field (intensity, labels ...;
 * PCL's padding "_" left out) as a FIELD array of its name and type (its name %-encoded
 * where VTK's files need it). False with \a error set when the mesh is inconsistent (no
 * float or double x, y, z, data shorter than its size, a polygon naming a missing
 * vertex), when text would hold a NaN or infinite value, or when the file cannot be
 * written. */
bool
writeVtkMesh (const std::string& path,
              const pcl::PolygonMesh& mesh,
              bool ascii,
              std::string& error);

/** \brief Whether writeVtkMesh can write \a cloud's fields: float or double x, y, z,
 * every other field of a known type within the point, and in text (\a ascii) no NaN or
 * infinite value (VTK's legacy reader stops at one); \a error says why not. For a check
 * before the meshing. */
bool
checkVtkFields (const pcl::PCLPointCloud2& cloud, bool ascii, std::string& error);
} // namespace fan_mesh_tools
