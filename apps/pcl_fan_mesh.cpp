/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh: mesh a point cloud file with FanMeshReconstruction, in the manner of
 * pcl_gp3_surface. Every field of the input (colour, intensity, normals ...) is kept in
 * the output mesh's cloud.
 */

#include <pcl/common/point_tests.h>
#include <pcl/common/time.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/sorted_axis.h>
#include <pcl/search/uniform_grid.h>
#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/fan_mesh_parameters.h>
#include <pcl/surface/laplacian_smoothing.h>

#include "io/mesh_io.h"
#include "support/main_guard.h"
#include "support/mesh_render.h"
#include "support/progress_display.h"
#include "support/tool_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

using namespace pcl::console;

namespace {
using Reconstruction = pcl::FanMeshReconstruction<pcl::PointXYZ>;
using Smoothing = pcl::LaplacianSmoothing<pcl::PointXYZ>;

/** Prints the stages as pcl_gp3_surface does, unless quiet (PCL's print_highlight and
 * print_value ignore the verbosity level). With a progress bar, a stage's line is
 * printed whole when it ends, so that the bar never shares a terminal line with it. */
class Stages {
public:
  explicit Stages (bool quiet) : quiet_ (quiet) {}

  void
  showProgress (fan_mesh_tools::ProgressDisplay* progress)
  {
    progress_ = progress;
  }

  void
  begin (const std::string& what, std::size_t stage)
  {
    what_ = what;
    if (!quiet_ && !bar())
      print_highlight ("%s ", what.c_str());
    if (bar())
      progress_->beginStage (stage);
    tt_.tic();
  }

  void
  end (const std::string& result = "")
  {
    if (quiet_)
      return;
    const double ms = tt_.toc();
    if (bar()) {
      progress_->clear();
      print_highlight ("%s ", what_.c_str());
    }
    print_info ("[done, ");
    print_value ("%g", ms);
    print_info (" ms%s%s]\n", result.empty() ? "" : " : ", result.c_str());
  }

  /** Prints "error: ..." on its own line: after a stage's unfinished line, or over the
   * bar. */
  void
  fail (const std::string& message)
  {
    if (bar())
      progress_->clear();
    if (!quiet_ && !bar())
      std::printf (
          "\n"); // ends the stage's line, so that stderr holds the error line alone
    std::fflush (stdout);
    print_error ("error: %s\n", message.c_str());
  }

private:
  bool
  bar () const
  {
    return (progress_ && progress_->enabled());
  }

  bool quiet_;
  std::string what_;
  fan_mesh_tools::ProgressDisplay* progress_ = nullptr;
  pcl::console::TicToc tt_;
};

/** The progress bar's stages; within the mesh stage the bar follows
 * FanMeshReconstruction's progress. */
enum Stage : std::size_t {
  load_stage,
  smooth_stage,
  mesh_stage,
  write_stage,
  render_stage
};

/** -threads: 0 (all cores) to 1024. */
constexpr pcl::fan_mesh::ParameterRange thread_range{0.0, 1024.0};

/** The options as given (angles in degrees); the defaults are the classes'. */
struct Options {
  Options()
  {
    const Reconstruction r;
    const Smoothing s;
    k = r.getK();
    insertion_limit = r.getInsertionLimit();
    center_use_limit = r.getCenterUseLimit();
    min_angle = r.getMinimumAngle() * 180.0 / M_PI;
    max_angle = r.getMaximumAngle() * 180.0 / M_PI;
    max_elevation = r.getMaximumInsertionElevation() * 180.0 / M_PI;
    umbrella_closure = r.getUmbrellaClosure();
    smooth_k = s.getKSearch();
    smooth_lambda = s.getLambda();
    smooth_mu = s.getMu();
    smooth_normal_sigma = s.getNormalSigma() * 180.0 / M_PI;
  }

