/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "temporary_input.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

fan_mesh_fuzz::TemporaryInput::TemporaryInput (const std::uint8_t* data,
                                               std::size_t size,
                                               const std::string& extension)
{
  const char* folder = std::getenv ("TMPDIR");
  const std::string name = std::string (folder && *folder ? folder : "/tmp") +
                           "/pcl_fan_mesh_fuzz_XXXXXX." + extension;
  std::vector<char> pattern (name.begin(), name.end());
  pattern.push_back ('\0');
  const int fd = mkstemps (pattern.data(), static_cast<int> (extension.size() + 1));
  if (fd < 0)
    fail ("cannot create a temporary file " + name);
  path_ = pattern.data();
  std::size_t written = 0;
  while (written < size) {
    const ssize_t n = write (fd, data + written, size - written);
    if (n <= 0) {
      close (fd);
      fail ("cannot write the temporary file " + path_);
    }
    written += static_cast<std::size_t> (n);
  }
  if (close (fd) != 0)
    fail ("cannot close the temporary file " + path_);
}

fan_mesh_fuzz::TemporaryInput::~TemporaryInput() { unlink (path_.c_str()); }

void
fan_mesh_fuzz::fail (const std::string& what)
{
  std::fprintf (stderr, "fuzz property failed: %s\n", what.c_str());
  std::abort();
}
