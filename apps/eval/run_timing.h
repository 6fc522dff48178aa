/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Timing of the methods the benchmarks and the compare tool run side by side.
 */

#pragma once

#include <functional>
#include <vector>

namespace fan_mesh_tools {
/** \brief Wall time of one call of \a job (seconds). */
double
secondsOf (const std::function<void()>& job);

/** \brief Median of \a times (of an even count, the mean of the middle two; 0 when
 * empty). */
double
median (std::vector<double> times);
} // namespace fan_mesh_tools
