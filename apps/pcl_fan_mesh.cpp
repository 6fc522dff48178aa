/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh: mesh a point cloud file with FanMeshReconstruction, in the manner of pcl_gp3_surface.
 * Every field of the input (colour, intensity, normals ...) is kept in the output mesh's cloud.
 */

#include "io/mesh_io.h"
#include "support/mesh_render.h"
#include "support/option_list.h"
#include "support/progress_display.h"

#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/laplacian_smoothing.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/sorted_axis.h>
#include <pcl/search/uniform_grid.h>
#include <pcl/common/time.h>
#include <pcl/console/time.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/common/point_tests.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <cmath>
#include <cstdlib>
#include <type_traits>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

using namespace pcl::console;

namespace
{
  using Reconstruction = pcl::FanMeshReconstruction<pcl::PointXYZ>;
  using Smoothing = pcl::LaplacianSmoothing<pcl::PointXYZ>;

  /** Prints the stages as pcl_gp3_surface does, unless quiet (PCL's print_highlight and print_value
    * ignore the verbosity level). With a progress bar, a stage's line is printed whole when it ends,
    * so that the bar never shares a terminal line with it. */
  class Stages
  {
    public:
      explicit Stages (bool quiet) : quiet_ (quiet) {}

      void
      showProgress (fan_mesh_tools::ProgressDisplay* progress) { progress_ = progress; }

      void
      begin (const std::string& what, std::size_t stage)
      {
        what_ = what;
        if (!quiet_ && !bar ())
          print_highlight ("%s ", what.c_str ());
        if (bar ())
          progress_->beginStage (stage);
        tt_.tic ();
      }

      void
      end (const std::string& result = "")
      {
        if (quiet_)
          return;
        const double ms = tt_.toc ();
        if (bar ())
        {
          progress_->clear ();
          print_highlight ("%s ", what_.c_str ());
        }
        print_info ("[done, ");
        print_value ("%g", ms);
        print_info (" ms%s%s]\n", result.empty () ? "" : " : ", result.c_str ());
      }

      /** Prints "error: ..." on its own line: after a stage's unfinished line, or over the bar. */
      void
      fail (const std::string& message)
      {
        if (bar ())
          progress_->clear ();
        if (!quiet_ && !bar ())
          std::printf ("\n");  // ends the stage's line, so that stderr holds the error line alone
        std::fflush (stdout);
        print_error ("error: %s\n", message.c_str ());
      }

    private:
      bool
      bar () const { return (progress_ && progress_->enabled ()); }

      bool quiet_;
      std::string what_;
      fan_mesh_tools::ProgressDisplay* progress_ = nullptr;
      pcl::console::TicToc tt_;
  };

  /** The progress bar's stages; within the mesh stage the bar follows FanMeshReconstruction's progress. */
  enum Stage : std::size_t { load_stage, smooth_stage, mesh_stage, write_stage, render_stage };

