/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh: mesh a point cloud file with FanMeshReconstruction, in the manner of pcl_gp3_surface.
 */

#include "mesh_io.h"

#include <pcl/surface/fan_mesh.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/sorted_axis.h>
#include <pcl/common/time.h>
#include <pcl/console/time.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <type_traits>
#include <cstdio>
#include <iostream>
#include <string>

using namespace pcl::console;

namespace
{
  using Reconstruction = pcl::FanMeshReconstruction<pcl::PointXYZ>;

  /** Prints the stages as pcl_gp3_surface does, unless quiet (PCL's print_highlight and print_value
    * ignore the verbosity level). */
  class Stages
  {
    public:
      explicit Stages (bool quiet) : quiet_ (quiet) {}

      void
      begin (const std::string& what)
      {
        if (!quiet_)
          print_highlight ("%s ", what.c_str ());
        tt_.tic ();
      }

      void
      end (const std::string& result = "")
      {
        if (quiet_)
          return;
        print_info ("[done, ");
        print_value ("%g", tt_.toc ());
        print_info (" ms%s%s]\n", result.empty () ? "" : " : ", result.c_str ());
      }

    private:
      bool quiet_;
      pcl::console::TicToc tt_;
  };

  void
  printHelp (const char* name)
  {
    const Reconstruction d;
    print_error ("Syntax is: %s input.{pcd,ply,obj,xyz} output.{ply,vtk,obj,stl} <options>\n", name);
    std::printf (
        "  where options are:\n"
        "    -k K                 neighbours per fan, 3 to 64 (default %d)\n"
        "    -min_angle DEG       vertex angle below which a neighbour is dropped (default %.0f)\n"
        "    -max_angle DEG       vertex angle above which a neighbour is inserted, else left open (default %.0f)\n"
        "    -insertion_limit N   nearest neighbours searched for an insertion, K to 1024 (default %d)\n"
        "    -max_elevation DEG   steepest angle to the fan plane of an inserted neighbour (default %.0f)\n"
        "    -center_use_limit N  edges after which a point is no longer a centre, 0 = K-2 (default %d)\n"
        "    -center_rule R       closed-umbrella | edge-count (the paper's) (default closed-umbrella)\n"
        "    -umbrella_closure T  turns of corner angles that close an umbrella, 0.5 to 4 (default %.2g)\n"
        "    -insertion_rule R    empty-circle | regular-split (the paper's) (default empty-circle)\n"
        "    -search S            flann | sorted-axis | sorted-axis-paper (default flann)\n"
        "    -no_sharp_edge       do not retry fans on the largest-eigenvalue plane\n"
        "    -no_tsr              keep duplicate triangles (no Triangle Selection Record)\n"
        "    -skip_overlaps       also skip triangles overlapping across their first edge\n"
        "    -ascii               write PLY/VTK as text (default binary)\n"
        "    -q                   print errors only\n"
        "    -h, --help           this help\n",
        d.getK (), d.getMinimumAngle () * 180.0 / M_PI, d.getMaximumAngle () * 180.0 / M_PI, d.getInsertionLimit (),
        d.getMaximumInsertionElevation () * 180.0 / M_PI, d.getCenterUseLimit (), d.getUmbrellaClosure ());
  }

  /** Reads the value after option \a name into \a value when the option is given; false (with a
    * message) when it is given without a whole number or finite real after it. */
  template <typename T> bool
  parseNumber (int argc, char** argv, const char* name, T& value)
  {
    for (int i = 1; i < argc; ++i)
    {
      if (std::string (argv[i]) != name)
        continue;
      char* end = nullptr;
      const char* text = i + 1 < argc ? argv[i + 1] : "";
      errno = 0;
      const double parsed = std::is_integral<T>::value ? static_cast<double> (std::strtol (text, &end, 10)) : std::strtod (text, &end);
      if (end == text || *end != '\0' || errno != 0 || !std::isfinite (parsed))
      {
        print_error ("error: %s needs a %s, not '%s'\n", name, std::is_integral<T>::value ? "whole number" : "number", text);
        return (false);
      }
      value = static_cast<T> (parsed);
    }
    return (true);
  }

