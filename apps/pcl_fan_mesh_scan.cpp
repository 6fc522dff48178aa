/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh_scan: writes a scan-like cloud of an analytic shape (a virtual range
 * scanner: several views, a regular angular grid per view, optional range noise), or
 * with -organized one organized frame of a range camera, for demos, tests and
 * benchmarks.
 */

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include "eval/range_camera.h"
#include "eval/scan_scenes.h"
#include "eval/scan_simulator.h"
#include "io/mesh_io.h"
#include "io/printable_text.h"
#include "support/main_guard.h"
#include "support/mesh_render.h"
#include "support/tool_options.h"

#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

namespace {
/** -points and -views when they are not given (refused with -organized). */
constexpr int kNotGiven = std::numeric_limits<int>::min();

void
printHelp (const char* name)
{
  std::printf (
      "usage: %s sphere|torus|box|box_wall output.pcd [options]\n"
      "  -points N       about N points in all (default 200000)\n"
      "  -views V        views around the shape, 1 to 64 (default 6: +-x, +-y, +-z)\n"
      "  -organized WxH  instead, one frame of a range camera of W x H pixels (16 to "
      "8192\n"
      "                  each): an organized cloud, NaN where a ray misses, the "
      "camera's\n"
      "                  pose as VIEWPOINT; box_wall's camera is at the origin looking "
      "along\n"
      "                  +z, the others' one diagonal out along +x, looking at the "
      "shape\n"
      "  -fov D          -organized's horizontal field of view in degrees, 10 to 170\n"
      "                  (default 90)\n"
      "  -noise S        range noise sigma in the shape's units, under 0.5 (default "
      "0;\n"
      "                  sphere radius 1, torus radii 1 and 0.35, box half side 1,\n"
      "                  box_wall in metres: a 0.4 m cube 1 m before a 3 x 3 m wall 2 "
      "m\n"
      "                  from its camera)\n"
      "  -seed S         noise seed, 0 to 4294967295 (default 1)\n"
      "  -h, --help      this help\n",
      name);
}

/** The shape of \a name; null (with the error line printed) for an unknown name. */
fan_mesh_tools::Shape::ConstPtr
shapeNamed (const std::string& name)
{
  if (name == "sphere")
    return (fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0));
  if (name == "torus")
    return (fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35));
  if (name == "box")
    return (fan_mesh_tools::makeBox (Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d::Constant (1.0)));
  if (name == "box_wall")
    return (fan_mesh_tools::makeBoxBeforeWall());
  std::fprintf (stderr,
                "error: unknown shape '%s' (use sphere, torus, box or box_wall)\n",
                name.c_str());
  return (nullptr);
}

/** The camera of -organized: box_wall's own, else one diagonal of the shape's bounding
 * box out along +x from its centre, looking at it, z up. */
fan_mesh_tools::RangeCamera
organizedCamera (const std::string& name,
                 const fan_mesh_tools::Shape& shape,
                 int width,
                 int height)
{
  fan_mesh_tools::RangeCamera camera =
      fan_mesh_tools::boxBeforeWallCamera (width, height);
  if (name != "box_wall") {
    const fan_mesh_tools::ScanView view =
        fan_mesh_tools::viewsAround (shape, 1, 1.0)[0];
    camera.position = view.position;
    camera.look_at = view.target;
    camera.up = Eigen::Vector3d::UnitZ();
  }
  return (camera);
}

int
run (int argc, char** argv)
{
  int points = kNotGiven, views = kNotGiven;
  std::uint32_t seed = 1;
  double noise = 0.0, fov = 90.0;
  std::string organized;
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.positionals (2, 2, "need a shape and an output .pcd file")
      .number ("-points", points)
      .number ("-views", views)
      .text ("-organized", organized)
      .number ("-fov", fov)
      .number ("-noise", noise)
      .number ("-seed", seed);
  if (const std::optional<int> exit_code = line.read())
    return (*exit_code);
  const std::string shape_name = argv[1], output = argv[2];
  int width = 0, height = 0;
  if (!organized.empty() &&
      !fan_mesh_tools::parseImageSize (organized, width, height)) {
    std::fprintf (stderr,
                  "error: -organized must be WxH with 16 to 8192 pixels each, not "
                  "'%s'\n",
                  organized.c_str());
    return (1);
  }
  if (!organized.empty() && (points != kNotGiven || views != kNotGiven)) {
    std::fprintf (stderr,
                  "error: -organized makes one frame of W x H pixels: -points and "
                  "-views do not apply\n");
    return (1);
  }
  points = points == kNotGiven ? 200000 : points;
  views = views == kNotGiven ? 6 : views;
  if (points < 100 || points > 100000000 || views < 1 || views > 64 ||
      !(noise >= 0.0 && noise < 0.5)) {
    std::fprintf (stderr,
                  "error: -points must be 100 to 100000000, -views 1 to 64, -noise 0 "
                  "to under 0.5\n");
    return (1);
  }
  if (!(fov >= 10.0 && fov <= 170.0)) {
    std::fprintf (stderr,
                  "error: -fov must be 10 to 170 degrees, not %s\n",
                  fan_mesh_tools::numberText (fov).c_str());
    return (1);
  }
  const fan_mesh_tools::Shape::ConstPtr shape = shapeNamed (shape_name);
  if (!shape)
    return (1);
  if (fan_mesh_tools::extensionOf (output) != "pcd") {
    std::fprintf (stderr, "error: the output must be a .pcd file\n");
    return (1);
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (organized.empty())
    cloud = fan_mesh_tools::scanToSize (*shape,
                                        fan_mesh_tools::viewsAround (*shape, views),
                                        static_cast<std::size_t> (points),
                                        noise,
                                        seed);
  else {
    fan_mesh_tools::RangeCamera camera =
        organizedCamera (shape_name, *shape, width, height);
    camera.horizontal_fov_deg = fov;
    camera.range_noise_sigma = noise;
    camera.seed = seed;
    cloud = fan_mesh_tools::scanRangeImage (*shape, camera);
  }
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
  if (organized.empty())
    pcl::console::print_info ("wrote %s: %zu points of a %s scanned from %d views\n",
                              output.c_str(),
                              cloud.size(),
                              shape_name.c_str(),
                              views);
  else {
    std::size_t hits = 0;
    for (const pcl::PointXYZ& p : cloud)
      hits += pcl::isFinite (p) ? 1 : 0;
    pcl::console::print_info (
        "wrote %s: a %ux%u organized frame of %s, %zu pixels hit, the others NaN\n",
        output.c_str(),
        cloud.width,
        cloud.height,
        shape_name.c_str(),
        hits);
  }
  return (0);
}
} // namespace

int
main (int argc, char** argv)
{
  return (fan_mesh_tools::guardedMain (argc, argv, run));
}