  void
  printHelp (const char* name)
  {
    const Reconstruction d;
    const Smoothing ds;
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
        "    -search S            uniform-grid | flann | sorted-axis | sorted-axis-paper (default uniform-grid)\n"
        "    -no_sharp_edge       do not retry fans on the largest-eigenvalue plane (default off)\n"
        "    -no_tsr              keep duplicate triangles (no Triangle Selection Record) (default off)\n"
        "    -skip_overlaps       also skip triangles overlapping across their first edge (default off)\n"
        "    -smooth N            smooth the points first with N iterations (paper §4.1), 0 = off (default 0)\n"
        "    -smooth_k K          neighbours of a point in smoothing, 2 to 256 (default %d)\n"
        "    -smooth_scheme S     taubin | laplacian (the paper's; shrinks) (default taubin)\n"
        "    -smooth_weights W    uniform | geometric (distance and normal aware: keeps sharp edges) (default uniform)\n"
        "    -smooth_lambda L     step factor lambda, (0, 1] (default %.4g)\n"
        "    -smooth_mu M         Taubin's mu, [-1, -lambda) (default %.4g)\n"
        "    -smooth_normal_sigma DEG  geometric weights: normal deviation sigma (default %.0f)\n"
        "    -threads N           threads of smoothing and meshing, 0 = all cores; the mesh is the same for any N\n"
        "                         (default 0)\n"
        "    -batch_points N|auto points per batch of the walk (batches are meshed in parallel), 0 = one batch;\n"
        "                         auto: %zu, but clouds under 16 such batches get up to 16 batches of at\n"
        "                         least 4096 points (default auto)\n"
        "    -ascii               write PLY/VTK as text (default binary)\n"
        "    -png FILE.png        also render the mesh off screen into FILE.png (needs an X display,\n"
        "                         e.g. xvfb-run -a; default none)\n"
        "    -png_size WxH        size of the -png image in pixels (default 1280x960)\n"
        "    -view                show the mesh in PCLVisualizer when done (default off)\n"
        "    -q                   print errors only, no progress bar (default: stage lines on stdout and,\n"
        "                         for clouds over 200000 points, a progress bar on stderr when it is a terminal)\n"
        "    -h, --help           this help\n",
        d.getK (), d.getMinimumAngle () * 180.0 / M_PI, d.getMaximumAngle () * 180.0 / M_PI, d.getInsertionLimit (),
        d.getMaximumInsertionElevation () * 180.0 / M_PI, d.getCenterUseLimit (), d.getUmbrellaClosure (),
        ds.getKSearch (), ds.getLambda (), ds.getMu (), ds.getNormalSigma () * 180.0 / M_PI, Reconstruction::largest_batch);
  }

  /** Parses the options into \a r; false (with a message) on a malformed or unknown value. */
  bool
  configure (int argc, char** argv, Reconstruction& r, std::string& search)
  {
    int k = r.getK (), limit = r.getInsertionLimit (), use = r.getCenterUseLimit (), threads = 0;
    std::string batch_text;
    parse_argument (argc, argv, "-batch_points", batch_text);
    const bool automatic_batches = batch_text.empty () || batch_text == "auto";
    long long batch_points = 0;
    double min_angle = r.getMinimumAngle () * 180.0 / M_PI, max_angle = r.getMaximumAngle () * 180.0 / M_PI;
    double elevation = r.getMaximumInsertionElevation () * 180.0 / M_PI;
    double closure = r.getUmbrellaClosure ();
    std::string center_rule = "closed-umbrella", insertion_rule = "empty-circle";
    if (!fan_mesh_tools::parseNumber (argc, argv, "-umbrella_closure", closure) || !fan_mesh_tools::parseNumber (argc, argv, "-k", k) ||
        !fan_mesh_tools::parseNumber (argc, argv, "-insertion_limit", limit) || !fan_mesh_tools::parseNumber (argc, argv, "-center_use_limit", use) ||
        !fan_mesh_tools::parseNumber (argc, argv, "-min_angle", min_angle) || !fan_mesh_tools::parseNumber (argc, argv, "-max_angle", max_angle) ||
        !fan_mesh_tools::parseNumber (argc, argv, "-max_elevation", elevation) || !fan_mesh_tools::parseNumber (argc, argv, "-threads", threads) ||
        (!automatic_batches && !fan_mesh_tools::parseNumber (argc, argv, "-batch_points", batch_points)))
      return (false);
    if (threads < 0 || threads > 1024 || batch_points < 0)
    {
      print_error ("error: out of range: need 0 <= threads <= 1024 and batch_points >= 0\n");
      return (false);
    }
    r.setNumberOfThreads (static_cast<unsigned int> (threads));
    r.setPointsPerBatch (automatic_batches ? Reconstruction::automatic_batches : static_cast<std::size_t> (batch_points));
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
    if (search != "flann" && search != "uniform-grid" && search != "sorted-axis" && search != "sorted-axis-paper")
    {
      print_error ("error: -search must be uniform-grid, flann, sorted-axis or sorted-axis-paper, not '%s'\n", search.c_str ());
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

  /** Parses the -smooth* options into \a smoothing; \a iterations is 0 when smoothing is off. False
    * (with a message) on a malformed or out-of-range value. */
  bool
  configureSmoothing (int argc, char** argv, Smoothing& smoothing, int& iterations)
  {
    int k = smoothing.getKSearch ();
    double lambda = smoothing.getLambda (), mu = smoothing.getMu (), normal_sigma = smoothing.getNormalSigma () * 180.0 / M_PI;
    std::string scheme = "taubin", weights = "uniform";
    iterations = 0;
    if (!fan_mesh_tools::parseNumber (argc, argv, "-smooth", iterations) || !fan_mesh_tools::parseNumber (argc, argv, "-smooth_k", k) ||
        !fan_mesh_tools::parseNumber (argc, argv, "-smooth_lambda", lambda) || !fan_mesh_tools::parseNumber (argc, argv, "-smooth_mu", mu) ||
        !fan_mesh_tools::parseNumber (argc, argv, "-smooth_normal_sigma", normal_sigma))
      return (false);
    parse_argument (argc, argv, "-smooth_scheme", scheme);
    parse_argument (argc, argv, "-smooth_weights", weights);
    if (scheme != "taubin" && scheme != "laplacian")
    {
      print_error ("error: -smooth_scheme must be taubin or laplacian, not '%s'\n", scheme.c_str ());
      return (false);
    }
    if (weights != "uniform" && weights != "geometric")
    {
      print_error ("error: -smooth_weights must be uniform or geometric, not '%s'\n", weights.c_str ());
      return (false);
    }
    if (iterations < 0 || iterations > 10000 || k < 2 || k > 256 || !(lambda > 0.0 && lambda <= 1.0) ||
        (scheme == "taubin" && !(mu >= -1.0 && mu < -lambda)) || !(normal_sigma * M_PI / 180.0 >= 0.01 && normal_sigma <= 180.0))
    {
      print_error ("error: out of range: need 0 <= smooth <= 10000, 2 <= smooth_k <= 256, 0 < smooth_lambda <= 1, "
                   "-1 <= smooth_mu < -smooth_lambda, 0.573 (0.01 rad) <= smooth_normal_sigma <= 180\n");
      return (false);
    }
    smoothing.setIterations (iterations);
    smoothing.setKSearch (k);
    smoothing.setLambda (lambda);
    smoothing.setMu (mu);
    smoothing.setNormalSigma (normal_sigma * M_PI / 180.0);
    smoothing.setScheme (scheme == "taubin" ? Smoothing::Scheme::taubin : Smoothing::Scheme::laplacian);
    smoothing.setWeighting (weights == "geometric" ? Smoothing::Weighting::geometric : Smoothing::Weighting::uniform);
    return (true);
  }

  /** What the tool writes and shows besides the mesh statistics. */
  struct Outputs
  {
    std::string mesh, png;
    int png_width = 1280, png_height = 960;
    bool ascii = false, view = false;
  };

  /** Parses and checks the output options; false (with a message) when one is bad or when -png or
    * -view is asked for without a display. */
  bool
  parseOutputs (int argc, char** argv, Outputs& out)
  {
    out.mesh = argv[2];
    out.ascii = find_switch (argc, argv, "-ascii");
    out.view = find_switch (argc, argv, "-view");
    const std::string ext = fan_mesh_tools::extensionOf (out.mesh);
    if (ext != "ply" && ext != "vtk" && ext != "obj" && ext != "stl")
    {
      print_error ("error: unsupported output extension '.%s' (use .ply, .vtk, .obj or .stl)\n", ext.c_str ());
      return (false);
    }
    std::string png_size = "1280x960", error;
    parse_argument (argc, argv, "-png", out.png);
    parse_argument (argc, argv, "-png_size", png_size);
    if (!fan_mesh_tools::parseImageSize (png_size, out.png_width, out.png_height))
    {
      print_error ("error: -png_size must be WxH with 16 to 8192 pixels each, not '%s'\n", png_size.c_str ());
      return (false);
    }
    if (find_argument (argc, argv, "-png") >= 0 && (out.png.empty () || fan_mesh_tools::extensionOf (out.png) != "png"))
    {
      print_error ("error: -png needs a file name ending in .png, not '%s'\n", out.png.c_str ());
      return (false);
    }
    if (!out.png.empty () && !fan_mesh_tools::checkWritableFolder (out.png, error))
    {
      print_error ("error: %s\n", error.c_str ());
      return (false);
    }
    if ((!out.png.empty () || out.view) && !fan_mesh_tools::displayAvailable (error))
    {
      print_error ("error: %s\n", error.c_str ());
      return (false);
    }
    return (true);
  }

  /** The neighbour search named by -search. */
  void
  useSearch (Reconstruction& fan_mesh, const std::string& search)
  {
    if (search == "flann")
    {
      fan_mesh.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (new pcl::search::KdTree<pcl::PointXYZ> (false)));
      return;
    }
    if (search == "uniform-grid")
    {
      fan_mesh.setSearchMethod (pcl::search::UniformGrid<pcl::PointXYZ>::Ptr (new pcl::search::UniformGrid<pcl::PointXYZ> (false)));
      return;
    }
    pcl::search::SortedAxis<pcl::PointXYZ>::Ptr sorted_axis (new pcl::search::SortedAxis<pcl::PointXYZ> (false));
    if (search == "sorted-axis-paper")
      sorted_axis->setMode (pcl::search::SortedAxis<pcl::PointXYZ>::Mode::paper);
    fan_mesh.setSearchMethod (sorted_axis);
  }

  /** Writes the mesh, then the picture; false (with a message) on failure. */
  bool
  writeOutputs (const Outputs& out, const pcl::PolygonMesh& mesh, Stages& stages)
  {
    std::string error;
    stages.begin ("Saving " + out.mesh, write_stage);
    if (!fan_mesh_tools::saveMesh (out.mesh, mesh, out.ascii, error))
    {
      stages.fail (error);
      return (false);
    }
    stages.end ();
    if (out.png.empty ())
      return (true);
    stages.begin ("Rendering " + out.png, render_stage);
    if (!fan_mesh_tools::renderToPng ({{&mesh, ""}}, out.png_width, out.png_height, out.png, error))
    {
      std::remove (out.mesh.c_str ());  // all or nothing: the mesh of a failed run does not stay
      stages.fail (error);
      return (false);
    }
    stages.end (std::to_string (out.png_width) + "x" + std::to_string (out.png_height));
    return (true);
  }
} // namespace

