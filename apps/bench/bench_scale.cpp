/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * bench_scale: FanMeshReconstruction from 50k to millions of scan points, with 1 and 2
 * threads, and PCL's GreedyProjectionTriangulation on the same clouds. Each measurement
 * runs in a child process of its own (this program again, with -child), so that its
 * peak memory (getrusage of the child) is its own: the cloud, the search, the mesh.
 * Times exclude file I/O; GP3's include its normal estimation. A FanMeshReconstruction
 * child meshes its cloud twice and times both: the first reconstruction of a process
 * meets fresh memory only (every page a first touch, slow on a virtual machine), the
 * second the memory the first freed, as a program meshing one cloud after another does.
 * Beside each FM run, a compute loop with no memory traffic runs the same way (1 thread
 * on the same core, then 2 threads): its speed-up is what this machine gives perfectly
 * parallel work at that moment (a virtual machine may run one busy core faster than
 * two); it moves from run to run as FM's does. Prints one Markdown table, and with
 * -plot writes the time-per-point curve as a PNG (gnuplot).
 */

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include "bench_scale_measurement.h"
#include "eval/run_timing.h"
#include "eval/scan_simulator.h"
#include "support/tool_options.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using namespace bench_scale;

/** The curve of microseconds per point against points (log scale), through gnuplot. */
bool
plot (const std::string& data, const std::string& png)
{
  const std::string script = data + ".gp";
  std::ofstream (script)
      << "set terminal pngcairo size 900,560\nset output '" << png << ".tmp'\n"
      << "set logscale x\nset xlabel 'scan points'\nset ylabel 'microseconds per "
         "point'\n"
      << "set key top left\nset grid\nset title 'FanMeshReconstruction against GP3, "
         "2-core machine'\n"
      << "plot '" << data << "' using 1:2 with linespoints title 'FM, 1 thread', "
      << "'' using 1:3 with linespoints title 'FM, 2 threads', "
      << "'' using 1:4 with linespoints title 'GP3 (normals included)'\n";
  const std::string command =
      "gnuplot '" + script + "' && mv '" + png + ".tmp' '" + png + "'";
  return (std::system (command.c_str()) == 0);
}

void
printHelp (const char* name)
{
  std::printf ("usage: %s [-sizes 50000,500000,3000000] [-gp3_max 3000000] [-dir "
               "folder (/tmp/fan_mesh_scale)]\n"
               "       [-plot out.png] [-runs R (3)] [-in_memory_max N (3000000)] "
               "[-memory_mb M (2048)] [-output manifold|fans (manifold)] [-h, --help]\n"
               "Meshes torus scans (6 views) of each size with FanMeshReconstruction "
               "in R rounds, each round\n"
               "running every size once with 1 thread (pinned to each core in turn) "
               "and then 2, and GP3 once per\n"
               "size up to -gp3_max (0: none) after the rounds. Sizes above N are "
               "meshed out of core instead\n"
               "(pcl_fan_mesh_tiles' whole run within M MB, file to file). Each "
               "in-memory FanMeshReconstruction\n"
               "child meshes its cloud twice: the table's 'second run' columns time "
               "the second reconstruction, on\n"
               "the memory the first freed. The plot needs gnuplot.\n"
               "Beside each FM run a loop of pure arithmetic runs the same way: its "
               "speed-up is this machine's\n"
               "for perfectly parallel work at the time, which moves from run to run "
               "as FM's does.\n",
               name);
}
} // namespace

