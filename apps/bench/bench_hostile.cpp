/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * bench_hostile: hostile geometry against a plain scan of the same size. Each case (a
 * sphere scan with copies of points, far points, at extreme scales or in float UTM
 * coordinates; an exact grid, a needle, coincident planes, lines) is made at each size
 * and meshed with the defaults, in a child process of its own. Prints, per case and
 * size, the median time of reconstruct (), its peak memory beyond the cloud, the
 * outcome (triangles, or the error line), the ratios to the plain scan, whether the
 * triangles are the plain scan's where they must be, and the growth from the smallest
 * size to the largest against n log n. Then one far point beside a larger scan.
 */

#include <pcl/console/print.h>
#include <pcl/surface/fan_mesh.h>

#include "eval/run_timing.h"
#include "eval/scan_simulator.h"
#include "support/tool_options.h"
#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/** A six-view scan of the unit sphere of about \a n points. */
Cloud
sphereScan (std::size_t n)
{
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  return (fan_mesh_tools::scanToSize (
      *sphere, fan_mesh_tools::viewsAround (*sphere, 6), n));
}

/** \a cloud with its positions times \a scale, then moved by \a offset (in float). */
Cloud
moved (Cloud cloud,
       float scale,
       const Eigen::Vector3f& offset = Eigen::Vector3f::Zero())
{
  for (pcl::PointXYZ& p : cloud)
    p.getVector3fMap() = p.getVector3fMap() * scale + offset;
  return (cloud);
}

/** \a n points jittered about a square grid of spacing 1 at height \a z (none: exact).
 */
Cloud
planeGrid (std::size_t n, float z, double jitter, std::uint32_t seed)
{
  const int side = static_cast<int> (std::ceil (std::sqrt (static_cast<double> (n))));
  std::mt19937 rng (seed);
  std::uniform_real_distribution<float> offset (-jitter, jitter);
  Cloud cloud;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side && cloud.size() < n; ++i) {
      const float dx = jitter > 0.0 ? offset (rng) : 0.0f,
                  dy = jitter > 0.0 ? offset (rng) : 0.0f;
      cloud.push_back (pcl::PointXYZ (i + dx, j + dy, z));
    }
  return (cloud);
}

/** \a lines parallel lines 1 apart in a plane, of \a n points in all, each of length 1.
 */
Cloud
parallelLines (std::size_t n, int lines)
{
  Cloud cloud;
  const std::size_t per_line = n / lines;
  for (int l = 0; l < lines; ++l)
    for (std::size_t i = 0; i < per_line; ++i)
      cloud.push_back (pcl::PointXYZ (
          static_cast<float> (i) / per_line, static_cast<float> (l), 0.0f));
  return (cloud);
}

/** A needle: a tube of radius 0.002 and length 2 along x, \a n points in rings evenly
 * spaced around and along. */
Cloud
needle (std::size_t n)
{
  const double radius = 0.002, length = 2.0;
  const double spacing = std::sqrt (2.0 * M_PI * radius * length / n);
  const int around =
      std::max (3, static_cast<int> (std::lround (2.0 * M_PI * radius / spacing)));
  const std::size_t rings = n / around;
  Cloud cloud;
  for (std::size_t r = 0; r < rings; ++r)
    for (int a = 0; a < around; ++a) {
      const double angle = (a + 0.5 * (r % 2)) * 2.0 * M_PI / around;
      cloud.push_back (pcl::PointXYZ (static_cast<float> (length * r / rings),
                                      static_cast<float> (radius * std::cos (angle)),
                                      static_cast<float> (radius * std::sin (angle))));
    }
  return (cloud);
}

/** A hostile case: how its cloud is made at size n, whether its triangles must be those
 * of the plain scan of that size, and whether it has a surface to mesh (lines have
 * none: no triangle is their right outcome). */
struct Case {
  std::string name;
  std::function<Cloud (std::size_t)> make;
  bool same_as_plain = false;
  bool has_surface = true;
};

