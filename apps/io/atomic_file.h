/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Writing a file atomically: through a temporary file in the target's folder renamed into place, so
 * that a failed write never leaves a partial file, and the temporary removed when a signal ends the
 * program.
 */

#pragma once

#include <functional>
#include <string>

namespace fan_mesh_tools
{
  /** \brief On SIGINT, SIGTERM or SIGHUP, the temporary file writeAtomically is writing is removed
    * before the signal ends the program. */
  void
  removeTemporaryOnSignal ();

  /** \brief Whether the folder of \a path exists and is writable; \a error says why not. */
  bool
  checkWritableFolder (const std::string& path, std::string& error);

  /** \brief Write \a path atomically: \a write fills a temporary file beside it (with the extension,
    * for writers that choose the format by it), which is then renamed into place; a failed
    * write leaves no file. \a write returns false on failure, optionally with a detail. The
    * temporary's extension is \a path's in lower case. */
  bool
  writeAtomically (const std::string& path, const std::function<bool (const std::string& temporary, std::string& detail)>& write,
                   std::string& error);
} // namespace fan_mesh_tools
