/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * What every tool's main does around its work: the signals that end it, and an
 * exception that escapes it.
 */

#pragma once

namespace fan_mesh_tools {
/** \brief Runs a tool's \a body (argc, argv), turning an exception that escapes it (an
 * allocation that fails, a library's throw) into one error line and exit code 1; a
 * signal that ends the tool while it writes a file removes the temporary (io's
 * removeTemporaryOnSignal). */
int
guardedMain (int argc, char** argv, int (*body) (int argc, char** argv));

/** \brief Calls \a handler on each of io's stopSignals () (in place of the handlers
 * guardedMain set): for a tool that stops its work itself and then removes its files.
 */
void
onStopSignals (void (*handler) (int signal));
} // namespace fan_mesh_tools
