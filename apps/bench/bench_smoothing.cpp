/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * bench_smoothing: scans a ground-truth mesh (the horse) from several views with range
 * noise, then meshes the noisy cloud with FanMeshReconstruction unsmoothed, after
 * LaplacianSmoothing (the paper's plain Laplacian, Taubin, geometric weights) and after
 * PCL's MovingLeastSquares, and prints the times and the accuracy against the mesh in
 * one table. With -frames, it also smooths real sensor frames and prints how flat their
 * largest plane comes out. One thread; medians of the runs.
 */

#include <pcl/common/centroid.h>
#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/fan_mesh_parameters.h>
#include <pcl/surface/laplacian_smoothing.h>
#include <pcl/surface/mls.h>

#include <Eigen/Eigenvalues>

#include "eval/mesh_metrics.h"
#include "eval/mesh_ray_caster.h"
#include "eval/run_timing.h"
#include "eval/scan_simulator.h"
#include "io/mesh_io.h"
#include "support/tool_options.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Smoothing = pcl::LaplacianSmoothing<pcl::PointXYZ>;

/** Median wall time of \a runs calls of \a job, which leaves its result in place. */
double
medianSeconds (int runs, const std::function<void()>& job)
{
  std::vector<double> times;
  for (int r = 0; r < runs; ++r)
    times.push_back (fan_mesh_tools::secondsOf (job));
  return (fan_mesh_tools::median (times));
}

double
meanEdgeLength (const fan_mesh_tools::TriangleSoup& mesh)
{
  double sum = 0.0;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e)
      sum +=
          (mesh.vertices[t[e]] - mesh.vertices[t[(e + 1) % 3]]).cast<double>().norm();
  return (sum / (3.0 * static_cast<double> (
                           std::max<std::size_t> (mesh.triangles.size(), 1))));
}

/** \a cloud's points with their viewpoints: each point's view in \a views by \a
 * view_of. */
pcl::PointCloud<pcl::PointWithViewpoint>
withViewpoints (const Cloud& cloud,
                const std::vector<fan_mesh_tools::ScanView>& views,
                const std::vector<std::uint32_t>& view_of)
{
  pcl::PointCloud<pcl::PointWithViewpoint> out;
  out.resize (cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f vp = views[view_of[i]].position.cast<float>();
    out[i] = pcl::PointWithViewpoint (
        cloud[i].x, cloud[i].y, cloud[i].z, vp.x(), vp.y(), vp.z());
  }
  return (out);
}

/** RMS distance of \a points of \a cloud to their least-squares plane. */
double
planeRms (const Cloud& cloud, const pcl::Indices& points)
{
  // In double, centroid first: a one-pass float covariance of 200,000 points loses the
  // millimetres.
  Eigen::Vector4d centroid = Eigen::Vector4d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  pcl::compute3DCentroid (cloud, points, centroid);
  pcl::computeCovarianceMatrixNormalized (cloud, points, centroid, covariance);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver (covariance);
  return (std::sqrt (std::max (0.0, solver.eigenvalues()[0])));
}

/** RMS distance of \a points of the organized \a cloud to the planes fitted to them
 * tile by tile (\a tile x \a tile pixels; tiles with fewer than half their pixels among
 * the points are left out): the plane's roughness, without its large-scale bends. */
double
tilePlaneRms (const Cloud& cloud, const pcl::Indices& points, int tile)
{
  std::map<std::pair<int, int>, pcl::Indices> tiles;
  const int width = static_cast<int> (cloud.width);
  for (const pcl::index_t i : points)
    tiles[{i / width / tile, i % width / tile}].push_back (i);
  double squares = 0.0;
  std::size_t count = 0;
  for (const auto& [key, members] : tiles)
    if (2 * static_cast<int> (members.size()) >= tile * tile) {
      const double rms = planeRms (cloud, members);
      squares += rms * rms * static_cast<double> (members.size());
      count += members.size();
    }
  return (count > 0 ? std::sqrt (squares / static_cast<double> (count)) : 0.0);
}

/** One way of smoothing the noisy cloud (none: the cloud as it is). */
struct Method {
  std::string name;
  std::function<void (const Cloud::ConstPtr&, Cloud&)> smooth;
};

/** For each frame of the comma-separated \a frames: the RMS distance of its largest
 * plane's points to their plane, as read, after Taubin smoothing (set up by \a
 * configure) and after the same along the viewing rays from the frame's VIEWPOINT.
 * False with a message when a frame cannot be read. */