  int k, insertion_limit, center_use_limit, threads = 0, smooth = 0, smooth_k;
  std::size_t batch_points = Reconstruction::automatic_batches;
  double min_angle, max_angle, max_elevation, umbrella_closure, smooth_lambda,
      smooth_mu, smooth_normal_sigma;
  std::string center_rule = "closed-umbrella", insertion_rule = "empty-circle",
              search = "uniform-grid", smooth_scheme = "taubin",
              smooth_weights = "uniform", png, png_size = "1280x960";
  bool no_sharp_edge = false, no_tsr = false, skip_overlaps = false, ascii = false,
       view = false, quiet = false;
};

void
printHelp (const char* name)
{
  using fan_mesh_tools::rangeText;
  namespace ranges = pcl::fan_mesh;
  const Options d;
  std::printf (
      "Syntax is: %s input.{pcd,ply,obj,xyz} output.{ply,vtk,obj,stl} <options>\n"
      "  where options are:\n"
      "    -k K                 neighbours per fan, %s (default %d)\n"
      "    -min_angle DEG       vertex angle below which a neighbour is dropped, %s, "
      "below -max_angle (default %.0f)\n"
      "    -max_angle DEG       vertex angle above which a neighbour is inserted, else "
      "left open, %s (default %.0f)\n"
      "    -insertion_limit N   nearest neighbours searched for an insertion, K to %g "
      "(default %d)\n"
      "    -max_elevation DEG   steepest angle to the fan plane of an inserted "
      "neighbour, %s (default %.0f)\n"
      "    -center_use_limit N  edges after which a point is no longer a centre, %s, 0 "
      "= K-2 (default %d)\n"
      "    -center_rule R       closed-umbrella | edge-count (the paper's) (default "
      "closed-umbrella)\n"
      "    -umbrella_closure T  turns of corner angles that close an umbrella, %s "
      "(default %.2g)\n"
      "    -insertion_rule R    empty-circle | regular-split (the paper's) (default "
      "empty-circle)\n"
      "    -search S            uniform-grid | flann | sorted-axis | sorted-axis-paper "
      "(default uniform-grid)\n"
      "    -no_sharp_edge       do not retry fans on the largest-eigenvalue plane "
      "(default off)\n"
      "    -no_tsr              keep duplicate triangles (no Triangle Selection "
      "Record) (default off)\n"
      "    -skip_overlaps       also skip triangles overlapping across their first "
      "edge (default off)\n"
      "    -smooth N            smooth the points first with N iterations (paper "
      "§4.1), %s, 0 = off (default 0)\n"
      "    -smooth_k K          neighbours of a point in smoothing, %s (default %d)\n"
      "    -smooth_scheme S     taubin | laplacian (the paper's; shrinks) (default "
      "taubin)\n"
      "    -smooth_weights W    uniform | geometric (distance and normal aware: keeps "
      "sharp edges) (default uniform)\n"
      "    -smooth_lambda L     step factor lambda, %s (default %.4g)\n"
      "    -smooth_mu M         Taubin's mu, [%g, -lambda) (default %.4g)\n"
      "    -smooth_normal_sigma DEG  geometric weights: normal deviation sigma, %s "
      "(default %.0f)\n"
      "    -threads N           threads of smoothing and meshing, %s, 0 = all cores; "
      "the mesh is the same for\n"
      "                         any N (default 0)\n"
      "    -batch_points N|auto points per batch of the walk (batches are meshed in "
      "parallel), 0 = one batch;\n"
      "                         auto: %zu, but clouds under 16 such batches get up to "
      "16 batches of at\n"
      "                         least 4096 points (default auto)\n"
      "    -ascii               write PLY/VTK as text (default binary)\n"
      "    -png FILE.png        also render the mesh off screen into FILE.png (needs "
      "an X display,\n"
      "                         e.g. xvfb-run -a; default none)\n"
      "    -png_size WxH        size of the -png image in pixels (default 1280x960)\n"
      "    -view                show the mesh in PCLVisualizer when done (default "
      "off)\n"
      "    -q                   print errors only, no progress bar (default: stage "
      "lines on stdout and,\n"
      "                         for clouds over 200000 points, a progress bar on "
      "stderr when it is a terminal)\n"
      "    -h, --help           this help\n",
      name,
      rangeText (ranges::k_range).c_str(),
      d.k,
      rangeText (ranges::angle_range, true).c_str(),
      d.min_angle,
      rangeText (ranges::angle_range, true).c_str(),
      d.max_angle,
      ranges::insertionLimitRange (0).highest,
      d.insertion_limit,
      rangeText (ranges::max_elevation_range, true).c_str(),
      d.max_elevation,
      rangeText (ranges::center_use_limit_range).c_str(),
      d.center_use_limit,
      rangeText (ranges::umbrella_closure_range).c_str(),
      d.umbrella_closure,
      rangeText (ranges::smoothing_iterations_range).c_str(),
      rangeText (ranges::smoothing_k_range).c_str(),
      d.smooth_k,
      rangeText (ranges::lambda_range).c_str(),
      d.smooth_lambda,
      ranges::taubinMuRange (0.0).lowest,
      d.smooth_mu,
      rangeText (ranges::normal_sigma_range, true).c_str(),
      d.smooth_normal_sigma,
      rangeText (thread_range).c_str(),
      Reconstruction::largest_batch);
}

/** Reads the command line into \a o. \return nothing when the tool goes on, else its
 * exit code */
std::optional<int>
readOptions (int argc, char** argv, Options& o)
{
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.positionals (2, 2, "need an input cloud and an output mesh")
      .number ("-k", o.k)
      .number ("-min_angle", o.min_angle)
      .number ("-max_angle", o.max_angle)
      .number ("-insertion_limit", o.insertion_limit)
      .number ("-max_elevation", o.max_elevation)
      .number ("-center_use_limit", o.center_use_limit)
      .text ("-center_rule", o.center_rule)
      .number ("-umbrella_closure", o.umbrella_closure)
      .text ("-insertion_rule", o.insertion_rule)
      .text ("-search", o.search)
      .flag ("-no_sharp_edge", o.no_sharp_edge)
      .flag ("-no_tsr", o.no_tsr)
      .flag ("-skip_overlaps", o.skip_overlaps)
      .number ("-smooth", o.smooth)
      .number ("-smooth_k", o.smooth_k)
      .text ("-smooth_scheme", o.smooth_scheme)
      .text ("-smooth_weights", o.smooth_weights)
      .number ("-smooth_lambda", o.smooth_lambda)
      .number ("-smooth_mu", o.smooth_mu)
      .number ("-smooth_normal_sigma", o.smooth_normal_sigma)
      .number ("-threads", o.threads)
      .numberOr (
          "-batch_points", o.batch_points, "auto", Reconstruction::automatic_batches)
      .flag ("-ascii", o.ascii)
      .text ("-png", o.png)
      .text ("-png_size", o.png_size)
      .flag ("-view", o.view)
      .flag ("-q", o.quiet);
  return (line.read());
}

/** Whether \a name is one of \a choices; else false with the error line "-option must
 * be a, b or c, not 'name'". */
bool
isOneOf (const std::string& option,
         const std::string& name,
         const std::vector<std::string>& choices)
{
  if (std::find (choices.begin(), choices.end(), name) != choices.end())
    return (true);
  std::string listed;
  for (std::size_t i = 0; i < choices.size(); ++i)
    listed += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  print_error (
      "error: %s must be %s, not '%s'\n", option.c_str(), listed.c_str(), name.c_str());
  return (false);
}

/** Checks \a o's reconstruction options and sets them into \a r; false (with a message)
 * on a value out of range. */
bool
configure (const Options& o, Reconstruction& r)
{
  namespace ranges = pcl::fan_mesh;
  using fan_mesh_tools::checkRange;
  if (!checkRange ("-k", o.k, ranges::k_range) ||
      !checkRange (
          "-insertion_limit", o.insertion_limit, ranges::insertionLimitRange (o.k)) ||
      !checkRange (
          "-center_use_limit", o.center_use_limit, ranges::center_use_limit_range) ||
      !checkRange ("-min_angle", o.min_angle, ranges::angle_range, true) ||
      !checkRange ("-max_angle", o.max_angle, ranges::angle_range, true) ||
      !checkRange (
          "-max_elevation", o.max_elevation, ranges::max_elevation_range, true) ||
      !checkRange (
          "-umbrella_closure", o.umbrella_closure, ranges::umbrella_closure_range) ||
      !checkRange ("-threads", o.threads, thread_range))
    return (false);
  if (!(o.min_angle < o.max_angle)) {
    print_error ("error: -min_angle must be below -max_angle, not %g against %g\n",
                 o.min_angle,
                 o.max_angle);
    return (false);
  }
  if (!isOneOf ("-center_rule", o.center_rule, {"closed-umbrella", "edge-count"}) ||
      !isOneOf (
          "-insertion_rule", o.insertion_rule, {"empty-circle", "regular-split"}) ||
      !isOneOf ("-search",
                o.search,
                {"uniform-grid", "flann", "sorted-axis", "sorted-axis-paper"}))
    return (false);
  r.setNumberOfThreads (static_cast<unsigned int> (o.threads));
  r.setPointsPerBatch (o.batch_points);
  r.setUmbrellaClosure (o.umbrella_closure);
  r.setK (o.k);
  r.setInsertionLimit (o.insertion_limit);
  r.setCenterUseLimit (o.center_use_limit);
  r.setMinimumAngle (o.min_angle * M_PI / 180.0);
  r.setMaximumAngle (o.max_angle * M_PI / 180.0);
  r.setMaximumInsertionElevation (o.max_elevation * M_PI / 180.0);
  r.setSharpEdgeRebuild (!o.no_sharp_edge);
  r.setUseTriangleSelectionRecord (!o.no_tsr);
  r.setSkipOverlaps (o.skip_overlaps);
  r.setCenterRule (o.center_rule == "edge-count"
                       ? Reconstruction::CenterRule::edge_count
                       : Reconstruction::CenterRule::closed_umbrella);
  r.setInsertionRule (o.insertion_rule == "regular-split"
                          ? pcl::fan_mesh::InsertionRule::regular_split
                          : pcl::fan_mesh::InsertionRule::empty_circle);
  return (true);
}

/** Checks \a o's -smooth* options and sets them into \a smoothing; false (with a
 * message) on a value out of range. */
bool
configureSmoothing (const Options& o, Smoothing& smoothing)
{
  namespace ranges = pcl::fan_mesh;
  using fan_mesh_tools::checkRange;
  if (!isOneOf ("-smooth_scheme", o.smooth_scheme, {"taubin", "laplacian"}) ||
      !isOneOf ("-smooth_weights", o.smooth_weights, {"uniform", "geometric"}) ||
      !checkRange ("-smooth", o.smooth, ranges::smoothing_iterations_range) ||
      !checkRange ("-smooth_k", o.smooth_k, ranges::smoothing_k_range) ||
      !checkRange ("-smooth_lambda", o.smooth_lambda, ranges::lambda_range) ||
      (o.smooth_scheme == "taubin" &&
       !checkRange (
           "-smooth_mu", o.smooth_mu, ranges::taubinMuRange (o.smooth_lambda))) ||
      !checkRange ("-smooth_normal_sigma",
                   o.smooth_normal_sigma,
                   ranges::normal_sigma_range,
                   true))
    return (false);
  smoothing.setIterations (o.smooth);
  smoothing.setKSearch (o.smooth_k);
  smoothing.setLambda (o.smooth_lambda);
  smoothing.setMu (o.smooth_mu);
  smoothing.setNormalSigma (o.smooth_normal_sigma * M_PI / 180.0);
  smoothing.setScheme (o.smooth_scheme == "taubin" ? Smoothing::Scheme::taubin
                                                   : Smoothing::Scheme::laplacian);
  smoothing.setWeighting (o.smooth_weights == "geometric"
                              ? Smoothing::Weighting::geometric
                              : Smoothing::Weighting::uniform);
  return (true);
}

/** What the tool writes and shows besides the mesh statistics. */
struct Outputs {
  std::string mesh, png;
  int png_width = 1280, png_height = 960;
  bool ascii = false, view = false;
};

/** Checks the output options of \a o into \a out; false (with a message) when one is
 * bad or when -png or -view is asked for without a display. */
bool
parseOutputs (const Options& o, const std::string& mesh, Outputs& out)
{
  out.mesh = mesh;
  out.png = o.png;
  out.ascii = o.ascii;
  out.view = o.view;
  const std::string ext = fan_mesh_tools::extensionOf (out.mesh);
  if (ext != "ply" && ext != "vtk" && ext != "obj" && ext != "stl") {
    print_error (
        "error: unsupported output extension '.%s' (use .ply, .vtk, .obj or .stl)\n",
        ext.c_str());
    return (false);
  }
  std::string error;
  if (!fan_mesh_tools::parseImageSize (o.png_size, out.png_width, out.png_height)) {
    print_error ("error: -png_size must be WxH with 16 to 8192 pixels each, not '%s'\n",
                 o.png_size.c_str());
    return (false);
  }
  if (!out.png.empty() && fan_mesh_tools::extensionOf (out.png) != "png") {
    print_error ("error: -png needs a file name ending in .png, not '%s'\n",
                 out.png.c_str());
    return (false);
  }
  if (!out.png.empty() && !fan_mesh_tools::checkWritableFolder (out.png, error)) {
    print_error ("error: %s\n", error.c_str());
    return (false);
  }
  if ((!out.png.empty() || out.view) && !fan_mesh_tools::displayAvailable (error)) {
    print_error ("error: %s\n", error.c_str());
    return (false);
  }
  return (true);
}

/** The neighbour search named by -search. */
void
useSearch (Reconstruction& fan_mesh, const std::string& search)
{
  if (search == "flann") {
    fan_mesh.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (
        new pcl::search::KdTree<pcl::PointXYZ> (false)));
    return;
  }
  if (search == "uniform-grid") {
    fan_mesh.setSearchMethod (pcl::search::UniformGrid<pcl::PointXYZ>::Ptr (
        new pcl::search::UniformGrid<pcl::PointXYZ> (false)));
    return;
  }
  pcl::search::SortedAxis<pcl::PointXYZ>::Ptr sorted_axis (
      new pcl::search::SortedAxis<pcl::PointXYZ> (false));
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
  if (!fan_mesh_tools::saveMesh (out.mesh, mesh, out.ascii, error)) {
    stages.fail (error);
    return (false);
  }
  stages.end();
  if (out.png.empty())
    return (true);
  stages.begin ("Rendering " + out.png, render_stage);
  if (!fan_mesh_tools::renderToPng (
          {{&mesh, ""}}, out.png_width, out.png_height, out.png, error)) {
    std::remove (
        out.mesh.c_str()); // all or nothing: the mesh of a failed run does not stay
    stages.fail (error);
    return (false);
  }
  stages.end (std::to_string (out.png_width) + "x" + std::to_string (out.png_height));
  return (true);
}

