/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh's options: the table of the command line, the help, and their checks
 * into the reconstruction and the smoothing.
 */

#pragma once

#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/laplacian_smoothing.h>

#include <cstddef>
#include <optional>
#include <string>

namespace pcl_fan_mesh_tool {
using Reconstruction = pcl::FanMeshReconstruction<pcl::PointXYZ>;
using Smoothing = pcl::LaplacianSmoothing<pcl::PointXYZ>;

/// -remove_outliers: StatisticalOutlierRemoval's mean K and standard deviations
constexpr int outlier_neighbors = 16;
constexpr double outlier_deviations = 3.0;

/** The options as given (angles in degrees); the defaults are the classes'. */
struct Options {
  Options();

  int k, insertion_limit, center_use_limit, max_hole, threads = 0, smooth = 0, smooth_k;
  std::size_t batch_points = Reconstruction::automatic_batches;
  double min_angle, max_angle, max_elevation, umbrella_closure, smooth_lambda,
      smooth_mu, smooth_normal_sigma, max_edge_ratio, near_copy_ratio, max_view_angle;
  std::string output = "manifold", center_rule = "closed-umbrella",
              insertion_rule = "empty-circle", search = "auto",
              smooth_scheme = "taubin", smooth_weights = "uniform", png,
              png_size = "1280x960", edges = "auto", cam, viewer_cam;
  bool no_sharp_edge = false, no_tsr = false, skip_overlaps = false, ascii = false,
       view = false, quiet = false, remove_outliers = false, smooth_rays = false;
};

/** Reads the command line into \a o. \return nothing when the tool goes on, else its
 * exit code */
std::optional<int>
readOptions (int argc, char** argv, Options& o);

/** Checks \a o's reconstruction options and sets them into \a r; false (with a message)
 * on a value out of range. */
bool
configure (const Options& o, Reconstruction& r);

/** Checks \a o's -smooth* options and sets them into \a smoothing; false (with a
 * message) on a value out of range. */
bool
configureSmoothing (const Options& o, Smoothing& smoothing);
} // namespace pcl_fan_mesh_tool
