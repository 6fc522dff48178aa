/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Checks of a cloud file before PCL's reader of its format sees it: PCL 1.13's readers
 * crash, abort, allocate without bound or read nonsense without a word on some broken
 * files.
 */

#pragma once

#include <string>

namespace fan_mesh_tools {
/** \brief Whether \a path (a regular file) can be handed to PCL's reader of its
 * extension: not empty, and for PCD and PLY a header whose counts fit the file
 * (PCL 1.13's readers crash or allocate without bound on some broken headers). \a error
 * tells what is wrong. */
bool
checkCloudFile (const std::string& path, std::string& error);
} // namespace fan_mesh_tools