std::vector<Case>
hostileCases ()
{
  std::vector<Case> cases;
  cases.push_back ({"plain sphere scan", sphereScan, true});
  cases.push_back ({"+10 % copies of its points",
                    [] (std::size_t n) {
                      Cloud cloud = sphereScan (n);
                      std::mt19937 rng (3);
                      std::uniform_int_distribution<std::size_t> pick (
                          0, cloud.size() - 1);
                      const std::size_t size = cloud.size();
                      for (std::size_t i = 0; i < size / 10; ++i)
                        cloud.push_back (cloud[pick (rng)]);
                      return (cloud);
                    },
                    true});
  cases.push_back ({"+n/2 copies of one point",
                    [] (std::size_t n) {
                      Cloud cloud = sphereScan (n);
                      const pcl::PointXYZ first = cloud[0];
                      cloud.resize (cloud.size() + cloud.size() / 2, first);
                      return (cloud);
                    },
                    true});
  cases.push_back ({"+1 point at (1e9, 1e9, 1e9)",
                    [] (std::size_t n) {
                      Cloud cloud = sphereScan (n);
                      cloud.push_back (pcl::PointXYZ (1e9f, 1e9f, 1e9f));
                      return (cloud);
                    },
                    true});
  cases.push_back ({"+0.1 % points 1e6 to 1e9 out",
                    [] (std::size_t n) {
                      Cloud cloud = sphereScan (n);
                      std::mt19937 rng (5);
                      std::normal_distribution<float> direction;
                      std::uniform_real_distribution<float> exponent (6.0f, 9.0f);
                      const std::size_t size = cloud.size();
                      for (std::size_t i = 0; i < size / 1000; ++i) {
                        Eigen::Vector3f d (
                            direction (rng), direction (rng), direction (rng));
                        d = d.normalized() * std::pow (10.0f, exponent (rng));
                        cloud.push_back (pcl::PointXYZ (d.x(), d.y(), d.z()));
                      }
                      return (cloud);
                    },
                    false});
  cases.push_back (
      {"scaled by 2^-100",
       [] (std::size_t n) { return (moved (sphereScan (n), std::ldexp (1.0f, -100))); },
       true});
  cases.push_back (
      {"scaled by 2^100",
       [] (std::size_t n) { return (moved (sphereScan (n), std::ldexp (1.0f, 100))); },
       true});
  cases.push_back ({"radius 100 at float UTM",
                    [] (std::size_t n) {
                      return (
                          moved (sphereScan (n),
                                 100.0f,
                                 Eigen::Vector3f (512345.25f, 5412345.75f, 250.5f)));
                    },
                    false});
  cases.push_back ({"exact square grid (ties)",
                    [] (std::size_t n) { return (planeGrid (n, 0.0f, 0.0, 1)); },
                    false});
  cases.push_back ({"needle (tube 2 long, 0.004 wide)", needle, false});
  cases.push_back ({"two planes 0.001 spacing apart",
                    [] (std::size_t n) {
                      Cloud cloud = planeGrid (n / 2, 0.0f, 0.3, 1);
                      cloud += planeGrid (n / 2, 0.001f, 0.3, 2);
                      return (cloud);
                    },
                    false});
  cases.push_back ({"one line",
                    [] (std::size_t n) { return (parallelLines (n, 1)); },
                    false,
                    false});
  cases.push_back ({"10 parallel lines 2000 spacings apart",
                    [] (std::size_t n) { return (parallelLines (n, 10)); },
                    false,
                    false});
  return (cases);
}

/** One cloud's figures in a child. */
struct Run {
  double seconds = 0.0;   ///< the median
  double megabytes = 0.0; ///< peak resident memory during the first reconstruct ()
  std::size_t points = 0, triangles = 0;
  std::uint64_t checksum = 0; ///< of the triangles, in order
};

/** What a child measured of one cloud. */
struct Figures {
  bool ok = false; ///< the child ran to its end
  Run run;
  char outcome[160] = {}; ///< the first error line, if any
};

/** A kernel figure of /proc/self/status ("VmRSS", "VmHWM"), in MB. */
double
statusMegabytes (const std::string& key)
{
  std::ifstream status ("/proc/self/status");
  for (std::string line; std::getline (status, line);)
    if (line.compare (0, key.size() + 1, key + ":") == 0)
      return (std::stod (line.substr (key.size() + 1)) / 1024.0);
  return (0.0);
}

/** One reconstruction of \a cloud (defaults, one thread), into \a run's figures (the
 * memory, triangles and checksum when \a first). \return its time */
double
reconstructOnce (const Cloud::Ptr& cloud, bool first, Run& run)
{
  pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
  fan_mesh.setInputCloud (cloud);
  fan_mesh.setNumberOfThreads (1);
  std::vector<pcl::Vertices> polygons;
  malloc_trim (0);
  const double before = statusMegabytes ("VmRSS");
  std::ofstream ("/proc/self/clear_refs") << "5"; // the peak starts again from here
  const double seconds =
      fan_mesh_tools::secondsOf ([&] { fan_mesh.reconstruct (polygons); });
  if (first) {
    run.megabytes = statusMegabytes ("VmHWM") - before;
    run.points = cloud->size();
    run.triangles = polygons.size();
    std::uint64_t hash = 1469598103934665603ull;
    for (const pcl::Vertices& v : polygons)
      for (const pcl::index_t i : v.vertices)
        hash = (hash ^ static_cast<std::uint64_t> (i)) * 1099511628211ull;
    run.checksum = hash;
  }
  return (seconds);
}

