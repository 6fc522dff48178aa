/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Writing a file atomically: through a temporary file in the target's folder renamed
 * into place, so that a failed write never leaves a partial file, and the temporary
 * removed when a signal ends the program.
 */

#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace fan_mesh_tools {
/** \brief The signals that end a program by default and that it can catch (stopSignals
 * has them all): on each, the tools remove what they were writing before they end. */
const std::vector<int>&
stopSignals ();

/** \brief On each of stopSignals (), the temporary files registered by TemporaryFile
 * (the one writeAtomically is writing ...) are removed before the signal ends the
 * program. SIGXFSZ (a file grown beyond `ulimit -f`) is ignored: the write that
 * reaches the limit fails with EFBIG instead, and the writer reports it as an error and
 * removes its temporary, as for a full disk. */
void
removeTemporaryOnSignal ();

/** \brief What made a write fail, from errno just after it: "the write failed: File too
 * large" (beyond `ulimit -f`), "...: No space left on device", or "the write failed
 * (disk full?)" when errno says nothing. */
std::string
writeFailure ();

/** \brief Whether the folder of \a path exists and is writable; \a error says why not.
 */
bool
checkWritableFolder (const std::string& path, std::string& error);

/** \brief Whether \a path can be written as a file: its folder is writable
 * (checkWritableFolder), it is no folder, and its name is no longer than 255 bytes; \a
 * error says why not. */
bool
checkWritableTarget (const std::string& path, std::string& error);

/** \brief A temporary file (or folder) beside a target: removed, with all in it, when
 * the object goes, unless commit () renamed it onto the target. The one way the tools
 * write a file, so that a failed or interrupted write leaves nothing. Nothing is
 * created: the path is the caller's to fill. */
class TemporaryFile {
public:
  /** \brief The hidden name "." + \a target's stem (its first 64 bytes) + \a tag + the
   * process id + \a suffix, in \a target's folder: short enough for any target name the
   * folder takes. With \a on_signal, the path is registered for removeTemporaryOnSignal
   * (a file only: the handler can unlink, not empty a folder). Entries of the same name
   * but for the process id, whose process no longer exists (left by a run that was
   * killed), are removed first. */
  TemporaryFile (const std::string& target,
                 const std::string& tag,
                 const std::string& suffix,
                 bool on_signal);

  ~TemporaryFile();

  TemporaryFile (const TemporaryFile&) = delete;
  TemporaryFile&
  operator= (const TemporaryFile&) = delete;

  inline const std::filesystem::path&
  path () const
  {
    return (path_);
  }

  /** \brief Rename the temporary onto the target. False, with \a error "cannot write
   * 'target': why", when that fails (the temporary is removed then all the same). */
  bool
  commit (std::string& error);

private:
  std::string target_;
  std::filesystem::path path_;
  int slot_ = -1; ///< its place among the paths removed on a signal, -1 for none
  bool committed_ = false;
};

/** \brief Write \a path atomically: \a write fills a temporary file beside it (with the
 * extension, for writers that choose the format by it), which is then renamed into
 * place; a failed write leaves no file. \a write returns false on failure, optionally
 * with a detail. The temporary's extension is \a path's in lower case. */
bool
writeAtomically (const std::string& path,
                 const std::function<bool (const std::string& temporary,
                                           std::string& detail)>& write,
                 std::string& error);
} // namespace fan_mesh_tools
