/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * A progress bar on stderr for the tools' long runs: one line redrawn in place, only on
 * a terminal.
 */

#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace fan_mesh_tools {
/** \brief Shows "[#####.....]  2/4 meshing  3.1 s" on stderr while a tool works through
 * its stages. The bar moves by whole stages (beginStage) and, within a stage, by update
 * (fraction): the function to hand to a library's progress callback. Disabled, every
 * call does nothing. */
class ProgressDisplay {
public:
  /** \brief Whether a bar is wanted: stderr is a terminal, the tool is not quiet and
   * the cloud has more than \a threshold points (shorter runs finish before a bar is
   * worth reading). */
  static bool
  wanted (bool quiet, std::size_t points, std::size_t threshold = 200000);

  ProgressDisplay (bool enabled, std::vector<std::string> stages);
  ~ProgressDisplay();
  ProgressDisplay (const ProgressDisplay&) = delete;
  ProgressDisplay&
  operator= (const ProgressDisplay&) = delete;

  /** \brief Start stage \a index (into the stage names given to the constructor). */
  void
  beginStage (std::size_t index);

  /** \brief \a fraction (0 to 1) of the current stage is done; redrawn at most every
   * 0.1 s. */
  void
  update (float fraction);

  /** \brief Erase the bar's line (before a message is printed; the next call draws it
   * again). */
  void
  clear ();

  bool
  enabled () const
  {
    return (enabled_);
  }

private:
  void
  draw ();

  bool enabled_;
  bool drawn_{false};
  std::vector<std::string> stages_;
  std::size_t stage_{0};
  float fraction_{0.0f};
  std::chrono::steady_clock::time_point start_, last_draw_;
};
} // namespace fan_mesh_tools
