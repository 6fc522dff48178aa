/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/atomic_file.h"

#include "io/file_names.h"
#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <exception>
#include <string>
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

/** Remove the entries of \a folder named \a prefix, a process id, then \a suffix
 * (what a TemporaryFile of the same target and tag is called) whose process no longer
 * exists: what a run killed by SIGKILL, or by a power cut, left behind. */
void
removeStaleTemporaries (const std::filesystem::path& folder,
                        const std::string& prefix,
                        const std::string& suffix)
{
  std::error_code ec;
  for (std::filesystem::directory_iterator entry (folder, ec), end; !ec && entry != end;
       entry.increment (ec)) {
    const std::string name = entry->path().filename().string();
    if (name.size() <= prefix.size() + suffix.size() ||
        name.compare (0, prefix.size(), prefix) != 0 ||
        name.compare (name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string digits =
        name.substr (prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of ("0123456789") != std::string::npos)
      continue;
    const pid_t pid = static_cast<pid_t> (std::stol (digits));
    if (pid > 0 && pid != getpid() && kill (pid, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      std::filesystem::remove_all (entry->path(), ignored);
    }
  }
}
} // namespace

const std::vector<int>&
fan_mesh_tools::stopSignals()
{
  static const std::vector<int> signals = {SIGHUP,
                                           SIGINT,
                                           SIGQUIT,
                                           SIGTERM,
                                           SIGPIPE,
                                           SIGALRM,
                                           SIGUSR1,
                                           SIGUSR2,
                                           SIGXCPU,
                                           SIGVTALRM,
                                           SIGPROF};
  return (signals);
}

void
fan_mesh_tools::removeTemporaryOnSignal()
{
  std::signal (SIGXFSZ, SIG_IGN);
  for (const int signal : stopSignals())
    std::signal (signal, removeTemporariesAndStop);
}

std::string
fan_mesh_tools::writeFailure()
{
  const int code = errno;
  return (code != 0 ? std::string ("the write failed: ") + std::strerror (code)
                    : std::string ("the write failed (disk full?)"));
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
  const std::string prefix = "." + path.stem().string().substr (0, 64) + tag;
  removeStaleTemporaries (folderOf (path), prefix, suffix);
  path_ = folderOf (path) / (prefix + std::to_string (getpid()) + suffix);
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
