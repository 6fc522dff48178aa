/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "run_timing.h"

#include <pcl/common/time.h>

#include <algorithm>

double
fan_mesh_tools::secondsOf (const std::function<void ()>& job)
{
  pcl::StopWatch watch;
  job ();
  return (watch.getTimeSeconds ());
}

double
fan_mesh_tools::median (std::vector<double> times)
{
  if (times.empty ())
    return (0.0);
  std::sort (times.begin (), times.end ());
  return (times[times.size () / 2]);
}
