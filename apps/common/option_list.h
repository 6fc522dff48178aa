/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Comma-separated option values of the benchmarks (--sizes 50000,500000, --mls-radius 2,4).
 */

#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace fan_mesh_tools
{
  /** \brief The numbers of "a,b,c", each read as a double and cast to T; throws std::invalid_argument
    * (from std::stod) on an item that is not a number. */
  template <typename T> std::vector<T>
  parseList (const std::string& text)
  {
    std::vector<T> values;
    std::stringstream stream (text);
    for (std::string item; std::getline (stream, item, ',');)
      values.push_back (static_cast<T> (std::stod (item)));
    return (values);
  }
} // namespace fan_mesh_tools