int
run (int argc, char** argv)
{
  Options o;
  if (const std::optional<int> exit_code = readOptions (argc, argv, o))
    return (*exit_code);
  const std::string input = argv[1];
  const bool quiet = o.quiet;
  if (quiet)
    setVerbosityLevel (L_ERROR); // PCL's own warnings (e.g. the PLY reader's) too
  Reconstruction fan_mesh;
  Smoothing smoothing;
  const int smoothing_iterations = o.smooth;
  const std::string& search = o.search;
  std::string error;
  Outputs out;
  if (!configure (o, fan_mesh) || !configureSmoothing (o, smoothing) ||
      !parseOutputs (o, argv[2], out))
    return (EXIT_FAILURE);
  if (fan_mesh_tools::sameFile (input, out.mesh) ||
      (!out.png.empty() &&
       (fan_mesh_tools::sameFile (input, out.png) || out.png == out.mesh))) {
    print_error ("error: an output would overwrite '%s'\n",
                 fan_mesh_tools::sameFile (input, out.mesh) ||
                         fan_mesh_tools::sameFile (input, out.png)
                     ? input.c_str()
                     : out.png.c_str());
    return (EXIT_FAILURE);
  }
  smoothing.setNumberOfThreads (fan_mesh.getNumberOfThreads());

  pcl::PCLPointCloud2 fields; // every field of the input, kept in the mesh
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  Stages stages (quiet);
  stages.begin ("Loading " + input, load_stage);
  Eigen::Vector3d origin; // double coordinates are meshed relative to it; the output
                          // keeps the file's
  if (!fan_mesh_tools::loadCloud (input, fields, *cloud, error, &origin)) {
    stages.fail (error);
    return (EXIT_FAILURE);
  }
  stages.end (std::to_string (cloud->size()) + " points");
  if (!fan_mesh_tools::checkMeshFields (out.mesh, fields, out.ascii, error)) {
    print_error ("error: %s\n", error.c_str());
    return (EXIT_FAILURE);
  }
  if (std::none_of (cloud->begin(), cloud->end(), [] (const pcl::PointXYZ& p) {
        return (pcl::isXYZFinite (p));
      })) {
    print_error ("error: '%s' holds no finite point\n", input.c_str());
    return (EXIT_FAILURE);
  }
  std::vector<std::string> stage_names = {"load",
                                          smoothing_iterations > 0 ? "smooth"
                                                                   : "smooth (off)",
                                          "mesh (search, fans, TSR)",
                                          "write"};
  if (!out.png.empty())
    stage_names.push_back ("render");
  fan_mesh_tools::ProgressDisplay progress (
      fan_mesh_tools::ProgressDisplay::wanted (quiet, cloud->size()), stage_names);
  stages.showProgress (&progress);

  if (smoothing_iterations > 0) {
    // The same as FanMeshReconstruction::setSmoothing, as a stage of its own for its
    // timing.
    stages.begin ("Smoothing (K = " + std::to_string (smoothing.getKSearch()) + ", " +
                      std::to_string (smoothing_iterations) + " iterations)",
                  smooth_stage);
    pcl::PointCloud<pcl::PointXYZ>::Ptr smoothed (new pcl::PointCloud<pcl::PointXYZ>);
    smoothing.setInputCloud (cloud);
    smoothing.process (*smoothed);
    if (!fan_mesh_tools::movePositions (fields, *cloud, *smoothed)) {
      stages.fail ("the smoothed positions do not fit the x, y, z fields of '" + input +
                   "'");
      return (EXIT_FAILURE);
    }
    cloud = smoothed;
    stages.end();
  }
  useSearch (fan_mesh, search);
  fan_mesh.setInputCloud (cloud);
  fan_mesh.setProgressCallback (
      [&progress] (float fraction) { progress.update (fraction); });
  pcl::PolygonMesh mesh;
  stages.begin ("Meshing with FanMeshReconstruction (K = " +
                    std::to_string (fan_mesh.getK()) + ", search " + search + ")",
                mesh_stage);
  fan_mesh.reconstruct (mesh);
  stages.end (std::to_string (mesh.polygons.size()) + " polygons");
  if (mesh.polygons.empty()) {
    stages.fail ("no triangle could be built from '" + input +
                 "' (too few, collinear or non-finite points)");
    return (EXIT_FAILURE);
  }
  // The triangles index the points of the input in its order, so the input's own fields
  // (colour, intensity, normals ..., non-finite points included) become the mesh's
  // cloud.
  mesh.cloud = std::move (fields);
  if (!writeOutputs (out, mesh, stages))
    return (EXIT_FAILURE);
  progress.clear();
  if (!quiet)
    std::cout << fan_mesh.getStatistics();
  if (out.view && !fan_mesh_tools::viewMeshes ({{&mesh, out.mesh}}, error)) {
    print_error ("error: %s\n", error.c_str());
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
