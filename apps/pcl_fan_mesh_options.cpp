/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "pcl_fan_mesh_options.h"

#include <pcl/console/print.h>
#include <pcl/surface/fan_mesh_parameters.h>

#include "support/mesh_render.h"
#include "support/tool_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using pcl::console::print_error;

namespace pcl_fan_mesh_tool {
namespace {
/** -threads: 0 (all cores) to 1024. */
constexpr pcl::fan_mesh::ParameterRange thread_range{0.0, 1024.0};

void
printHelp (const char* name)
{
  using fan_mesh_tools::rangeText;
  namespace ranges = pcl::fan_mesh;
  const Options d;
  std::printf (
      "Syntax is: %s input.{pcd,ply,obj,xyz} output.{ply,vtk,obj,stl} <options>\n"
      "  where options are:\n"
      "    -output O            manifold (a mesh: no edge in more than two triangles, "
      "one fan around\n"
      "                         each vertex, oriented, small holes closed) | fans (the "
      "paper's fan set,\n"
      "                         which overlaps) (default manifold)\n"
      "    -max_hole N          manifold: close boundary loops of up to N edges, %s, 0 "
      "= none (default %d)\n"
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
      "    -search S            auto (the image grid for an organized cloud, else "
      "uniform-grid) | uniform-grid |\n"
      "                         flann | sorted-axis | sorted-axis-paper (default "
      "auto)\n"
      "    -max_edge_ratio R    refuse a triangle whose longest edge is over R local "
      "spacings (a spike),\n"
      "                         0 = off or %s (default %g)\n"
      "    -near_copy R         a point within R of a point of smaller index's "
      "distance to its K-th neighbour\n"
      "                         is a near copy and takes no part, 0 = off or %s "
      "(default %g)\n"
      "    -max_view_angle DEG  with a sensor (organized cloud or PCD VIEWPOINT): "
      "refuse "
      "a long triangle seen\n"
      "                         edge-on, beyond DEG from the sensor's ray (a veil); "
      "%s, 0 = off (default %.0f)\n"
      "    -remove_outliers     first remove statistical outliers (PCL's "
      "StatisticalOutlierRemoval, %d\n"
      "                         neighbours, %g standard deviations); they stay in the "
      "output, unused (default off)\n"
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
      "    -smooth_rays         move the points only along their rays from the "
      "sensor (PCD VIEWPOINT, PLY\n"
      "                         camera; the origin when the file has none), where "
      "range noise lies (default off)\n"
      "    -threads N           threads of smoothing and meshing, %s, 0 = all cores; "
      "the mesh is the same for\n"
      "                         any N (default 0)\n"
      "    -batch_points N|auto points per batch of the walk (batches are meshed in "
      "parallel), 0 = one batch;\n"
      "                         auto: %zu, but clouds under 16 such batches get up to "
      "16 batches of at\n"
      "                         least 4096 points (default auto)\n"
      "    -ascii               write PLY/VTK as text (default binary)\n"
      "    -png FILE.png        also render the mesh off screen into FILE.png, in the "
      "cloud's rgb colours when\n"
      "                         it has them (needs an X display, e.g. xvfb-run -a; "
      "default none)\n"
      "    -png_size WxH        size of the -png image in pixels (default 1280x960)\n"
      "    -edges E             -png: draw the triangles' edges on | off | auto: when "
      "the median triangle\n"
      "                         edge on screen is at least %g pixels (default auto)\n"
      "    -cam C               -png's camera, pcl_viewer's syntax: "
      "fx,fy,fz/px,py,pz/ux,uy,uz (focal point,\n"
      "                         position, up), or pcl_viewer's camera line "
      "near,far/focal/pos/up/fovy/w,h/x,y\n"
      "                         (fovy in radians), or a .cam file holding it (default: "
      "from the cloud's\n"
      "                         sensor, PCD VIEWPOINT, when it has one or is "
      "organized; "
      "else a fixed view)\n"
      "    -viewer_cam FILE.cam also write the camera of -png (the same rule, at "
      "-png_size) for pcl_viewer,\n"
      "                         which then opens the mesh framed: pcl_viewer out.vtk "
      "-cam FILE.cam (needs no\n"
      "                         display; default none)\n"
      "    -view                show the mesh in PCLVisualizer when done (default "
      "off)\n"
      "    -q                   print errors only, no progress bar (default: stage "
      "lines on stdout and,\n"
      "                         for clouds over 200000 points, a progress bar on "
      "stderr when it is a terminal)\n"
      "    -h, --help           this help\n",
      name,
      rangeText (ranges::max_hole_size_range).c_str(),
      d.max_hole,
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
      rangeText (ranges::max_edge_ratio_range).c_str(),
      d.max_edge_ratio,
      rangeText (ranges::near_copy_ratio_range).c_str(),
      d.near_copy_ratio,
      rangeText (ranges::max_view_angle_range, true).c_str(),
      d.max_view_angle,
      outlier_neighbors,
      outlier_deviations,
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
      Reconstruction::largest_batch,
      fan_mesh_tools::kEdgeMinimumPixels);
}

} // namespace

Options::Options()
{
  const Reconstruction r;
  const Smoothing s;
  k = r.getK();
  max_hole = r.getMaximumHoleSize();
  insertion_limit = r.getInsertionLimit();
  center_use_limit = r.getCenterUseLimit();
  min_angle = r.getMinimumAngle() * 180.0 / M_PI;
  max_angle = r.getMaximumAngle() * 180.0 / M_PI;
  max_elevation = r.getMaximumInsertionElevation() * 180.0 / M_PI;
  umbrella_closure = r.getUmbrellaClosure();
  max_edge_ratio = r.getMaximumEdgeRatio();
  near_copy_ratio = r.getNearCopyRatio();
  max_view_angle = r.getMaximumViewAngle() * 180.0 / M_PI;
  smooth_k = s.getKSearch();
  smooth_lambda = s.getLambda();
  smooth_mu = s.getMu();
  smooth_normal_sigma = s.getNormalSigma() * 180.0 / M_PI;
}

/** Reads the command line into \a o. \return nothing when the tool goes on, else its
 * exit code */
std::optional<int>
readOptions (int argc, char** argv, Options& o)
{
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.positionals (2, 2, "need an input cloud and an output mesh")
      .text ("-output", o.output)
      .number ("-max_hole", o.max_hole)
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
      .number ("-max_edge_ratio", o.max_edge_ratio)
      .number ("-near_copy", o.near_copy_ratio)
      .number ("-max_view_angle", o.max_view_angle)
      .flag ("-remove_outliers", o.remove_outliers)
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
      .flag ("-smooth_rays", o.smooth_rays)
      .number ("-threads", o.threads)
      .numberOr (
          "-batch_points", o.batch_points, "auto", Reconstruction::automatic_batches)
      .flag ("-ascii", o.ascii)
      .text ("-png", o.png)
      .text ("-png_size", o.png_size)
      .text ("-edges", o.edges)
      .anyText ("-cam", o.cam)
      .text ("-viewer_cam", o.viewer_cam)
      .flag ("-view", o.view)
      .flag ("-q", o.quiet);
  return (line.read());
}

/** Checks \a o's reconstruction options and sets them into \a r; false (with a message)
 * on a value out of range. */
bool
configure (const Options& o, Reconstruction& r)
{
  namespace ranges = pcl::fan_mesh;
  using fan_mesh_tools::checkRange;
  if (!checkRange ("-k", o.k, ranges::k_range) ||
      !checkRange ("-max_hole", o.max_hole, ranges::max_hole_size_range) ||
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
      !checkRange (
          "-max_view_angle", o.max_view_angle, ranges::max_view_angle_range, true) ||
      (o.max_edge_ratio != 0.0 && !checkRange ("-max_edge_ratio",
                                               o.max_edge_ratio,
                                               ranges::max_edge_ratio_range)) ||
      (o.near_copy_ratio != 0.0 &&
       !checkRange ("-near_copy", o.near_copy_ratio, ranges::near_copy_ratio_range)) ||
      !checkRange ("-threads", o.threads, thread_range))
    return (false);
  if (!(o.min_angle < o.max_angle)) {
    print_error ("error: -min_angle must be below -max_angle, not %g against %g\n",
                 o.min_angle,
                 o.max_angle);
    return (false);
  }
  if (!fan_mesh_tools::checkChoice ("-output", o.output, {"manifold", "fans"}) ||
      !fan_mesh_tools::checkChoice (
          "-center_rule", o.center_rule, {"closed-umbrella", "edge-count"}) ||
      !fan_mesh_tools::checkChoice (
          "-insertion_rule", o.insertion_rule, {"empty-circle", "regular-split"}) ||
      !fan_mesh_tools::checkChoice (
          "-search",
          o.search,
          {"auto", "uniform-grid", "flann", "sorted-axis", "sorted-axis-paper"}))
    return (false);
  r.setOutputMode (o.output == "fans" ? Reconstruction::OutputMode::fans
                                      : Reconstruction::OutputMode::manifold);
  r.setMaximumHoleSize (o.max_hole);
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
  r.setMaximumEdgeRatio (o.max_edge_ratio);
  r.setNearCopyRatio (o.near_copy_ratio);
  r.setMaximumViewAngle (o.max_view_angle * M_PI / 180.0);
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
  if (!fan_mesh_tools::checkChoice (
          "-smooth_scheme", o.smooth_scheme, {"taubin", "laplacian"}) ||
      !fan_mesh_tools::checkChoice (
          "-smooth_weights", o.smooth_weights, {"uniform", "geometric"}) ||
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
  smoothing.setAlongViewingRays (o.smooth_rays);
  return (true);
}
} // namespace pcl_fan_mesh_tool
