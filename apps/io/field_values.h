/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * One value of a pcl::PCLPointCloud2 field, as the mesh writers put it in a file: as
 * text with every digit, or as raw bytes in either byte order; and the names of its
 * type in those files.
 */

#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace fan_mesh_tools {
/** \brief Append the value of pcl::PCLPointField type \a datatype stored at \a value
 * (the host's byte order; FLOAT64 for a type it does not know) to \a out as text:
 * integers in full, bool as 0 or 1, float with 9 and double with 17 significant digits,
 * so that reading the text back gives the same value. */
void
appendValueText (std::uint8_t datatype, const std::uint8_t* value, std::string& out);

/** \brief The names of a pcl::PCLPointField type in the writers' formats. */
struct TypeNames {
  const char*
      ply; ///< PLY's ("uchar" ...); null for a 64-bit integer, which PLY does not have
  const char* vtk; ///< legacy VTK's ("unsigned_char", "vtktypeint64" ...)
};

/** \brief The names of \a datatype (BOOL as an unsigned byte); both null for a type PCL
 * does not know. */
TypeNames
typeNamesOf (std::uint8_t datatype);

/** \brief Append the \a size bytes at \a value (the host's byte order) to \a out,
 * big-endian when \a big_endian and little-endian otherwise. */
void
appendValueBytes (const std::uint8_t* value,
                  std::size_t size,
                  bool big_endian,
                  std::string& out);
} // namespace fan_mesh_tools
