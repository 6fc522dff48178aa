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
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/sorted_axis.h>
#include <pcl/search/uniform_grid.h>
#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/laplacian_smoothing.h>

#include "io/mesh_io.h"
#include "io/point_fields.h"
#include "pcl_fan_mesh_options.h"
#include "support/main_guard.h"
#include "support/mesh_render.h"
#include "support/progress_display.h"
#include "support/tool_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

using namespace pcl::console;
using namespace pcl_fan_mesh_tool;

namespace {
/** Prints the stages as pcl_gp3_surface does, unless quiet (PCL's print_highlight and
 * print_value ignore the verbosity level). With a progress bar, a stage's line is
 * printed whole when it ends, so that the bar never shares a terminal line with it. */
class Stages {
public:
  explicit Stages (bool quiet) : quiet_ (quiet) {}

  bool
  quiet () const
  {
    return (quiet_);
  }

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

/** What the tool writes and shows besides the mesh statistics. */
struct Outputs {
  std::string mesh, png, viewer_cam;
  fan_mesh_tools::RenderSettings render; ///< its sensor is set after loading
  bool ascii = false, view = false;
};

/** Checks the output options of \a o into \a out; false (with a message) when one is
 * bad or when -png or -view is asked for without a display. */
bool
parseOutputs (const Options& o, const std::string& mesh, Outputs& out)
{
  out.mesh = mesh;
  out.png = o.png;
  out.viewer_cam = o.viewer_cam;
  out.ascii = o.ascii;
  out.view = o.view;
  const std::string ext = fan_mesh_tools::extensionOf (out.mesh);
  if (ext != "ply" && ext != "vtk" && ext != "obj" && ext != "stl") {
    print_error (
        "error: unsupported output extension '.%s' (use .ply, .vtk, .obj or .stl)\n",
        ext.c_str());
    return (false);
  }
  if (!out.viewer_cam.empty() &&
      fan_mesh_tools::extensionOf (out.viewer_cam) != "cam") {
    print_error (
        "error: -viewer_cam '%s' must end in .cam (pcl_viewer's -cam reads such "
        "a file)\n",
        out.viewer_cam.c_str());
    return (false);
  }
  std::string error;
  if (!out.viewer_cam.empty() &&
      !fan_mesh_tools::checkWritableFolder (out.viewer_cam, error)) {
    print_error ("error: %s\n", error.c_str());
    return (false);
  }
  if (!fan_mesh_tools::checkPngOptions (
          {out.png, o.png_size, o.edges, o.cam}, out.render, error) ||
      !fan_mesh_tools::checkCanShow (out.png, out.view, error)) {
    print_error ("error: %s\n", error.c_str());
    return (false);
  }
  return (true);
}

/** The neighbour search named by -search. */
void
useSearch (Reconstruction& fan_mesh, const std::string& search)
{
  if (search == "auto")
    return; // the class's own: the image grid for an organized cloud, else a grid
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

/** The finite points of \a cloud that PCL's StatisticalOutlierRemoval keeps
 * (-remove_outliers): the mean distance to their outlier_neighbors nearest within
 * outlier_deviations standard deviations of all points' mean. */
pcl::IndicesPtr
inliersOf (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud)
{
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> filter;
  filter.setInputCloud (cloud);
  filter.setMeanK (outlier_neighbors);
  filter.setStddevMulThresh (outlier_deviations);
  pcl::IndicesPtr inliers (new pcl::Indices);
  filter.filter (*inliers);
  return (inliers);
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
  if (!out.viewer_cam.empty()) {
    if (!fan_mesh_tools::writeViewerCamera (
            {{&mesh, ""}}, out.render, out.viewer_cam, error)) {
      std::remove (out.mesh.c_str()); // all or nothing
      stages.fail (error);
      return (false);
    }
    if (!stages.quiet())
      std::printf ("view it framed with: pcl_viewer %s -cam %s\n",
                   out.mesh.c_str(),
                   out.viewer_cam.c_str());
  }
  if (out.png.empty())
    return (true);
  stages.begin ("Rendering " + out.png, render_stage);
  fan_mesh_tools::RenderReport report;
  if (!fan_mesh_tools::renderToPng (
          {{&mesh, ""}}, out.render, out.png, error, &report)) {
    std::remove (
        out.mesh.c_str()); // all or nothing: the mesh of a failed run does not stay
    if (!out.viewer_cam.empty())
      std::remove (out.viewer_cam.c_str());
    stages.fail (error);
    return (false);
  }
  char edges[80];
  std::snprintf (edges,
                 sizeof (edges),
                 ", edges %s (median edge %.1f px)",
                 report.edges ? "on" : "off",
                 report.median_edge_pixels);
  stages.end (std::to_string (out.render.width) + "x" +
              std::to_string (out.render.height) + edges);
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
  // The picture looks from the sensor in the file's coordinates, which the mesh keeps.
  out.render.sensor.origin = cloud->sensor_origin_.head<3>().cast<double>() + origin;
  out.render.sensor.orientation = cloud->sensor_orientation_;
  out.render.sensor.organized = fields.height > 1;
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
  // Double coordinates are meshed as floats relative to one origin: far out, float
  // holds less than the file. The tiles tool meshes each piece relative to its own
  // centre.
  for (int a = 0; a < 3; ++a) {
    const pcl::PCLPointField* field =
        fan_mesh_tools::realField (fields, std::string (1, "xyz"[a]));
    if (!field || field->datatype != pcl::PCLPointField::FLOAT64)
      continue; // a float axis holds what the file holds
    float reach = 0.0f;
    for (const pcl::PointXYZ& p : *cloud)
      if (pcl::isXYZFinite (p))
        reach = std::max (reach, std::abs (p.data[a]));
    if (reach > fan_mesh_tools::float_exact_reach) {
      print_warn (
          "warning: '%s' reaches %.6g from its origin along %c, where float rounds "
          "its double values to %.3g: for a finer spacing, mesh it with "
          "pcl_fan_mesh_tiles, which meshes each piece relative to its own "
          "centre\n",
          input.c_str(),
          reach,
          "xyz"[a],
          std::nextafter (reach, std::numeric_limits<float>::infinity()) - reach);
      break;
    }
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
    smoothed->sensor_origin_ = cloud->sensor_origin_;
    smoothed->sensor_orientation_ = cloud->sensor_orientation_;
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
  if (o.remove_outliers) {
    stages.begin ("Removing outliers (StatisticalOutlierRemoval, K = " +
                      std::to_string (outlier_neighbors) + ")",
                  mesh_stage);
    fan_mesh.setIndices (inliersOf (cloud));
    stages.end (std::to_string (cloud->size() - fan_mesh.getIndices()->size()) +
                " of the points left out");
  }
  fan_mesh.setProgressCallback (
      [&progress] (float fraction) { progress.update (fraction); });
  pcl::PolygonMesh mesh;
  stages.begin ("Meshing with FanMeshReconstruction (K = " +
                    std::to_string (fan_mesh.getK()) + ", search " + search + ")",
                mesh_stage);
  fan_mesh.reconstruct (mesh);
  stages.end (std::to_string (mesh.polygons.size()) + " polygons");
  if (mesh.polygons.empty()) {
    const pcl::FanMeshStatistics& s = fan_mesh.getStatistics();
    stages.fail (
        "no triangle could be built from '" + input +
        "' (too few, collinear or non-finite points: " + std::to_string (s.points) +
        " finite of " + std::to_string (s.input_points) + ", at " +
        std::to_string (s.points - s.copies) +
        (s.points - s.copies == 1 ? " distinct position)" : " distinct positions)"));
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
