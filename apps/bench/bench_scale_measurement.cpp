/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "bench_scale_measurement.h"

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/surface/fan_mesh.h>

#include "eval/greedy_projection.h"
#include "eval/mesh_metrics.h"
#include "eval/run_timing.h"
#include "out_of_core/out_of_core_mesher.h"
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace bench_scale {
namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/** Where computeLoopSeconds leaves its result, so that its loop is not optimised away.
 */
volatile std::uint64_t loop_result = 0;

/** Seconds for a fixed amount of arithmetic (eight independent integer chains, no
 * memory traffic), split evenly over \a threads threads. */
double
computeLoopSeconds (int threads)
{
  constexpr long long rounds = 200000000;
  std::uint64_t sink = 0;
  const double seconds = fan_mesh_tools::secondsOf ([&] {
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    {
#ifdef _OPENMP
      const long long share = rounds / omp_get_num_threads();
      std::uint64_t a = 1 + omp_get_thread_num(), b = 2, c = 3, d = 4, e = 5, f = 6,
                    g = 7, h = 8;
      for (long long i = 0; i < share; ++i) {
        a = a * 3 + b;
        b ^= a >> 3;
        c = c * 5 + d;
        d ^= c >> 5;
        e = e * 7 + f;
        f ^= e >> 7;
        g = g * 9 + h;
        h ^= g >> 9;
      }
      sink += a + b + c + d + e + f + g + h;
#endif
    }
  });
  loop_result = sink;
  return (seconds);
}
} // namespace

Measurement
medianOf (const std::vector<Measurement>& runs)
{
  Measurement m;
  m.ok = !runs.empty();
  std::vector<double> times, second_times;
  for (const Measurement& run : runs) {
    m.ok = m.ok && run.ok;
    times.push_back (run.seconds);
    if (run.second_seconds >= 0.0)
      second_times.push_back (run.second_seconds);
    m.triangles = run.triangles;
    m.peak_bytes = std::max (m.peak_bytes, run.peak_bytes);
  }
  m.seconds = fan_mesh_tools::median (times);
  if (second_times.size() == runs.size())
    m.second_seconds = fan_mesh_tools::median (second_times);
  return (m);
}

AcrossCores
acrossCores (const std::vector<std::vector<Measurement>>& by_core)
{
  AcrossCores across;
  Measurement& mean = across.mean;
  mean.second_seconds = 0.0;
  std::size_t timed = 0;
  for (const std::vector<Measurement>& on_core : by_core) {
    if (on_core.empty())
      continue;
    const Measurement m = medianOf (on_core);
    mean.ok = (timed == 0 || mean.ok) && m.ok;
    mean.seconds += m.seconds;
    mean.second_seconds = m.second_seconds < 0.0 || mean.second_seconds < 0.0
                              ? -1.0
                              : mean.second_seconds + m.second_seconds;
    mean.peak_bytes = std::max (mean.peak_bytes, m.peak_bytes);
    across.fastest = timed == 0 ? m.seconds : std::min (across.fastest, m.seconds);
    char cell[32];
    std::snprintf (cell, sizeof (cell), "%s%.3f", timed == 0 ? "" : " / ", m.seconds);
    across.cells += cell;
    ++timed;
  }
  mean.seconds /= static_cast<double> (std::max<std::size_t> (timed, 1));
  if (mean.second_seconds >= 0.0)
    mean.second_seconds /= static_cast<double> (std::max<std::size_t> (timed, 1));
  return (across);
}

