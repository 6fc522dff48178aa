/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh_tiles: Fan-Meshes of a cloud larger than memory, by pieces on disk (§6).
 */

#include "io/mesh_io.h"
#include "support/option_list.h"
#include "out_of_core/out_of_core_mesher.h"

#include <pcl/console/time.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <csignal>
#include <cstdio>
#include <string>

namespace
{
  void
  printHelp (const char* name)
  {
    std::printf ("usage: %s input.{pcd,ply} output.ply -memory_mb M [options]\n"
                 "  Streams a binary PCD or binary little-endian PLY cloud into pieces on disk (a tile grid,\n"
                 "  each tile with a halo), meshes them (two at a time) with Fan-Meshes and streams the mesh out.\n"
                 "  -memory_mb M   memory for the data, in MB (default 512; the program itself needs ~%s more)\n"
                 "  -k K           neighbours of a fan, 3 to 64 (default 8)\n"
                 "  -halo_scale S  halo in K-th neighbour distances (default 16)\n"
                 "  -tile T        tile side (default: the largest whose pieces fit the budget)\n"
                 "  -halo H        halo width (default: from -halo_scale)\n"
                 "  -threads N     threads of the two pieces meshed side by side, each in half the budget\n"
                 "                 (default 0: all cores); the file is the same for any N\n"
                 "  -q             print nothing but errors\n", name, "30 MB");
  }
} // namespace

namespace
{
  int
  run (int argc, char** argv)
  {
  if (pcl::console::find_switch (argc, argv, "-h") || pcl::console::find_switch (argc, argv, "--help"))
  {
    printHelp (argv[0]);
    return (0);
  }
  if (argc < 3 || argv[1][0] == '-' || argv[2][0] == '-')
  {
    std::fprintf (stderr, "error: need an input cloud and an output mesh (see -h)\n");
    return (1);
  }
  if (!fan_mesh_tools::checkOptions (argc, argv, 3, {"-memory_mb", "-k", "-halo_scale", "-tile", "-halo", "-threads"}, {"-q"}))
    return (1);
  // Ctrl-C or a kill: the run stops at its next block or piece and removes its temporary files.
  struct sigaction stop {};
  stop.sa_handler = [] (int) { fan_mesh_tools::stopOutOfCore (); };
  sigemptyset (&stop.sa_mask);
  for (const int signal : {SIGINT, SIGTERM, SIGHUP})
    sigaction (signal, &stop, nullptr);
  fan_mesh_tools::OutOfCoreSettings settings;
  settings.input = argv[1];
  settings.output = argv[2];
  using fan_mesh_tools::parseNumber;
  if (!parseNumber (argc, argv, "-memory_mb", settings.memory_mb) || !parseNumber (argc, argv, "-k", settings.k) ||
      !parseNumber (argc, argv, "-halo_scale", settings.halo_scale) || !parseNumber (argc, argv, "-tile", settings.tile_size) ||
      !parseNumber (argc, argv, "-halo", settings.halo) || !parseNumber (argc, argv, "-threads", settings.threads))
    return (1);
  const bool quiet = pcl::console::find_switch (argc, argv, "-q");
  if (fan_mesh_tools::extensionOf (settings.output) != "ply")
  {
    std::fprintf (stderr, "error: the output must be a .ply file\n");
    return (1);
  }
  if (!quiet)
    pcl::console::print_highlight ("Meshing %s by pieces within %g MB ", settings.input.c_str (), settings.memory_mb);
  pcl::console::TicToc timer;
  timer.tic ();
  fan_mesh_tools::OutOfCoreReport report;
  std::string error;
  if (!fan_mesh_tools::meshOutOfCore (settings, report, error))
  {
    if (!quiet)
      std::printf ("\n");
    std::fprintf (stderr, "error: %s\n", error.c_str ());
    return (1);
  }
  if (!quiet)
  {
    pcl::console::print_info ("[done, %.0f ms : %zu polygons]\n", timer.toc (), report.triangles - report.seam_duplicates_removed);
    std::printf ("points %zu, pieces %zu, largest piece %zu points, seam duplicates removed %zu\n"
                 "layout: tile %.17g halo %.17g\n"
                 "stages: scan %.2f s, distribute %.2f s, mesh %.2f s, write %.2f s\n", report.points, report.pieces,
                 report.max_piece_points, report.seam_duplicates_removed, report.tile_size, report.halo,
                 report.scan_seconds, report.distribute_seconds, report.mesh_seconds, report.write_seconds);
  }
  return (0);
  }
} // namespace

int
main (int argc, char** argv)
{
  return (fan_mesh_tools::guardedMain (argc, argv, run));
}
