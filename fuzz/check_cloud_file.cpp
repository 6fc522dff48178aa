/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * libFuzzer target: fan_mesh_tools::checkCloudFile on the input's bytes, written as a
 * file of each format in turn (pcd, ply, obj, xyz). The checks must not crash, leak or
 * trip a sanitizer, and a refusal must say why in one printable line.
 */

#include "io/header_checks.h"
#include "temporary_input.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace {
/** \brief Whether \a text holds no control byte (what printableText writes as \xNN). */
bool
isOneLine (const std::string& text)
{
  for (const char c : text)
    if (static_cast<unsigned char> (c) < 0x20 || c == 0x7f)
      return (false);
  return (true);
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  using fan_mesh_fuzz::fail;
  for (const char* extension : {"pcd", "ply", "obj", "xyz"}) {
    const fan_mesh_fuzz::TemporaryInput input (data, size, extension);
    std::string error;
    const bool usable = fan_mesh_tools::checkCloudFile (input.path(), error);
    if (usable && size == 0)
      fail (std::string ("an empty .") + extension + " file passes the checks");
    if (!usable && error.empty())
      fail (std::string ("a .") + extension + " file is refused without a reason");
    if (!isOneLine (error))
      fail (std::string ("the refusal of a .") + extension +
            " file is not one printable line");
  }
  return (0);
}
