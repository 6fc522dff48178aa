/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * A fuzzer's input as a file: the loaders and the header checks take a path, and choose
 * the format by its extension.
 */

#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace fan_mesh_fuzz {
/** \brief The bytes of one fuzzer input in a file of its own, named with a given
 * extension, in $TMPDIR (or /tmp); removed when the object goes. Aborts when the file
 * cannot be written: a fuzzer that feeds nothing must not seem to pass. */
class TemporaryInput {
public:
  /** \brief Write \a size bytes from \a data to a new file ending in ".<extension>". */
  TemporaryInput (const std::uint8_t* data,
                  std::size_t size,
                  const std::string& extension);
  ~TemporaryInput();

  TemporaryInput (const TemporaryInput&) = delete;
  TemporaryInput&
  operator= (const TemporaryInput&) = delete;

  /** \brief The file's path. */
  inline const std::string&
  path () const
  {
    return (path_);
  }

private:
  std::string path_;
};

/** \brief Print \a what to stderr and abort: a property every input must have does not
 * hold (libFuzzer keeps the input as a crash). */
[[noreturn]] void
fail (const std::string& what);
} // namespace fan_mesh_fuzz
