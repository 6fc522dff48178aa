/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/file_names.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

std::string
fan_mesh_tools::extensionOf (const std::string& path)
{
  std::string ext = std::filesystem::path (path).extension().string();
  if (!ext.empty())
    ext.erase (0, 1);
  std::transform (ext.begin(), ext.end(), ext.begin(), [] (unsigned char c) {
    return (std::tolower (c));
  });
  return (ext);
}

bool
fan_mesh_tools::sameFile (const std::string& a, const std::string& b)
{
  std::error_code ec;
  return (std::filesystem::equivalent (a, b, ec) && !ec);
}
