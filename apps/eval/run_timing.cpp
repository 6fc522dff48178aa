/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/run_timing.h"

#include <pcl/common/time.h>

#include <algorithm>

double
fan_mesh_tools::secondsOf (const std::function<void()>& job)
{
  pcl::StopWatch watch;
  job();
  return (watch.getTimeSeconds());
}

double
fan_mesh_tools::median (std::vector<double> times)
{
  if (times.empty())
    return (0.0);
  std::sort (times.begin(), times.end());
  const std::size_t half = times.size() / 2;
  return (times.size() % 2 == 1 ? times[half] : (times[half - 1] + times[half]) / 2.0);
}
