/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh_scan: writes a scan-like cloud of an analytic shape (a virtual range
 * scanner: several views, a regular angular grid per view, optional range noise), for
 * demos, tests and benchmarks.
 */

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include "eval/scan_simulator.h"
#include "io/mesh_io.h"
#include "support/main_guard.h"
#include "support/tool_options.h"

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

namespace {
void
printHelp (const char* name)
{
  std::printf (
      "usage: %s sphere|torus|box output.pcd [options]\n"
      "  -points N   about N points in all (default 200000)\n"
      "  -views V    views around the shape, 1 to 64 (default 6: +-x, +-y, +-z)\n"
      "  -noise S    range noise sigma as a fraction of the shape size (default 0)\n"
      "  -seed S     noise seed, 0 to 4294967295 (default 1)\n"
      "  -h, --help  this help\n",
      name);
}

int
run (int argc, char** argv)
{
  int points = 200000, views = 6;
  std::uint32_t seed = 1;
  double noise = 0.0;
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.positionals (2, 2, "need a shape and an output .pcd file")
      .number ("-points", points)
      .number ("-views", views)
      .number ("-noise", noise)
      .number ("-seed", seed);
  if (const std::optional<int> exit_code = line.read())
    return (*exit_code);
  const std::string shape_name = argv[1], output = argv[2];
  if (points < 100 || points > 100000000 || views < 1 || views > 64 ||
      !(noise >= 0.0 && noise < 0.5)) {
    std::fprintf (stderr,
                  "error: -points must be 100 to 100000000, -views 1 to 64, -noise 0 "
                  "to under 0.5\n");
    return (1);
  }
  fan_mesh_tools::Shape::ConstPtr shape;
  if (shape_name == "sphere")
    shape = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  else if (shape_name == "torus")
    shape = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  else if (shape_name == "box")
    shape = fan_mesh_tools::makeBox (Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d::Constant (1.0));
  else {
    std::fprintf (stderr,
                  "error: unknown shape '%s' (use sphere, torus or box)\n",
                  shape_name.c_str());
    return (1);
  }
  if (fan_mesh_tools::extensionOf (output) != "pcd") {
    std::fprintf (stderr, "error: the output must be a .pcd file\n");
    return (1);
  }
  const pcl::PointCloud<pcl::PointXYZ> cloud =
      fan_mesh_tools::scanToSize (*shape,
                                  fan_mesh_tools::viewsAround (*shape, views),
                                  static_cast<std::size_t> (points),
                                  noise,
                                  seed);
  std::string error;
  const pcl::console::VERBOSITY_LEVEL level = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel (
      pcl::console::L_ALWAYS); // a failure is reported in one line below
  const bool written = fan_mesh_tools::writeAtomically (
      output,
      [&] (const std::string& temporary, std::string&) {
        return (pcl::io::savePCDFileBinary (temporary, cloud) >= 0);
      },
      error);
  pcl::console::setVerbosityLevel (level);
  if (!written) {
    std::fprintf (stderr, "error: %s\n", error.c_str());
    return (1);
  }
  pcl::console::print_info ("wrote %s: %zu points of a %s scanned from %d views\n",
                            output.c_str(),
                            cloud.size(),
                            shape_name.c_str(),
                            views);
  return (0);
}
} // namespace

int
main (int argc, char** argv)
{
  return (fan_mesh_tools::guardedMain (argc, argv, run));
}
