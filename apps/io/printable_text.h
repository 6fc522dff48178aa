/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Text made fit for one error line: a number, and text from an input file.
 */

#pragma once

#include <cstddef>
#include <string>

namespace fan_mesh_tools {
/** \brief \a value as the error lines give it (printf's %g: 0.0162, 1e+09). */
std::string
numberText (double value);

/** \brief \a text as an error line may echo it: control bytes (escape sequences, line
 * breaks) and bytes that are no UTF-8 written as \xNN, and cut to \a longest bytes
 * with "..." after it, so that a file's header cannot drive the terminal or flood the
 * line. */
std::string
printableText (const std::string& text, std::size_t longest = 400);
} // namespace fan_mesh_tools