/** In the child: make the case's cloud, reconstruct it once for its memory, its
 * triangles and its error line (in a fresh process), then \a runs times more. */
Figures
runCase (const Case& c, std::size_t n, int runs)
{
  Figures figures;
  const Cloud::Ptr cloud (new Cloud (c.make (n)));
  // The reconstruction's error lines go to a file, to be reported.
  std::FILE* errors = std::tmpfile();
  if (errors)
    dup2 (fileno (errors), STDERR_FILENO);
  reconstructOnce (cloud, true, figures.run);
  if (errors) {
    std::fflush (stderr);
    std::rewind (errors);
    if (std::fgets (figures.outcome, sizeof (figures.outcome), errors))
      figures.outcome[std::strcspn (figures.outcome, "\n")] = '\0';
  }
  std::vector<double> times;
  for (int run = 0; run < runs; ++run)
    times.push_back (reconstructOnce (cloud, false, figures.run));
  figures.run.seconds = fan_mesh_tools::median (times);
  figures.ok = true;
  return (figures);
}

/** runCase in a child process of its own (its memory its own). */
Figures
measure (const Case& c, std::size_t n, int runs)
{
  Figures figures;
  int channel[2];
  if (pipe (channel) != 0)
    return (figures);
  std::fflush (stdout);
  const pid_t child = fork();
  if (child == 0) {
    close (channel[0]);
    const Figures measured = runCase (c, n, runs);
    const ssize_t written = write (channel[1], &measured, sizeof (measured));
    _exit (written == static_cast<ssize_t> (sizeof (measured)) ? 0 : 1);
  }
  close (channel[1]);
  Figures read_back;
  const bool got = child > 0 && read (channel[0], &read_back, sizeof (read_back)) ==
                                    static_cast<ssize_t> (sizeof (read_back));
  close (channel[0]);
  int status = 0;
  if (child > 0)
    waitpid (child, &status, 0);
  if (got && WIFEXITED (status) && WEXITSTATUS (status) == 0)
    figures = read_back;
  else
    std::snprintf (figures.outcome,
                   sizeof (figures.outcome),
                   "the child died (%s)",
                   WIFSIGNALED (status) ? strsignal (WTERMSIG (status)) : "no figures");
  return (figures);
}

/** "123,456 triangles", or the error line, shortened. */
std::string
outcomeOf (const Figures& f)
{
  if (!f.ok || f.run.triangles == 0) {
    std::string line = f.outcome[0] ? f.outcome : "no triangle";
    const std::size_t bracket = line.find ("] ");
    if (line.compare (0, 5, "[pcl:") == 0 && bracket != std::string::npos)
      line = line.substr (bracket + 2);
    return ((f.ok ? "refused: " : "") + line.substr (0, 70));
  }
  return (std::to_string (f.run.triangles) + " triangles");
}

/** A case's time and memory over the plain scan's. */
struct Ratios {
  double time = 0.0, memory = 0.0;
};

Ratios
ratiosOf (const Run& hostile, const Run& plain)
{
  return {hostile.seconds / plain.seconds,
          hostile.megabytes / std::max (plain.megabytes, 1e-3)};
}

/** Growth of \a later's time over \a earlier's, at sizes \a n1 and \a n0, against n
 * log n's. */
double
growthOverNLogN (double earlier, double later, double n0, double n1)
{
  return ((later / earlier) / (n1 * std::log (n1) / (n0 * std::log (n0))));
}

void
printHelp (const char* program)
{
  std::printf (
      "usage: %s [options]\n"
      "Hostile geometry against a plain sphere scan of the same size, each case in a\n"
      "child process, each beside the plain scan measured just before it: median time\n"
      "of reconstruct () (defaults, 1 thread; after a first run that gives the peak\n"
      "memory beyond the cloud, the outcome and the triangles), the ratios to the "
      "plain\n"
      "scan, whether the triangles are the plain scan's where they must be, and the\n"
      "growth from the smallest size to the largest over n log n's.\n"
      "  -sizes A,B,...     points of the base scans (default 20000,200000)\n"
      "  -runs R            reconstructions per case and size (default 3)\n"
      "  -stray_points N    the far-point row's scan size (default 1000000; 0: none)\n"
      "  -h, --help         this help\n",
      program);
}
} // namespace

