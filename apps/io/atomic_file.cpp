/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/atomic_file.h"

#include "io/file_names.h"
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <exception>
#include <system_error>

namespace {
/** The temporary files being written, for the signal handler to remove: a fixed table,
 * so that the handler only reads memory and unlinks (async-signal-safe). */
struct SignalSlot {
  std::atomic<int> state{0}; ///< 0 free, 1 being filled, 2 holding a path to remove
  char path[4096];
};
constexpr int signal_slots = 8;
SignalSlot slots[signal_slots];

/** A slot holding \a path, or -1 when none is free or the path is too long. */
int
registerForSignals (const std::string& path)
{
  if (path.size() >= sizeof (SignalSlot::path))
    return (-1);
  for (int s = 0; s < signal_slots; ++s) {
    int free = 0;
    if (!slots[s].state.compare_exchange_strong (free, 1))
      continue;
    std::memcpy (slots[s].path, path.c_str(), path.size() + 1);
    slots[s].state.store (2);
    return (s);
  }
  return (-1);
}

void
removeTemporariesAndStop (int signal)
{
  for (SignalSlot& slot : slots)
    if (slot.state.load() == 2)
      unlink (slot.path); // async-signal-safe, as the rest
  std::signal (signal, SIG_DFL);
  std::raise (signal);
}

std::filesystem::path
folderOf (const std::filesystem::path& target)
{
  return (target.has_parent_path() ? target.parent_path()
                                   : std::filesystem::path ("."));
}
} // namespace

void
fan_mesh_tools::removeTemporaryOnSignal()
{
  for (const int signal : {SIGINT, SIGTERM, SIGHUP})
    std::signal (signal, removeTemporariesAndStop);
}

bool
fan_mesh_tools::checkWritableFolder (const std::string& path, std::string& error)
{
  const std::filesystem::path folder = folderOf (path);
  std::error_code ec;
  if (std::filesystem::is_directory (folder, ec) && access (folder.c_str(), W_OK) == 0)
    return (true);
  error = "cannot write '" + path + "': folder '" + folder.string() +
          "' is missing or not writable";
  return (false);
}

bool
fan_mesh_tools::checkWritableTarget (const std::string& path, std::string& error)
{
  if (!checkWritableFolder (path, error))
    return (false);
  const std::filesystem::path target (path);
  std::error_code ec;
  if (std::filesystem::is_directory (target, ec)) {
    error = "cannot write '" + path + "': it is a folder";
    return (false);
  }
  if (target.filename().string().size() > 255) {
    error = "cannot write '" + path + "': the file name is longer than 255 bytes";
    return (false);
  }
  return (true);
}

fan_mesh_tools::TemporaryFile::TemporaryFile (const std::string& target,
                                              const std::string& tag,
                                              const std::string& suffix,
                                              bool on_signal)
: target_ (target)
{
  const std::filesystem::path path (target);
  path_ = folderOf (path) / ("." + path.stem().string().substr (0, 64) + tag +
                             std::to_string (getpid()) + suffix);
  if (on_signal)
    slot_ = registerForSignals (path_.string());
}

fan_mesh_tools::TemporaryFile::~TemporaryFile()
{
  std::error_code ignored;
  if (!committed_)
    std::filesystem::remove_all (path_, ignored);
  if (slot_ >= 0)
    slots[slot_].state.store (
        0); // after the removal: a signal before it still removes the file
}

bool
fan_mesh_tools::TemporaryFile::commit (std::string& error)
{
  std::error_code ec;
  std::filesystem::rename (path_, target_, ec);
  if (ec) {
    error = "cannot write '" + target_ + "': " + ec.message();
    return (false);
  }
  committed_ = true;
  return (true);
}

bool
fan_mesh_tools::writeAtomically (const std::string& path,
                                 const std::function<bool (const std::string& temporary,
                                                           std::string& detail)>& write,
                                 std::string& error)
{
  if (!checkWritableTarget (path, error))
    return (false);
  const std::string ext = extensionOf (path); // lower case, as the writers compare it
  TemporaryFile temporary (path, ".tmp", ext.empty() ? "" : "." + ext, true);
  std::string detail;
  bool written = false;
  try {
    written = write (temporary.path().string(), detail);
  }
  catch (
      const std::exception& e) // a writer that throws (PCL's PCD writer on a full disk)
  {
    detail = e.what();
    detail.erase (0,
                  detail.find_first_not_of (
                      ": ")); // PCL's messages begin with an empty file name
  }
  std::error_code ec;
  if (!written || !std::filesystem::exists (temporary.path(), ec)) {
    error = "cannot write '" + path + "'" + (detail.empty() ? "" : ": " + detail);
    return (false);
  }
  return (temporary.commit (error));
}
