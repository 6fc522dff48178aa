/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/atomic_file.h"
#include "io/file_names.h"

#include <atomic>
#include <csignal>
#include <cstring>
#include <exception>
#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace
{
  /** The temporary file being written (writeAtomically), for the signal handler to remove. */
  char temporary_path[4096];
  std::atomic<bool> writing_temporary {false};

  void
  removeTemporaryAndStop (int signal)
  {
    if (writing_temporary.load ())
      unlink (temporary_path);  // async-signal-safe, as the rest
    std::signal (signal, SIG_DFL);
    std::raise (signal);
  }
} // namespace

void
fan_mesh_tools::removeTemporaryOnSignal ()
{
  for (const int signal : {SIGINT, SIGTERM, SIGHUP})
    std::signal (signal, removeTemporaryAndStop);
}

bool
fan_mesh_tools::checkWritableFolder (const std::string& path, std::string& error)
{
  const std::filesystem::path target (path);
  const std::filesystem::path folder = target.has_parent_path () ? target.parent_path () : ".";
  std::error_code ec;
  if (std::filesystem::is_directory (folder, ec) && access (folder.c_str (), W_OK) == 0)
    return (true);
  error = "cannot write '" + path + "': folder '" + folder.string () + "' is missing or not writable";
  return (false);
}

bool
fan_mesh_tools::writeAtomically (const std::string& path,
                                 const std::function<bool (const std::string& temporary, std::string& detail)>& write,
                                 std::string& error)
{
  if (!checkWritableFolder (path, error))
    return (false);
  const std::filesystem::path target (path);
  const std::filesystem::path folder = target.has_parent_path () ? target.parent_path () : ".";
  std::error_code ec;
  if (std::filesystem::is_directory (target, ec))
  {
    error = "cannot write '" + path + "': it is a folder";
    return (false);
  }
  if (target.filename ().string ().size () > 255)
  {
    error = "cannot write '" + path + "': the file name is longer than 255 bytes";
    return (false);
  }
  const std::string ext = extensionOf (path);  // lower case, as the writers compare it
  // A hidden name beside the target, short enough for any target name the folder takes.
  const std::string stem = target.stem ().string ();
  const std::filesystem::path temporary =
      folder / ("." + stem.substr (0, 64) + ".tmp" + std::to_string (getpid ()) + (ext.empty () ? "" : "." + ext));
  std::string detail;
  bool written = false;
  const std::string temporary_text = temporary.string ();
  if (temporary_text.size () < sizeof (temporary_path))
  {
    std::memcpy (temporary_path, temporary_text.c_str (), temporary_text.size () + 1);
    writing_temporary.store (true);
  }
  struct Finished
  {
    ~Finished () { writing_temporary.store (false); }
  } finished;
  try
  {
    written = write (temporary.string (), detail);
  }
  catch (const std::exception& e)  // a writer that throws (PCL's PCD writer on a full disk)
  {
    detail = e.what ();
    detail.erase (0, detail.find_first_not_of (": "));  // PCL's messages begin with an empty file name
  }
  if (!written || !std::filesystem::exists (temporary, ec))
  {
    std::filesystem::remove (temporary, ec);
    error = "cannot write '" + path + "'" + (detail.empty () ? "" : ": " + detail);
    return (false);
  }
  std::filesystem::rename (temporary, target, ec);
  if (ec)
  {
    std::filesystem::remove (temporary, ec);
    error = "cannot write '" + path + "': " + ec.message ();
    return (false);
  }
  return (true);
}