int
runChild (int argc, char** argv, int at)
{
  pcl::console::setVerbosityLevel (pcl::console::L_ERROR);
  const std::string method = argv[at + 1];
  const std::string file = argv[argc - 1];
  if (method == "loop") {
    std::printf ("%.6f 0\n", computeLoopSeconds (std::atoi (argv[at + 2])));
    return (0);
  }
  if (method == "ooc" || method == "ooc_fans") {
    fan_mesh_tools::OutOfCoreSettings settings;
    settings.manifold = method == "ooc";
    settings.input = file;
    settings.output = file + ".mesh.ply";
    settings.threads = std::atoi (argv[at + 2]);
    settings.memory_mb = std::atof (argv[at + 3]);
    fan_mesh_tools::OutOfCoreReport report;
    std::string error;
    bool done = false;
    const double seconds = fan_mesh_tools::secondsOf (
        [&] { done = fan_mesh_tools::meshOutOfCore (settings, report, error); });
    std::error_code ignored;
    std::filesystem::remove (settings.output, ignored);
    if (!done) {
      std::fprintf (stderr, "error: %s\n", error.c_str());
      return (1);
    }
    std::printf (
        "%.6f %zu\n", seconds, report.triangles - report.seam_duplicates_removed);
    return (0);
  }
  Cloud::Ptr cloud (new Cloud);
  if (pcl::io::loadPCDFile (file, *cloud) < 0)
    return (1);
  pcl::PolygonMesh mesh;
  double seconds = 0.0;
  if (method == "fm" || method == "fm_fans") {
    const auto reconstruct = [&] (pcl::PolygonMesh& out) {
      pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
      fan_mesh.setInputCloud (cloud);
      if (method == "fm_fans")
        fan_mesh.setOutputMode (pcl::fan_mesh::OutputMode::fans);
      fan_mesh.setNumberOfThreads (
          static_cast<unsigned int> (std::atoi (argv[at + 2])));
      return (fan_mesh_tools::secondsOf ([&] { fan_mesh.reconstruct (out); }));
    };
    {
      pcl::PolygonMesh first;
      seconds = reconstruct (first);
    }
    const double second = reconstruct (mesh);
    std::printf ("%.6f %zu %.6f\n", seconds, mesh.polygons.size(), second);
  }
  else {
    const auto parameters = fan_mesh_tools::greedyProjectionParametersFor (
        fan_mesh_tools::meanSpacing (*cloud));
    seconds = fan_mesh_tools::secondsOf (
        [&] { fan_mesh_tools::greedyProjection (cloud, parameters, mesh); });
    std::printf ("%.6f %zu\n", seconds, mesh.polygons.size());
  }
  return (0);
}

std::vector<int>
allowedCores ()
{
  std::vector<int> cores;
  cpu_set_t set;
  CPU_ZERO (&set);
  if (sched_getaffinity (0, sizeof (set), &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET (c, &set))
        cores.push_back (c);
  return (cores);
}

Measurement
measure (const std::string& self, const std::vector<std::string>& arguments, int core)
{
  Measurement m;
  int pipe_ends[2];
  if (pipe (pipe_ends) != 0)
    return (m);
  const pid_t pid = fork();
  if (pid == 0) {
    if (core >= 0) {
      cpu_set_t set;
      CPU_ZERO (&set);
      CPU_SET (core, &set);
      sched_setaffinity (0, sizeof (set), &set);
    }
    dup2 (pipe_ends[1], STDOUT_FILENO);
    close (pipe_ends[0]);
    std::vector<char*> argv{const_cast<char*> (self.c_str())};
    for (const std::string& a : arguments)
      argv.push_back (const_cast<char*> (a.c_str()));
    argv.push_back (nullptr);
    execv (self.c_str(), argv.data());
    _exit (127);
  }
  close (pipe_ends[1]);
  std::string text;
  char buffer[256];
  ssize_t got;
  while ((got = read (pipe_ends[0], buffer, sizeof (buffer))) > 0)
    text.append (buffer, static_cast<std::size_t> (got));
  close (pipe_ends[0]);
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || wait4 (pid, &status, 0, &usage) < 0 || !WIFEXITED (status) ||
      WEXITSTATUS (status) != 0)
    return (m);
  std::istringstream figures (text);
  m.ok = static_cast<bool> (figures >> m.seconds >> m.triangles);
  if (!(figures >> m.second_seconds))
    m.second_seconds = -1.0;
  m.peak_bytes = static_cast<double> (usage.ru_maxrss) * 1024.0;
  return (m);
}
} // namespace bench_scale