int
main (int argc, char** argv)
{
  if (argc > 3 &&
      std::string (argv[1]) == "-child") // this program measuring, as a child of itself
    return (runChild (argc, argv, 1));
  std::vector<long long> sizes{50000, 500000, 3000000};
  std::string dir = "/tmp/fan_mesh_scale", png;
  long gp3_max = 3000000;
  long in_memory_max = 3000000;
  int runs = 3, memory_mb = 2048;
  std::string output = "manifold";
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.list ("-sizes", sizes)
      .number ("-gp3_max", gp3_max)
      .text ("-dir", dir)
      .text ("-plot", png)
      .number ("-runs", runs)
      .number ("-in_memory_max", in_memory_max)
      .number ("-memory_mb", memory_mb)
      .text ("-output", output);
  if (const std::optional<int> exit_code = line.read())
    return (*exit_code);
  if (!fan_mesh_tools::checkChoice ("-output", output, {"manifold", "fans"}))
    return (1);
  // The children's methods: FanMeshReconstruction and pcl_fan_mesh_tiles in the output
  // mode asked.
  const std::string fm = output == "fans" ? "fm_fans" : "fm";
  const std::string ooc = output == "fans" ? "ooc_fans" : "ooc";
  if (runs < 1 || memory_mb < 4 || sizes.empty()) {
    std::fprintf (stderr,
                  "error: -runs needs a whole number of at least 1, -memory_mb at "
                  "least 4, -sizes at least one size\n");
    return (1);
  }
  std::error_code ec;
  std::error_code folder_error;
  std::filesystem::create_directories (dir, folder_error);
  const std::string self = std::filesystem::canonical ("/proc/self/exe", ec).string();
  if (ec || folder_error || !std::filesystem::is_directory (dir, folder_error)) {
    std::fprintf (
        stderr, "error: cannot use folder '%s' or find this program\n", dir.c_str());
    return (1);
  }
  pcl::console::setVerbosityLevel (pcl::console::L_ERROR);
  // A virtual machine's cores need not be equally fast: one thread is timed on each
  // core in turn, and the 2-thread speed-up is given against the average core and
  // against the fastest.
  std::vector<int> cores = allowedCores();
  if (cores.empty())
    cores.push_back (-1);

  std::printf (
      "torus scans from 6 views; FanMeshReconstruction defaults (UniformGrid search, "
      "automatic tiles of the walk), %s output;\n"
      "FM in %d rounds, each running every size once (1 thread, then 2), so that the "
      "machine's drift over the\n"
      "minutes of the benchmark falls on every row alike; GP3 one run per size, after "
      "the rounds;\n"
      "in memory: time of reconstruct () without file I/O;\n"
      "out of core (above %ld points): the whole pcl_fan_mesh_tiles run within %d MB, "
      "from the PCD file to the PLY\n"
      "file (two pieces meshed side by side, the threads shared between them);\n"
      "1 thread: pinned to each of the %zu cores in turn, 'by core' the median on "
      "each, '1 thread s' their mean\n"
      "(the average core); 2 threads: the median, unpinned; peak = the child process's "
      "maximum resident memory;\n"
      "'second run': in memory, the same child's second reconstruction, on the memory "
      "the first freed;\n"
      "'compute loop speed-up': a loop of pure arithmetic timed the same way beside "
      "each FM run, what this\n"
      "machine gives perfectly parallel work at the time (it moves from run to run, as "
      "FM's does);\n"
      "'out of core / in memory': an out-of-core row's 2-thread time over that of an "
      "in-memory 2-thread run of\n"
      "the last in-memory size right after it (the median over its runs): the two in "
      "the same minutes\n\n",
      output.c_str(),
      runs,
      in_memory_max,
      memory_mb,
      cores.size());
  std::printf (
      "| points | FM | FM 1 thread s | FM 1 thread s by core | FM 2 threads s | 2 "
      "threads speed-up | speed-up vs fastest core "
      "| compute loop speed-up "
      "| FM µs/point (2 thr.) | FM peak MB | FM bytes/point | tri/point | GP3 s | GP3 "
      "/ FM (2 thr.) | GP3 peak MB "
      "| second run: 1 thread s | 2 threads s | speed-up | out of core / in memory |\n"
      "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
      "---:|---:|---:|\n");
  const std::string data = dir + "/scale.dat";
  std::ofstream curve (data);
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  /** A size's cloud file and its runs. */
  struct Row {
    std::string file;
    long long size = 0;     ///< asked for
    std::size_t points = 0; ///< scanned
    bool out_of_core = false;
    std::vector<std::vector<Measurement>> ones, loop_ones; ///< by core
    std::vector<Measurement> twos, loop_twos, references;
  };
  std::vector<Row> rows;
  // The clouds' files go on the way out, whatever happens (up to hundreds of MB each).
  struct FilesRemover {
    const std::vector<Row>& rows;
    ~FilesRemover()
    {
      std::error_code ignored;
      for (const Row& row : rows)
        std::filesystem::remove (row.file, ignored);
    }
  } files_remover{rows};
  for (const long long size : sizes) {
    Row row;
    row.file = dir + "/torus_" + std::to_string (size) + ".pcd";
    row.size = size;
    row.out_of_core = size > in_memory_max;
    row.ones.resize (cores.size());
    row.loop_ones.resize (cores.size());
    const Cloud cloud =
        fan_mesh_tools::scanToSize (*torus,
                                    fan_mesh_tools::viewsAround (*torus, 6),
                                    static_cast<std::size_t> (size));
    row.points = cloud.size();
    rows.push_back (row); // before the write: a partly written file is removed too
    bool saved = false;
    try {
      saved = !cloud.empty() && pcl::io::savePCDFileBinary (row.file, cloud) >= 0;
    }
    catch (const pcl::PCLException&) // PCL's writer throws when it cannot open the file
    {
    }
    if (!saved) {
      std::fprintf (stderr, "error: cannot write '%s'\n", row.file.c_str());
      return (1);
    }
  }
  // The last in-memory size, timed again right after each out-of-core 2-thread run.
  const auto reference = std::find_if (
      rows.rbegin(), rows.rend(), [] (const Row& row) { return (!row.out_of_core); });
  const std::string budget = std::to_string (memory_mb);
  // Rounds: each round runs every size once (1 thread on the round's core, then 2
  // threads), so that the machine's drift over the minutes of a benchmark falls on
  // every row alike.
  for (int round = 0; round < runs; ++round)
    for (Row& row : rows) {
      const auto fanMesh = [&] (const std::string& threads, int core) {
        return (row.out_of_core
                    ? measure (self, {"-child", ooc, threads, budget, row.file}, core)
                    : measure (self, {"-child", fm, threads, row.file}, core));
      };
      const auto computeLoop = [&] (const std::string& threads, int core) {
        return (measure (self, {"-child", "loop", threads, "-"}, core));
      };
      const std::size_t slot = static_cast<std::size_t> (round) % cores.size();
      row.ones[slot].push_back (fanMesh ("1", cores[slot]));
      row.loop_ones[slot].push_back (computeLoop ("1", cores[slot]));
      row.twos.push_back (fanMesh ("2", -1));
      if (row.out_of_core && reference != rows.rend())
        row.references.push_back (
            measure (self, {"-child", fm, "2", reference->file}, -1));
      row.loop_twos.push_back (computeLoop ("2", -1));
    }
  for (const Row& row : rows) {
    const double n = static_cast<double> (row.points);
    // The loop's speed-up the way FM's is taken: the mean of the cores' medians over
    // the median.
    const Measurement loop_one = acrossCores (row.loop_ones).mean,
                      loop_two = medianOf (row.loop_twos);
    char loop_cell[32] = "-";
    if (loop_one.ok && loop_two.ok)
      std::snprintf (
          loop_cell, sizeof (loop_cell), "%.2fx", loop_one.seconds / loop_two.seconds);
    const AcrossCores ones = acrossCores (row.ones);
    const Measurement& one = ones.mean;
    const Measurement two = medianOf (row.twos);
    // GP3 once (minutes), after the rounds.
    Measurement gp3;
    if (row.size <= gp3_max && !row.out_of_core)
      gp3 = measure (self, {"-child", "gp3", "-", row.file});
    if (!one.ok || !two.ok) {
      std::fprintf (
          stderr, "error: the reconstruction of '%s' failed\n", row.file.c_str());
      return (1);
    }
    const double peak = std::max (one.peak_bytes, two.peak_bytes);
    char gp3_cells[96] = "| - | - | - |";
    if (gp3.ok)
      std::snprintf (gp3_cells,
                     sizeof (gp3_cells),
                     "| %.2f | %.1fx | %.0f |",
                     gp3.seconds,
                     gp3.seconds / two.seconds,
                     gp3.peak_bytes / 1e6);
    std::vector<double> against_reference;
    for (std::size_t r = 0; r < row.references.size() && r < row.twos.size(); ++r)
      if (row.references[r].ok && row.twos[r].ok && row.references[r].seconds > 0.0)
        against_reference.push_back (row.twos[r].seconds / row.references[r].seconds);
    char reference_cell[32] = "-";
    if (!against_reference.empty())
      std::snprintf (reference_cell,
                     sizeof (reference_cell),
                     "%.1fx",
                     fan_mesh_tools::median (against_reference));
    char second_cells[96] = "| - | - | - |";
    if (one.second_seconds > 0.0 && two.second_seconds > 0.0)
      std::snprintf (second_cells,
                     sizeof (second_cells),
                     "| %.3f | %.3f | %.2fx |",
                     one.second_seconds,
                     two.second_seconds,
                     one.second_seconds / two.second_seconds);
    std::printf ("| %zu | %s | %.3f | %s | %.3f | %.2fx | %.2fx | %s | %.2f | %.0f | "
                 "%.0f | %.2f %s%s %s |\n",
                 row.points,
                 row.out_of_core ? ("out of core, " + budget + " MB").c_str()
                                 : "in memory",
                 one.seconds,
                 ones.cells.c_str(),
                 two.seconds,
                 one.seconds / two.seconds,
                 ones.fastest / two.seconds,
                 loop_cell,
                 1e6 * two.seconds / n,
                 peak / 1e6,
                 peak / n,
                 static_cast<double> (two.triangles) / n,
                 gp3_cells,
                 second_cells + 1,
                 reference_cell);
    std::fflush (stdout);
    curve << row.points << ' ' << 1e6 * one.seconds / n << ' ' << 1e6 * two.seconds / n
          << ' ';
    if (gp3.ok)
      curve << 1e6 * gp3.seconds / n << '\n';
    else
      curve << "NaN\n";
  }
  curve.close();
  if (!png.empty() && !plot (data, png)) {
    std::fprintf (
        stderr,
        "error: gnuplot could not write '%s' (Debian: apt-get install gnuplot-nox)\n",
        png.c_str());
    return (1);
  }
  return (0);
}