  /** Parses the options into \a r; false (with a message) on a malformed or unknown value. */
  bool
  configure (int argc, char** argv, Reconstruction& r, std::string& search)
  {
    int k = r.getK (), limit = r.getInsertionLimit (), use = r.getCenterUseLimit ();
    double min_angle = r.getMinimumAngle () * 180.0 / M_PI, max_angle = r.getMaximumAngle () * 180.0 / M_PI;
    double elevation = r.getMaximumInsertionElevation () * 180.0 / M_PI;
    double closure = r.getUmbrellaClosure ();
    std::string center_rule = "closed-umbrella", insertion_rule = "empty-circle";
    if (!parseNumber (argc, argv, "-umbrella_closure", closure) || !parseNumber (argc, argv, "-k", k) ||
        !parseNumber (argc, argv, "-insertion_limit", limit) || !parseNumber (argc, argv, "-center_use_limit", use) ||
        !parseNumber (argc, argv, "-min_angle", min_angle) || !parseNumber (argc, argv, "-max_angle", max_angle) ||
        !parseNumber (argc, argv, "-max_elevation", elevation))
      return (false);
    r.setUmbrellaClosure (closure);
    parse_argument (argc, argv, "-center_rule", center_rule);
    parse_argument (argc, argv, "-insertion_rule", insertion_rule);
    parse_argument (argc, argv, "-search", search);
    r.setK (k);
    r.setInsertionLimit (limit);
    r.setCenterUseLimit (use);
    r.setMinimumAngle (min_angle * M_PI / 180.0);
    r.setMaximumAngle (max_angle * M_PI / 180.0);
    r.setMaximumInsertionElevation (elevation * M_PI / 180.0);
    r.setSharpEdgeRebuild (!find_switch (argc, argv, "-no_sharp_edge"));
    r.setUseTriangleSelectionRecord (!find_switch (argc, argv, "-no_tsr"));
    r.setSkipOverlaps (find_switch (argc, argv, "-skip_overlaps"));
    if (center_rule == "closed-umbrella" || center_rule == "edge-count")
      r.setCenterRule (center_rule == "edge-count" ? Reconstruction::CenterRule::edge_count : Reconstruction::CenterRule::closed_umbrella);
    else
    {
      print_error ("error: -center_rule must be closed-umbrella or edge-count, not '%s'\n", center_rule.c_str ());
      return (false);
    }
    if (insertion_rule == "empty-circle" || insertion_rule == "regular-split")
      r.setInsertionRule (insertion_rule == "regular-split" ? pcl::fan_mesh::InsertionRule::regular_split
                                                            : pcl::fan_mesh::InsertionRule::empty_circle);
    else
    {
      print_error ("error: -insertion_rule must be empty-circle or regular-split, not '%s'\n", insertion_rule.c_str ());
      return (false);
    }
    if (search != "flann" && search != "sorted-axis" && search != "sorted-axis-paper")
    {
      print_error ("error: -search must be flann, sorted-axis or sorted-axis-paper, not '%s'\n", search.c_str ());
      return (false);
    }
    if (k < 3 || k > 64 || limit < k || limit > 1024 || use < 0 || use > 1024 || !(min_angle >= 0.0) ||
        !(min_angle < max_angle) || !(max_angle <= 180.0) || !(elevation >= 0.0 && elevation <= 90.0) ||
        !(closure >= 0.5 && closure <= 4.0))
    {
      print_error ("error: out of range: need 3 <= k <= 64, k <= insertion_limit <= 1024, 0 <= center_use_limit <= 1024, "
                   "0 <= min_angle < max_angle <= 180, 0 <= max_elevation <= 90, 0.5 <= umbrella_closure <= 4\n");
      return (false);
    }
    return (true);
  }
} // namespace

int
main (int argc, char** argv)
{
  if (find_switch (argc, argv, "-h") || find_switch (argc, argv, "--help"))
  {
    printHelp (argv[0]);
    return (EXIT_SUCCESS);
  }
  if (argc < 3 || argv[1][0] == '-' || argv[2][0] == '-')
  {
    printHelp (argv[0]);
    return (EXIT_FAILURE);
  }
  const std::string input = argv[1], output = argv[2];
  if (find_switch (argc, argv, "-q"))
    setVerbosityLevel (L_ERROR);  // PCL's own warnings (e.g. the PLY reader's) too

  Reconstruction fan_mesh;
  std::string search = "flann";
  if (!configure (argc, argv, fan_mesh, search))
    return (EXIT_FAILURE);
  const std::string out_ext = fan_mesh_tools::extensionOf (output);
  if (out_ext != "ply" && out_ext != "vtk" && out_ext != "obj" && out_ext != "stl")
  {
    print_error ("error: unsupported output extension '.%s' (use .ply, .vtk, .obj or .stl)\n", out_ext.c_str ());
    return (EXIT_FAILURE);
  }

  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  std::string error;
  const bool quiet = find_switch (argc, argv, "-q");
  Stages stages (quiet);
  stages.begin ("Loading " + input);
  if (!fan_mesh_tools::loadCloud (input, *cloud, error))
  {
    print_error ("%serror: %s\n", quiet ? "" : "\n", error.c_str ());
    return (EXIT_FAILURE);
  }
  stages.end (std::to_string (cloud->size ()) + " points");
  if (cloud->empty ())
  {
    print_error ("error: '%s' holds no point\n", input.c_str ());
    return (EXIT_FAILURE);
  }

  if (search == "flann")
    fan_mesh.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (new pcl::search::KdTree<pcl::PointXYZ> (false)));
  else
  {
    pcl::search::SortedAxis<pcl::PointXYZ>::Ptr sorted_axis (new pcl::search::SortedAxis<pcl::PointXYZ> (false));
    if (search == "sorted-axis-paper")
      sorted_axis->setMode (pcl::search::SortedAxis<pcl::PointXYZ>::Mode::paper);
    fan_mesh.setSearchMethod (sorted_axis);
  }
  fan_mesh.setInputCloud (cloud);
  pcl::PolygonMesh mesh;
  stages.begin ("Meshing with FanMeshReconstruction (K = " + std::to_string (fan_mesh.getK ()) + ", search " + search + ")");
  fan_mesh.reconstruct (mesh);
  stages.end (std::to_string (mesh.polygons.size ()) + " polygons");
  if (mesh.polygons.empty ())
  {
    print_error ("error: no triangle could be built from '%s' (too few, collinear or non-finite points)\n", input.c_str ());
    return (EXIT_FAILURE);
  }
  if (!quiet)
    std::cout << fan_mesh.getStatistics ();

  stages.begin ("Saving " + output);
  if (!fan_mesh_tools::saveMesh (output, mesh, find_switch (argc, argv, "-ascii"), error))
  {
    print_error ("%serror: %s\n", quiet ? "" : "\n", error.c_str ());
    return (EXIT_FAILURE);
  }
  stages.end ();
  return (EXIT_SUCCESS);
}
