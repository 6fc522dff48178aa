/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Clipping a ray to an axis-aligned box: shared by the virtual scanner's ray casters.
 */

#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace fan_mesh_tools {

/** Entry and exit of the ray o + t d in box; false when it misses. */
inline bool
clipToBox (const Eigen::AlignedBox3d& box,
           const Eigen::Vector3d& o,
           const Eigen::Vector3d& d,
           double& t0,
           double& t1)
{
  t0 = 0.0;
  t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double inv = 1.0 / d[a];
    double lo = (box.min()[a] - o[a]) * inv;
    double hi = (box.max()[a] - o[a]) * inv;
    if (lo > hi)
      std::swap (lo, hi);
    if (std::isnan (lo) || std::isnan (hi))
      continue; // parallel to the slab, origin inside it (0 * inf)
    t0 = std::max (t0, lo);
    t1 = std::min (t1, hi);
  }
  return t0 <= t1;
}

} // namespace fan_mesh_tools