bool
printFrameFlatness (const std::string& frames,
                    int runs,
                    const std::function<void (Smoothing&)>& configure)
{
  std::printf (
      "\n| frame | plane points | smoothing | smoothing s | plane RMS mm | RMS to "
      "16 x 16 pixel tiles' planes mm |\n"
      "|---|---|---|---|---|---|\n");
  std::stringstream list (frames);
  for (std::string path; std::getline (list, path, ',');) {
    Cloud::Ptr frame (new Cloud);
    std::string error;
    if (!fan_mesh_tools::loadCloud (path, *frame, error)) {
      std::fprintf (stderr, "error: %s\n", error.c_str());
      return (false);
    }
    pcl::Indices finite;
    for (std::size_t i = 0; i < frame->size(); ++i)
      if (pcl::isXYZFinite ((*frame)[i]))
        finite.push_back (static_cast<pcl::index_t> (i));
    // The largest plane of the frame as read; its points are then measured after each
    // smoothing.
    pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr model (
        new pcl::SampleConsensusModelPlane<pcl::PointXYZ> (frame, finite));
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac (model, 0.02);
    ransac.setMaxIterations (2000);
    pcl::Indices plane;
    if (!ransac.computeModel() || (ransac.getInliers (plane), plane.size() < 100)) {
      std::fprintf (stderr, "error: no plane found in '%s'\n", path.c_str());
      return (false);
    }
    const auto row = [&] (const char* name, double seconds, const Cloud& cloud) {
      char tiled[32] = "–";
      if (cloud.isOrganized())
        std::snprintf (
            tiled, sizeof (tiled), "%.3f", 1000.0 * tilePlaneRms (cloud, plane, 16));
      std::printf ("| %s | %zu | %s | %.3f | %.2f | %s |\n",
                   path.substr (path.find_last_of ('/') + 1).c_str(),
                   plane.size(),
                   name,
                   seconds,
                   1000.0 * planeRms (cloud, plane),
                   tiled);
    };
    row ("none", 0.0, *frame);
    for (const bool along : {false, true}) {
      Smoothing smoothing;
      smoothing.setInputCloud (frame);
      configure (smoothing);
      smoothing.setAlongViewingRays (along);
      Cloud smoothed;
      const double seconds =
          medianSeconds (runs, [&] { smoothing.process (smoothed); });
      row (along ? "Taubin along the rays from VIEWPOINT" : "Taubin (the default)",
           seconds,
           smoothed);
    }
    std::fflush (stdout);
  }
  return (true);
}

void
printHelp (const char* name)
{
  std::printf (
      "usage: %s mesh.ply [-points N (200000)] [-views V (10)] [-noise F "
      "(0.3: sigma in mean edge\n"
      "       lengths of the mesh)] [-runs R (3)] [-k K (8: the fans)] "
      "[-smoothing_k K (12)]\n"
      "       [-iterations N (20)] [-mls_radius list of radii in h (2,4,6,8)] "
      "[-seed S (11)]\n"
      "       [-normal_sigma rad (0.35)] [-out dir] [-frames a.pcd,b.pcd] "
      "[-h, --help]\n"
      "Scans the mesh with range noise and compares smoothing before "
      "FanMeshReconstruction.\n"
      "-frames: also smooths each sensor frame (its VIEWPOINT the sensor) and "
      "prints the RMS distance\n"
      "of its largest plane's points (RANSAC on the frame as read, within "
      "2 cm) to their fitted plane,\n"
      "and to the planes of 16 x 16 pixel tiles of them (an organized frame).\n",
      name);
}
} // namespace

