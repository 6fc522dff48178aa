/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "support/progress_display.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

bool
fan_mesh_tools::ProgressDisplay::wanted (bool quiet,
                                         std::size_t points,
                                         std::size_t threshold)
{
  return (!quiet && points > threshold && isatty (STDERR_FILENO) == 1);
}

fan_mesh_tools::ProgressDisplay::ProgressDisplay (bool enabled,
                                                  std::vector<std::string> stages)
: enabled_ (enabled && !stages.empty())
, stages_ (std::move (stages))
, start_ (std::chrono::steady_clock::now())
{}

fan_mesh_tools::ProgressDisplay::~ProgressDisplay() { clear(); }

void
fan_mesh_tools::ProgressDisplay::beginStage (std::size_t index)
{
  stage_ = std::min (index, stages_.size() - 1);
  fraction_ = 0.0f;
  draw();
}

void
fan_mesh_tools::ProgressDisplay::update (float fraction)
{
  fraction_ = std::clamp (fraction, 0.0f, 1.0f);
  if (std::chrono::steady_clock::now() - last_draw_ >= std::chrono::milliseconds (100))
    draw();
}

void
fan_mesh_tools::ProgressDisplay::clear()
{
  if (!enabled_ || !drawn_)
    return;
  std::fputs ("\r\033[K", stderr);
  std::fflush (stderr);
  drawn_ = false;
}

void
fan_mesh_tools::ProgressDisplay::draw()
{
  if (!enabled_)
    return;
  constexpr int width = 30;
  const double done =
      (static_cast<double> (stage_) + fraction_) / static_cast<double> (stages_.size());
  const int filled = static_cast<int> (done * width + 0.5);
  last_draw_ = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double> (last_draw_ - start_).count();
  std::fprintf (stderr,
                "\r\033[K[%.*s%.*s] %zu/%zu %s  %.1f s",
                filled,
                "##############################",
                width - filled,
                "..............................",
                stage_ + 1,
                stages_.size(),
                stages_[stage_].c_str(),
                seconds);
  std::fflush (stderr);
  drawn_ = true;
}
