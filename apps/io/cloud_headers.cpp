/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/cloud_headers.h"

bool
fan_mesh_tools::wholeNumber (const std::string& text, std::size_t& value)
{
  if (text.empty () || text.size () > 19 || text.find_first_not_of ("0123456789") != std::string::npos)
    return (false);
  value = std::stoull (text);
  return (true);
}