int
main (int argc, char** argv)
{
  std::vector<std::size_t> sizes{20000, 200000};
  int runs = 3;
  std::size_t stray_points = 1000000;
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.list ("-sizes", sizes)
      .number ("-runs", runs)
      .number ("-stray_points", stray_points);
  if (const auto exit_code = line.read())
    return (*exit_code);
  if (sizes.empty() || runs < 1 || runs > 100) {
    std::fprintf (stderr,
                  "error: need -sizes of at least one size and -runs 1 to 100\n");
    return (1);
  }
  for (const std::size_t n : sizes)
    if (n < 100 || n > 50000000) {
      std::fprintf (stderr, "error: -sizes must lie within 100 to 50000000\n");
      return (1);
    }
  pcl::console::setVerbosityLevel (pcl::console::L_ERROR);

  const std::vector<Case> cases = hostileCases();
  const Case& plain = cases.front();
  measure (plain, sizes.front(), 1); // a first run warms the machine up
  const char* const table_head =
      "| case | size | points | time s | plain's s | x plain | MB | plain's MB | "
      "x plain | outcome | plain's triangles | growth / n log n (plain's) |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---:|\n";
  std::printf ("%s", table_head);
  bool all_hold = true;
  // The plain scan is measured again beside each case, just before it.
  const auto measurePair =
      [&] (const Case& c, std::size_t n, Figures& hostile, Figures& reference) {
        reference = measure (plain, n, runs);
        hostile = measure (c, n, runs);
      };
  // One row of the table; whether the case holds its time bound and its outcome.
  const auto printRow = [] (const Case& c,
                            std::size_t n,
                            const Figures& hostile,
                            const Figures& reference,
                            double time_bound,
                            const char* growth) {
    const Run &h = hostile.run, &p = reference.run;
    const Ratios ratios = ratiosOf (h, p);
    const char* same = !c.same_as_plain           ? "-"
                       : h.checksum == p.checksum ? "same"
                                                  : "DIFFERENT";
    std::printf (
        "| %s | %zu | %zu | %.3f | %.3f | %.2f | %.1f | %.1f | %.2f | %s | %s | "
        "%s |\n",
        c.name.c_str(),
        n,
        h.points,
        h.seconds,
        p.seconds,
        ratios.time,
        h.megabytes,
        p.megabytes,
        ratios.memory,
        outcomeOf (hostile).c_str(),
        same,
        growth);
    std::fflush (stdout);
    return (hostile.ok && reference.ok && ratios.time <= time_bound &&
            (h.triangles > 0) == c.has_surface && std::strcmp (same, "DIFFERENT") != 0);
  };
  for (const Case& c : cases) {
    std::vector<Figures> hostile (sizes.size()), reference (sizes.size());
    for (std::size_t s = 0; s < sizes.size(); ++s) {
      measurePair (c, sizes[s], hostile[s], reference[s]);
      char growth[64] = "";
      if (s + 1 == sizes.size() && sizes.size() > 1) {
        const double n0 = static_cast<double> (sizes.front()),
                     n1 = static_cast<double> (sizes.back());
        const double hostile_growth = growthOverNLogN (
                         hostile[0].run.seconds, hostile[s].run.seconds, n0, n1),
                     plain_growth = growthOverNLogN (
                         reference[0].run.seconds, reference[s].run.seconds, n0, n1);
        std::snprintf (
            growth, sizeof (growth), "%.2f (%.2f)", hostile_growth, plain_growth);
        // The machine's own growth (caches) is the plain scan's.
        all_hold = all_hold && hostile_growth <= std::max (1.0, plain_growth) * 1.1;
      }
      all_hold =
          printRow (c, sizes[s], hostile[s], reference[s], 2.0, growth) && all_hold;
    }
  }
  if (stray_points > 0) {
    // One far point beside a larger scan: within 1.1x the time and the memory.
    Figures hostile, reference;
    measurePair (cases[3], stray_points, hostile, reference);
    std::printf ("\n%s", table_head);
    all_hold = printRow (cases[3], stray_points, hostile, reference, 1.1, "") &&
               ratiosOf (hostile.run, reference.run).memory <= 1.1 && all_hold;
  }
  std::printf ("\n%s\n",
               all_hold
                   ? "every case within 2x the plain scan's time, growing no faster "
                     "than n log n, meshed where it has a surface"
                   : "SOME CASE FAILS a bound above");
  return (0);
}
