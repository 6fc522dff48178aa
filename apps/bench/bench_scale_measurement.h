/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * bench_scale's measurements: each runs in a child process of its own (bench_scale
 * again, with -child), so that its peak memory (getrusage of the child) is its own. The
 * child's side (runChild), the parent's (measure, pinned to a core or not), and the
 * medians over a row's runs and cores.
 */

#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace bench_scale {
/** What a child measured, and the peak resident memory the parent saw for it. */
struct Measurement {
  bool ok = false;
  double seconds = 0.0;
  std::size_t triangles = 0;
  double peak_bytes = 0.0;
  /// FanMeshReconstruction: the second reconstruction of the process
  double second_seconds = -1.0;
};

/** The median time of \a runs with the largest peak; not ok if any failed. */
Measurement
medianOf (const std::vector<Measurement>& runs);

/** 1-thread figures across the cores a row's runs were pinned to (cores without a run
 * left out). */
struct AcrossCores {
  Measurement
      mean; ///< the mean of the cores' medians (the average core); its second run's too
  double fastest = 0.0; ///< the fastest core's median
  std::string cells;    ///< the cores' medians, "a / b"
};

/** The 1-thread figures of a row whose runs are \a by_core (by the core each was pinned
 * to). */
AcrossCores
acrossCores (const std::vector<std::vector<Measurement>>& by_core);

/** -child loop THREADS -: time computeLoopSeconds.
 * -child fm|fm_fans THREADS FILE (manifold or fans output) | -child gp3 - FILE: load,
 * time the reconstruction; -child ooc|ooc_fans THREADS MEMORY_MB FILE: time
 * pcl_fan_mesh_tiles' whole run (file to file, manifold or fans output). Prints
 * "seconds triangles", and for fm the seconds of a second reconstruction (a new object
 * and mesh, the first mesh freed). */
int
runChild (int argc, char** argv, int at);

/** The cores this process may run on. */
std::vector<int>
allowedCores ();

/** Runs this program as a child with \a arguments, on \a core alone when it is not
 * negative; its printed figures and peak memory. */
Measurement
measure (const std::string& self,
         const std::vector<std::string>& arguments,
         int core = -1);
} // namespace bench_scale