namespace
{
  int
  run (int argc, char** argv)
  {
  if (find_switch (argc, argv, "-h") || find_switch (argc, argv, "--help"))
  {
    printHelp (argv[0]);
    return (EXIT_SUCCESS);
  }
  if (argc < 3 || argv[1][0] == '-' || argv[2][0] == '-')
  {
    print_error ("error: need an input cloud and an output mesh (see -h)\n");
    return (EXIT_FAILURE);
  }
  if (!fan_mesh_tools::checkOptions (argc, argv, 3,
                                     {"-k", "-min_angle", "-max_angle", "-insertion_limit", "-max_elevation", "-center_use_limit",
                                      "-center_rule", "-umbrella_closure", "-insertion_rule", "-search", "-smooth", "-smooth_k",
                                      "-smooth_scheme", "-smooth_weights", "-smooth_lambda", "-smooth_mu", "-smooth_normal_sigma",
                                      "-threads", "-batch_points", "-png", "-png_size"},
                                     {"-no_sharp_edge", "-no_tsr", "-skip_overlaps", "-ascii", "-view", "-q"}))
    return (EXIT_FAILURE);
  const std::string input = argv[1];
  const bool quiet = find_switch (argc, argv, "-q");
  if (quiet)
    setVerbosityLevel (L_ERROR);  // PCL's own warnings (e.g. the PLY reader's) too
  Reconstruction fan_mesh;
  Smoothing smoothing;
  int smoothing_iterations = 0;
  std::string search = "uniform-grid", error;
  Outputs out;
  if (!configure (argc, argv, fan_mesh, search) || !configureSmoothing (argc, argv, smoothing, smoothing_iterations) ||
      !parseOutputs (argc, argv, out))
    return (EXIT_FAILURE);
  if (fan_mesh_tools::sameFile (input, out.mesh) || (!out.png.empty () && (fan_mesh_tools::sameFile (input, out.png) || out.png == out.mesh)))
  {
    print_error ("error: an output would overwrite '%s'\n", fan_mesh_tools::sameFile (input, out.mesh) || fan_mesh_tools::sameFile (input, out.png) ? input.c_str () : out.png.c_str ());
    return (EXIT_FAILURE);
  }
  smoothing.setNumberOfThreads (fan_mesh.getNumberOfThreads ());

  pcl::PCLPointCloud2 fields;  // every field of the input, kept in the mesh
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  Stages stages (quiet);
  stages.begin ("Loading " + input, load_stage);
  Eigen::Vector3d origin;  // double coordinates are meshed relative to it; the output keeps the file's
  if (!fan_mesh_tools::loadCloud (input, fields, *cloud, error, &origin))
  {
    stages.fail (error);
    return (EXIT_FAILURE);
  }
  stages.end (std::to_string (cloud->size ()) + " points");
  if (!fan_mesh_tools::checkMeshFields (out.mesh, fields, out.ascii, error))
  {
    print_error ("error: %s\n", error.c_str ());
    return (EXIT_FAILURE);
  }
  if (std::none_of (cloud->begin (), cloud->end (), [] (const pcl::PointXYZ& p) { return (pcl::isXYZFinite (p)); }))
  {
    print_error ("error: '%s' holds no finite point\n", input.c_str ());
    return (EXIT_FAILURE);
  }
  std::vector<std::string> stage_names = {"load", smoothing_iterations > 0 ? "smooth" : "smooth (off)",
                                          "mesh (search, fans, TSR)", "write"};
  if (!out.png.empty ())
    stage_names.push_back ("render");
  fan_mesh_tools::ProgressDisplay progress (fan_mesh_tools::ProgressDisplay::wanted (quiet, cloud->size ()), stage_names);
  stages.showProgress (&progress);

  if (smoothing_iterations > 0)
  {
    // The same as FanMeshReconstruction::setSmoothing, as a stage of its own for its timing.
    stages.begin ("Smoothing (K = " + std::to_string (smoothing.getKSearch ()) + ", " + std::to_string (smoothing_iterations) +
                  " iterations)", smooth_stage);
    pcl::PointCloud<pcl::PointXYZ>::Ptr smoothed (new pcl::PointCloud<pcl::PointXYZ>);
    smoothing.setInputCloud (cloud);
    smoothing.process (*smoothed);
    if (!fan_mesh_tools::movePositions (fields, *cloud, *smoothed))
    {
      stages.fail ("the smoothed positions do not fit the x, y, z fields of '" + input + "'");
      return (EXIT_FAILURE);
    }
    cloud = smoothed;
    stages.end ();
  }
  useSearch (fan_mesh, search);
  fan_mesh.setInputCloud (cloud);
  fan_mesh.setProgressCallback ([&progress] (float fraction) { progress.update (fraction); });
  pcl::PolygonMesh mesh;
  stages.begin ("Meshing with FanMeshReconstruction (K = " + std::to_string (fan_mesh.getK ()) + ", search " + search + ")",
                mesh_stage);
  fan_mesh.reconstruct (mesh);
  stages.end (std::to_string (mesh.polygons.size ()) + " polygons");
  if (mesh.polygons.empty ())
  {
    stages.fail ("no triangle could be built from '" + input + "' (too few, collinear or non-finite points)");
    return (EXIT_FAILURE);
  }
  // The triangles index the points of the input in its order, so the input's own fields (colour,
  // intensity, normals ..., non-finite points included) become the mesh's cloud.
  mesh.cloud = std::move (fields);
  if (!writeOutputs (out, mesh, stages))
    return (EXIT_FAILURE);
  progress.clear ();
  if (!quiet)
    std::cout << fan_mesh.getStatistics ();
  if (out.view && !fan_mesh_tools::viewMeshes ({{&mesh, out.mesh}}, error))
  {
    print_error ("error: %s\n", error.c_str ());
    return (EXIT_FAILURE);
  }
  return (EXIT_SUCCESS);
  }
} // namespace

int
main (int argc, char** argv)
{
  return (fan_mesh_tools::guardedMain (argc, argv, run));
}