int
main (int argc, char** argv)
{
  int points = 200000, views = 10, runs = 3, k = 8, smoothing_k = 12, iterations = 20,
      seed = 11;
  double noise = 0.3, normal_sigma = 0.35;
  std::vector<double> mls_radii{2.0, 4.0, 6.0, 8.0};
  std::string out_dir, frames;
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.positionals (1, 1, "need a mesh.ply")
      .number ("-points", points)
      .number ("-views", views)
      .number ("-noise", noise)
      .number ("-runs", runs)
      .number ("-k", k)
      .number ("-smoothing_k", smoothing_k)
      .number ("-iterations", iterations)
      .list ("-mls_radius", mls_radii)
      .number ("-seed", seed)
      .number ("-normal_sigma", normal_sigma)
      .text ("-out", out_dir)
      .text ("-frames", frames);
  if (const std::optional<int> exit_code = line.read())
    return (*exit_code);
  if (points < 1000 || views < 1 || runs < 1 || noise < 0.0) {
    std::fprintf (
        stderr, "error: need -points >= 1000, -views >= 1, -runs >= 1, -noise >= 0\n");
    return (1);
  }
  if (!fan_mesh_tools::checkRange ("-k", k, pcl::fan_mesh::k_range) ||
      !fan_mesh_tools::checkRange (
          "-smoothing_k", smoothing_k, pcl::fan_mesh::smoothing_k_range) ||
      !fan_mesh_tools::checkRange (
          "-iterations", iterations, pcl::fan_mesh::smoothing_iterations_range) ||
      !fan_mesh_tools::checkRange (
          "-normal_sigma", normal_sigma, pcl::fan_mesh::normal_sigma_range))
    return (1);
  pcl::console::setVerbosityLevel (pcl::console::L_ERROR);

  pcl::PolygonMesh truth_mesh;
  std::string truth_error;
  fan_mesh_tools::TriangleSoup truth;
  if (!fan_mesh_tools::loadMesh (argv[1], truth_mesh, truth_error) ||
      (truth = fan_mesh_tools::toTriangleSoup (truth_mesh)).triangles.empty()) {
    std::fprintf (stderr, "error: cannot read a triangle mesh from '%s'\n", argv[1]);
    return (1);
  }
  const fan_mesh_tools::MeshRayCaster caster (truth);
  const fan_mesh_tools::ScanTarget target = fan_mesh_tools::targetOf (caster);
  const auto scan_views = fan_mesh_tools::viewsAround (caster.bounds(), views);
  const double edge = meanEdgeLength (truth), sigma = noise * edge;
  const Cloud::Ptr clean (new Cloud (fan_mesh_tools::scanToSize (
      target, scan_views, static_cast<std::size_t> (points))));
  std::vector<std::uint32_t> view_of;
  const Cloud::Ptr noisy (
      new Cloud (fan_mesh_tools::scanToSize (target,
                                             scan_views,
                                             static_cast<std::size_t> (points),
                                             sigma,
                                             static_cast<std::uint32_t> (seed),
                                             &view_of)));
  // h of the cloud the methods are given, as eval_mesh.py --h-from recon on the
  // unsmoothed mesh.
  const double h = fan_mesh_tools::meanSpacing (*noisy);
  std::printf ("mesh %s: %zu triangles, mean edge %.5g; scan: %d views, %zu points, h "
               "= %.5g (noisy cloud; the\n"
               "noise-free scan's is %.5g); range noise sigma = %.2f mean edges = %.3f "
               "h (seed %d); FM K = %d;\n"
               "smoothing K = %d, %d iterations; accuracy and coverage against the "
               "mesh in units of h; one thread,\n"
               "median of %d runs\n\n",
               argv[1],
               truth.triangles.size(),
               edge,
               views,
               noisy->size(),
               h,
               fan_mesh_tools::meanSpacing (*clean),
               noise,
               sigma / h,
               seed,
               k,
               smoothing_k,
               iterations,
               runs);

  const auto configured = [&] (auto& smoothing,
                               Smoothing::Scheme scheme,
                               Smoothing::Weighting weighting,
                               double lambda) {
    smoothing.setKSearch (smoothing_k);
    smoothing.setIterations (iterations);
    // Scheme is one enumeration per point type.
    smoothing.setScheme (
        static_cast<typename std::decay_t<decltype (smoothing)>::Scheme> (scheme));
    smoothing.setWeighting (weighting);
    smoothing.setLambda (lambda);
    smoothing.setNormalSigma (normal_sigma);
    smoothing.setNumberOfThreads (1); // as MLS below
  };
  const auto laplacian =
      [&] (Smoothing::Scheme scheme, Smoothing::Weighting weighting, double lambda) {
        return [=] (const Cloud::ConstPtr& in, Cloud& out) {
          Smoothing smoothing;
          smoothing.setInputCloud (in);
          configured (smoothing, scheme, weighting, lambda);
          smoothing.process (out);
        };
      };
  // Along the rays from each point's own view: the scan's points with their viewpoints.
  const auto along_rays = [&] (const Cloud::ConstPtr& in, Cloud& out) {
    pcl::LaplacianSmoothing<pcl::PointWithViewpoint> smoothing;
    smoothing.setInputCloud (
        pcl::make_shared<pcl::PointCloud<pcl::PointWithViewpoint>> (
            withViewpoints (*in, scan_views, view_of)));
    configured (
        smoothing, Smoothing::Scheme::taubin, Smoothing::Weighting::uniform, 0.6307);
    smoothing.setAlongViewingRays (true);
    pcl::PointCloud<pcl::PointWithViewpoint> smoothed;
    smoothing.process (smoothed);
    pcl::copyPointCloud (smoothed, out);
  };
  std::vector<Method> methods{
      {"noise-free scan (reference: what the views see)", nullptr},
      {"unsmoothed", nullptr},
      {"plain Laplacian (paper: lambda 1, uniform)",
       laplacian (Smoothing::Scheme::laplacian, Smoothing::Weighting::uniform, 1.0)},
      {"Taubin (uniform: the default)",
       laplacian (Smoothing::Scheme::taubin, Smoothing::Weighting::uniform, 0.6307)},
      {"Taubin, geometric weights",
       laplacian (Smoothing::Scheme::taubin, Smoothing::Weighting::geometric, 0.6307)},
      {"Taubin along the viewing rays (each point's view)", along_rays}};
  for (const double radius : mls_radii) {
    if (radius <= 0.0)
      continue;
    char name[96];
    std::snprintf (
        name, sizeof (name), "PCL MovingLeastSquares (order 2, radius %.3g h)", radius);
    methods.push_back ({name, [radius, h] (const Cloud::ConstPtr& in, Cloud& out) {
                          pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointXYZ> mls;
                          mls.setInputCloud (in);
                          mls.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (
                              new pcl::search::KdTree<pcl::PointXYZ>));
                          mls.setSearchRadius (radius * h);
                          mls.setPolynomialOrder (2);
                          mls.setComputeNormals (false);
                          mls.setNumberOfThreads (1);
                          mls.process (out);
                        }});
  }

  std::printf (
      "| smoothing | smoothing s | FM s | total s | accuracy mean h | accuracy p99 h | "
      "cov@0.1h %% | cov@0.25h %% | regular %% | triangles |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Method& method : methods) {
    Cloud::Ptr smoothed (new Cloud);
    const double smoothing_seconds =
        method.smooth ? medianSeconds (runs, [&] { method.smooth (noisy, *smoothed); })
                      : 0.0;
    const Cloud::ConstPtr input = method.smooth ? Cloud::ConstPtr (smoothed)
                                  : &method == &methods.front() ? clean
                                                                : noisy;
    pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
    fan_mesh.setInputCloud (input);
    fan_mesh.setK (k);
    fan_mesh.setNumberOfThreads (1);
    pcl::PolygonMesh mesh;
    const double fm_seconds =
        medianSeconds (runs, [&] { fan_mesh.reconstruct (mesh); });
    const auto q = fan_mesh_tools::evaluateAgainstMesh (
        fan_mesh_tools::toTriangleSoup (mesh), truth, 200000, h);
    std::printf (
        "| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f | %.2f | %.1f | %zu |\n",
        method.name.c_str(),
        smoothing_seconds,
        fm_seconds,
        smoothing_seconds + fm_seconds,
        q.accuracy_mean_h,
        q.accuracy_p99_h,
        q.coverage_01h_pct,
        q.coverage_025h_pct,
        q.regular_pct,
        mesh.polygons.size());
    std::fflush (stdout);
    if (!out_dir.empty()) {
      std::string error, file = method.name.substr (0, method.name.find (' '));
      std::replace (file.begin(), file.end(), ',', '_');
      if (!fan_mesh_tools::saveMesh (out_dir + "/" + file + "_" +
                                         std::to_string (&method - methods.data()) +
                                         ".ply",
                                     mesh,
                                     false,
                                     error)) {
        std::fprintf (stderr, "error: %s\n", error.c_str());
        return (1);
      }
    }
  }
  if (!frames.empty() && !printFrameFlatness (frames, runs, [&] (Smoothing& smoothing) {
        configured (smoothing,
                    Smoothing::Scheme::taubin,
                    Smoothing::Weighting::uniform,
                    0.6307);
      }))
    return (1);
  // The yardstick: the reconstruction itself at the smoothing's K, on the same
  // cloud.
  pcl::FanMeshReconstruction<pcl::PointXYZ> same_k;
  same_k.setInputCloud (noisy);
  same_k.setK (smoothing_k);
  same_k.setNumberOfThreads (1);
  pcl::PolygonMesh same_k_mesh;
  std::printf ("\nFanMeshReconstruction with K = %d (the smoothing's K) on the "
               "unsmoothed cloud: %.3f s\n",
               smoothing_k,
               medianSeconds (runs, [&] { same_k.reconstruct (same_k_mesh); }));
  return (0);
}
