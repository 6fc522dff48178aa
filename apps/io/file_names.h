/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * What a file's name tells: its extension (which picks the format), and whether two
 * names are one file.
 */

#pragma once

#include <string>

namespace fan_mesh_tools {
/** \brief Lower-case extension of \a path without the dot ("" when none). */
std::string
extensionOf (const std::string& path);

/** \brief Whether \a a and \a b name the same existing file (a link or another spelling
 * included). */
bool
sameFile (const std::string& a, const std::string& b);
} // namespace fan_mesh_tools
