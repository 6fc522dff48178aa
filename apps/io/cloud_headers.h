/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The text headers of PCD and PLY cloud files.
 */

#pragma once

#include <cstddef>
#include <string>

namespace fan_mesh_tools
{
  /** \brief \a text as a whole number (digits only: no sign, no spaces, at most 19 of them), as a
    * file header's count; false when it is none. */
  bool
  wholeNumber (const std::string& text, std::size_t& value);
} // namespace fan_mesh_tools
