/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/printable_text.h"

#include <cstdio>

namespace {
/** The length of the UTF-8 sequence of printable characters at \a at of \a text, 0
 * when the bytes there are none. */
std::size_t
utf8Length (const std::string& text, std::size_t at)
{
  const auto byte = [&] (std::size_t i) {
    return (static_cast<unsigned char> (text[i]));
  };
  const unsigned char first = byte (at);
  const std::size_t length = first >= 0xf0 && first <= 0xf4   ? 4
                             : first >= 0xe0                  ? 3
                             : first >= 0xc2 && first <= 0xdf ? 2
                                                              : 0;
  if (length == 0 || at + length > text.size())
    return (0);
  for (std::size_t i = 1; i < length; ++i)
    if ((byte (at + i) & 0xc0) != 0x80)
      return (0);
  return (length);
}
} // namespace

std::string
fan_mesh_tools::numberText (double value)
{
  char text[32];
  std::snprintf (text, sizeof (text), "%g", value);
  return (text);
}

std::string
fan_mesh_tools::printableText (const std::string& text, std::size_t longest)
{
  std::string out;
  for (std::size_t at = 0; at < text.size();) {
    if (out.size() >= longest) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char> (text[at]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char> (c);
      ++at;
      continue;
    }
    const std::size_t length = c >= 0x80 ? utf8Length (text, at) : 0;
    if (length > 0) {
      out.append (text, at, length);
      at += length;
      continue;
    }
    char escaped[8];
    std::snprintf (escaped, sizeof (escaped), "\\x%02x", c);
    out += escaped;
    ++at;
  }
  return (out);
}
