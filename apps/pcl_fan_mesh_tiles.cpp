/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh_tiles: Fan-Meshes of a cloud larger than memory, by pieces on disk (§6).
 */

#include <pcl/console/print.h>
#include <pcl/console/time.h>
#include <pcl/surface/fan_mesh_parameters.h>

#include "io/mesh_io.h"
#include "io/printable_text.h"
#include "out_of_core/out_of_core_mesher.h"
#include "support/main_guard.h"
#include "support/tool_options.h"

#include <cstdio>
#include <optional>
#include <string>

namespace {
void
printHelp (const char* name)
{
  const fan_mesh_tools::OutOfCoreSettings d;
  std::printf (
      "usage: %s input.{pcd,ply} output.ply -memory_mb M [options]\n"
      "  Streams a binary PCD or binary little-endian PLY cloud into pieces on disk (a "
      "tile grid,\n"
      "  each tile with a halo), meshes them (two at a time) with Fan-Meshes and "
      "streams the mesh out.\n"
      "  -memory_mb M   memory for the data, in MB (default %g; the program itself "
      "needs ~%s more)\n"
      "  -k K           neighbours of a fan, %s (default %d)\n"
      "  -halo_scale S  halo in K-th neighbour distances (default 8 for a manifold "
      "mesh, 16 for the fans)\n"
      "  -tile T        tile side (default: the largest whose pieces fit the budget)\n"
      "  -halo H        halo width (default: from -halo_scale)\n"
      "  -threads N     threads of the two pieces meshed side by side, each in half "
      "the budget\n"
      "                 (default 0: all cores); the file is the same for any N\n"
      "  -output O      manifold (default: a mesh across the pieces, oriented as "
      "pcl_fan_mesh's)\n"
      "                 or fans (the fans' triangles, the seams deduplicated)\n"
      "  -q             print nothing but errors\n"
      "  -h, --help     this help\n",
      name,
      d.memory_mb,
      "30 MB",
      fan_mesh_tools::rangeText (pcl::fan_mesh::k_range).c_str(),
      d.k);
}

int
run (int argc, char** argv)
{
  fan_mesh_tools::OutOfCoreSettings settings;
  bool quiet = false;
  std::string output = "manifold";
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.positionals (2, 2, "need an input cloud and an output mesh")
      .number ("-memory_mb", settings.memory_mb)
      .number ("-k", settings.k)
      .number ("-halo_scale", settings.halo_scale)
      .number ("-tile", settings.tile_size)
      .number ("-halo", settings.halo)
      .number ("-threads", settings.threads)
      .text ("-output", output)
      .flag ("-q", quiet);
  if (const std::optional<int> exit_code = line.read())
    return (*exit_code);
  if (!fan_mesh_tools::checkRange ("-k", settings.k, pcl::fan_mesh::k_range) ||
      !fan_mesh_tools::checkChoice ("-output", output, {"manifold", "fans"}))
    return (1);
  settings.manifold = output == "manifold";
  settings.input = argv[1];
  settings.output = argv[2];
  // Ctrl-C or a kill: the run stops at its next block or piece and removes its
  // temporary files.
  fan_mesh_tools::onStopSignals ([] (int) { fan_mesh_tools::stopOutOfCore(); });
  if (fan_mesh_tools::extensionOf (settings.output) != "ply") {
    std::fprintf (stderr, "error: the output must be a .ply file\n");
    return (1);
  }
  if (!quiet)
    pcl::console::print_highlight ("Meshing %s by pieces within %g MB ",
                                   settings.input.c_str(),
                                   settings.memory_mb);
  pcl::console::TicToc timer;
  timer.tic();
  fan_mesh_tools::OutOfCoreReport report;
  std::string error;
  if (!fan_mesh_tools::meshOutOfCore (settings, report, error)) {
    if (!quiet)
      std::printf ("\n");
    std::fprintf (stderr, "error: %s\n", fan_mesh_tools::printableText (error).c_str());
    return (1);
  }
  if (!quiet) {
    pcl::console::print_info ("[done, %.0f ms : %zu polygons]\n",
                              timer.toc(),
                              report.triangles - report.seam_duplicates_removed);
    if (settings.manifold)
      std::printf ("manifold: %zu triangles given across seams, %zu parts, %zu turned, "
                   "%zu orientation conflicts\n",
                   report.given_triangles,
                   report.parts,
                   report.parts_turned,
                   report.orientation_conflicts);
    std::printf ("points %zu, pieces %zu, largest piece %zu points, seam duplicates "
                 "removed %zu\n"
                 "layout: tile %.17g halo %.17g%s\n"
                 "stages: scan %.2f s, distribute %.2f s, mesh %.2f s, write %.2f s\n",
                 report.points,
                 report.pieces,
                 report.max_piece_points,
                 report.seam_duplicates_removed,
                 report.tile_size,
                 report.halo,
                 report.own_origins ? ", each piece at its own tile's centre" : "",
                 report.scan_seconds,
                 report.distribute_seconds,
                 report.mesh_seconds,
                 report.write_seconds);
  }
  return (0);
}
} // namespace

int
main (int argc, char** argv)
{
  return (fan_mesh_tools::guardedMain (argc, argv, run));
}
