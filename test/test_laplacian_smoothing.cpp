/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * LaplacianSmoothing: noise goes down on planes and spheres, Taubin does not shrink
 * where the plain Laplacian does, geometric weights keep a cube's edges sharp where
 * uniform ones round them, moves along the viewing rays stay on them, other fields and
 * NaN points are untouched, and bad input is refused.
 */

#include <pcl/common/centroid.h>
#include <pcl/common/eigen.h>
#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>
#include <pcl/surface/laplacian_smoothing.h>
#include <pcl/conversions.h>

#include <gtest/gtest.h>

#include "eval/scan_simulator.h"
#include "fan_mesh_test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Smoothing = pcl::LaplacianSmoothing<pcl::PointXYZ>;
using Scheme = Smoothing::Scheme;
using Weighting = Smoothing::Weighting;

constexpr double kPi = 3.14159265358979323846;

Cloud
smooth (const Cloud::ConstPtr& cloud,
        Scheme scheme,
        Weighting weighting,
        int iterations,
        double lambda = 0.6307)
{
  Smoothing smoothing;
  smoothing.setInputCloud (cloud);
  smoothing.setScheme (scheme);
  smoothing.setWeighting (weighting);
  smoothing.setIterations (iterations);
  smoothing.setLambda (lambda);
  Cloud out;
  smoothing.process (out);
  return (out);
}

/** Mean |signed distance| of the points to the shape. */
double
meanDistance (const fan_mesh_tools::Shape& shape, const Cloud& cloud)
{
  double sum = 0.0;
  for (const auto& p : cloud)
    sum += std::abs (shape.signedDistance (p.getVector3fMap().cast<double>()));
  return (sum / static_cast<double> (cloud.size()));
}

/** Mean distance of the points to a centre. */
double
meanRadius (const Cloud& cloud, const Eigen::Vector3d& center)
{
  double sum = 0.0;
  for (const auto& p : cloud)
    sum += (p.getVector3fMap().cast<double>() - center).norm();
  return (sum / static_cast<double> (cloud.size()));
}

/** An n x n grid of the given spacing at z = 0, z replaced by Gaussian noise of sigma
 * (fixed seed). */
Cloud::Ptr
noisyGrid (int n, double spacing, float sigma, std::uint32_t seed)
{
  Cloud::Ptr cloud = fan_mesh_test::makeGrid (n, n, spacing);
  std::mt19937 rng (seed);
  std::normal_distribution<float> noise (0.0f, sigma);
  for (auto& p : *cloud)
    p.z = noise (rng);
  return (cloud);
}

Cloud::Ptr
noisyScan (const fan_mesh_tools::Shape& shape,
           std::size_t points,
           double sigma_in_h,
           int views = 8)
{
  const auto v = fan_mesh_tools::viewsAround (shape, views);
  const double h =
      fan_mesh_test::spacingOf (fan_mesh_tools::scanToSize (shape, v, points));
  return (Cloud::Ptr (
      new Cloud (fan_mesh_tools::scanToSize (shape, v, points, sigma_in_h * h, 11))));
}

/** Angle (degrees) between the planes fitted to the points near the cube's edge x = y =
 * +1
 * (|z| < 0.6, within \a band of the edge line) on its x face and on its y face, the
 * faces told by the noise-free position \a clean of the same ray. 90 for a sharp edge;
 * less when rounded. */
double
edgeAngle (const Cloud& smoothed, const Cloud& clean, double band)
{
  pcl::PointCloud<pcl::PointXYZ> x_face, y_face;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    const auto& c = clean[i];
    const double dx = 1.0 - c.x, dy = 1.0 - c.y;
    if (std::abs (c.z) > 0.6 || dx > band || dy > band || dx < -1e-6 || dy < -1e-6)
      continue;
    (dx < dy ? x_face : y_face).push_back (smoothed[i]);
  }
  const auto normalOf = [] (const pcl::PointCloud<pcl::PointXYZ>& face) {
    Eigen::Matrix3f covariance;
    Eigen::Vector4f centroid;
    pcl::computeMeanAndCovarianceMatrix (face, covariance, centroid);
    float value;
    Eigen::Vector3f vector;
    pcl::eigen33 (covariance, value, vector);
    return (vector);
  };
  if (x_face.size() < 20 || y_face.size() < 20)
    return (0.0);
  const double cosine = std::abs (normalOf (x_face).dot (normalOf (y_face)));
  return (std::acos (std::min (1.0, cosine)) * 180.0 / kPi);
}
} // namespace

TEST (LaplacianSmoothing, NoisyPlaneComesAtLeastTwiceCloser)
{
  Cloud::Ptr cloud = noisyGrid (120, 0.01, 0.005f, 3); // 0.5 spacing
  const auto meanAbsZ = [] (const Cloud& c) {
    double sum = 0.0;
    for (const auto& p : c)
      sum += std::abs (p.z);
    return (sum / static_cast<double> (c.size()));
  };
  const double before = meanAbsZ (*cloud);
  for (const Scheme scheme : {Scheme::laplacian, Scheme::taubin})
    for (const Weighting weighting : {Weighting::uniform, Weighting::geometric}) {
      const double after = meanAbsZ (smooth (cloud, scheme, weighting, 10));
      EXPECT_LT (after, 0.5 * before)
          << "scheme " << int (scheme) << " weighting " << int (weighting);
    }
}

TEST (LaplacianSmoothing, NoisySphereScanComesAtLeastTwiceCloser)
{
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  const Cloud::Ptr cloud = noisyScan (*sphere, 40000, 0.5);
  const double before = meanDistance (*sphere, *cloud);
  // Taubin only: the plain Laplacian's shrinkage (next test) outweighs the noise it
  // removes here.
  for (const Weighting weighting : {Weighting::uniform, Weighting::geometric}) {
    const double after =
        meanDistance (*sphere, smooth (cloud, Scheme::taubin, weighting, 10));
    EXPECT_LT (after, 0.5 * before) << "weighting " << int (weighting);
  }
}

/** The largest distance of a point's new position from its viewing ray (from \a
 * viewpoint_of (i) through its old position): 0, but for rounding, when every point
 * moved along its ray. */
template <typename PointT, typename ViewpointOf>
double
largestMoveAcrossRays (const pcl::PointCloud<PointT>& before,
                       const pcl::PointCloud<PointT>& after,
                       const ViewpointOf& viewpoint_of)
{
  double largest = 0.0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const Eigen::Vector3d p = before[i].getVector3fMap().template cast<double>();
    const Eigen::Vector3d move = after[i].getVector3fMap().template cast<double>() - p;
    const Eigen::Vector3d ray = (p - viewpoint_of (i)).normalized();
    largest = std::max (largest, ray.cross (move).norm());
  }
  return (largest);
}

TEST (LaplacianSmoothing, AlongViewingRaysMovesEachPointOnItsOwnRay)
{
  // A sphere scanned from 8 views: each point carries its view's position.
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  const auto views = fan_mesh_tools::viewsAround (*sphere, 8);
  std::vector<std::uint32_t> view_of;
  const Cloud scan =
      fan_mesh_tools::scanToSize (*sphere, views, 40000, 0.01, 11, &view_of);
  ASSERT_EQ (view_of.size(), scan.size());
  pcl::PointCloud<pcl::PointWithViewpoint>::Ptr cloud (
      new pcl::PointCloud<pcl::PointWithViewpoint>);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3f vp = views[view_of[i]].position.cast<float>();
    cloud->push_back (pcl::PointWithViewpoint (
        scan[i].x, scan[i].y, scan[i].z, vp.x(), vp.y(), vp.z()));
  }
  const auto viewpoint = [&] (std::size_t i) { return (views[view_of[i]].position); };
  pcl::LaplacianSmoothing<pcl::PointWithViewpoint> smoothing;
  smoothing.setInputCloud (cloud);
  smoothing.setIterations (10);
  EXPECT_FALSE (smoothing.getAlongViewingRays());
  pcl::PointCloud<pcl::PointWithViewpoint> free, along;
  smoothing.process (free);
  smoothing.setAlongViewingRays (true);
  smoothing.process (along);
  // Free moves slide across the rays; moves along them stay on them.
  const double free_across = largestMoveAcrossRays (*cloud, free, viewpoint);
  const double along_across = largestMoveAcrossRays (*cloud, along, viewpoint);
  // (The sphere's spacing is about 0.018; floats near 1 round at 6e-8.)
  EXPECT_GT (free_across, 1e-3);
  EXPECT_LT (along_across, 1e-6);
  // The noise goes as it does with free moves: at least halved.
  Cloud along_xyz, before_xyz;
  pcl::copyPointCloud (along, along_xyz);
  pcl::copyPointCloud (*cloud, before_xyz);
  EXPECT_LT (meanDistance (*sphere, along_xyz),
             0.5 * meanDistance (*sphere, before_xyz));
  RecordProperty ("along_largest_across", std::to_string (along_across));
  RecordProperty ("free_largest_across", std::to_string (free_across));
}

TEST (LaplacianSmoothing, AlongViewingRaysOfAPointCloudStartAtItsSensorOrigin)
{
  // One view of a sphere, the view's position as the cloud's sensor origin, and a point
  // at that origin (no ray: it stays).
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  const auto views = fan_mesh_tools::viewsAround (*sphere, 1);
  Cloud::Ptr cloud (
      new Cloud (fan_mesh_tools::scanToSize (*sphere, views, 20000, 0.01, 5)));
  const Eigen::Vector3f origin = views[0].position.cast<float>();
  cloud->sensor_origin_ = Eigen::Vector4f (origin.x(), origin.y(), origin.z(), 0.0f);
  cloud->push_back (pcl::PointXYZ (origin.x(), origin.y(), origin.z()));
  Smoothing smoothing;
  smoothing.setInputCloud (cloud);
  smoothing.setIterations (10);
  smoothing.setAlongViewingRays (true);
  for (const Weighting weighting : {Weighting::uniform, Weighting::geometric}) {
    smoothing.setWeighting (weighting);
    Cloud out;
    smoothing.process (out);
    ASSERT_EQ (out.size(), cloud->size());
    EXPECT_EQ (out.back().getVector3fMap(), origin) << int (weighting);
    Cloud before = *cloud, after = out;
    before.resize (before.size() - 1);
    after.resize (after.size() - 1);
    EXPECT_LT (largestMoveAcrossRays (
                   before, after, [&] (std::size_t) { return (views[0].position); }),
               1e-6)
        << int (weighting);
    EXPECT_LT (meanDistance (*sphere, after), 0.5 * meanDistance (*sphere, before))
        << int (weighting);
  }
}

TEST (LaplacianSmoothing, TaubinKeepsTheSphereRadiusWherePlainLaplacianShrinksIt)
{
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  const Cloud::Ptr cloud = noisyScan (*sphere, 20000, 0.3);
  const double plain =
      meanRadius (smooth (cloud, Scheme::laplacian, Weighting::uniform, 10, 1.0),
                  Eigen::Vector3d::Zero());
  const double taubin = meanRadius (
      smooth (cloud, Scheme::taubin, Weighting::uniform, 10), Eigen::Vector3d::Zero());
  RecordProperty ("plain_radius", std::to_string (plain));
  RecordProperty ("taubin_radius", std::to_string (taubin));
  EXPECT_NEAR (taubin, 1.0, 0.005);
  EXPECT_LT (plain,
             0.995); // the paper's operator, ten moves to the centroid: 0.68 % smaller
}

TEST (LaplacianSmoothing, GeometricWeightsKeepTheCubeEdgesUniformWeightsRoundThem)
{
  const auto cube = fan_mesh_tools::makeBox (Eigen::Vector3d::Zero(),
                                             Eigen::Vector3d::Constant (1.0));
  const auto views = fan_mesh_tools::viewsAround (*cube, 8);
  const Cloud clean = fan_mesh_tools::scanToSize (*cube, views, 60000);
  const double h = fan_mesh_test::spacingOf (clean);
  const Cloud::Ptr noisy (
      new Cloud (fan_mesh_tools::scanToSize (*cube, views, 60000, 0.3 * h, 11)));
  ASSERT_EQ (noisy->size(), clean.size()); // noise moves points along their rays only
  const double band = 4.0 * h;
  const double geometric =
      edgeAngle (smooth (noisy, Scheme::taubin, Weighting::geometric, 10), clean, band);
  const double uniform =
      edgeAngle (smooth (noisy, Scheme::taubin, Weighting::uniform, 10), clean, band);
  RecordProperty ("noisy_angle", std::to_string (edgeAngle (*noisy, clean, band)));
  RecordProperty ("geometric_angle", std::to_string (geometric));
  RecordProperty ("uniform_angle", std::to_string (uniform));
  EXPECT_NEAR (geometric, 90.0, 5.0);
  EXPECT_LT (uniform, 80.0);
}

TEST (LaplacianSmoothing, SameResultForAnyThreadCount)
{
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  const Cloud::Ptr cloud = noisyScan (*sphere, 30000, 0.5);
  for (const Weighting weighting : {Weighting::uniform, Weighting::geometric}) {
    Cloud results[2];
    for (int t = 0; t < 2; ++t) {
      Smoothing smoothing;
      smoothing.setInputCloud (cloud);
      smoothing.setWeighting (weighting);
      smoothing.setNumberOfThreads (t == 0 ? 1 : 2);
      smoothing.process (results[t]);
    }
    for (std::size_t i = 0; i < cloud->size(); ++i)
      ASSERT_EQ (results[0][i].getVector3fMap(), results[1][i].getVector3fMap()) << i;
  }
}

TEST (LaplacianSmoothing, KeepsOrderOtherFieldsAndNaNPoints)
{
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZRGB>);
  std::mt19937 rng (5);
  std::normal_distribution<float> noise (0.0f, 0.003f);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      pcl::PointXYZRGB p;
      p.x = 0.01f * i, p.y = 0.01f * j, p.z = noise (rng);
      p.r = static_cast<std::uint8_t> (i), p.g = static_cast<std::uint8_t> (j), p.b = 7;
      cloud->push_back (p);
    }
  (*cloud)[100].x = std::numeric_limits<float>::quiet_NaN();
  pcl::LaplacianSmoothing<pcl::PointXYZRGB> smoothing;
  smoothing.setInputCloud (cloud);
  pcl::PointCloud<pcl::PointXYZRGB> out;
  smoothing.process (out);
  ASSERT_EQ (out.size(), cloud->size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ (out[i].rgba, (*cloud)[i].rgba);
    moved += (out[i].z != (*cloud)[i].z);
    if (i != 100)
      EXPECT_LT ((out[i].getVector3fMap() - (*cloud)[i].getVector3fMap()).norm(),
                 0.02f);
  }
  EXPECT_TRUE (std::isnan (out[100].x));
  EXPECT_EQ (out[100].y, (*cloud)[100].y);
  EXPECT_GT (moved, out.size() * 9 / 10);
}

TEST (LaplacianSmoothing, OnlyIndexedPointsMoveAndAreNeighbours)
{
  Cloud::Ptr cloud = noisyGrid (30, 0.01, 0.004f, 9);
  (*cloud)[0].z = 1000.0f; // outside the indices: must neither move nor pull anyone
  pcl::IndicesPtr indices (new pcl::Indices);
  for (int i = 1; i < static_cast<int> (cloud->size()); i += 1)
    if (i % 2 == 1 || i < 30)
      indices->push_back (i);
  Smoothing smoothing;
  smoothing.setInputCloud (cloud);
  smoothing.setIndices (indices);
  Cloud out;
  smoothing.process (out);
  ASSERT_EQ (out.size(), cloud->size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const bool member =
        std::find (indices->begin(), indices->end(), static_cast<int> (i)) !=
        indices->end();
    if (!member)
      EXPECT_EQ (out[i].z, (*cloud)[i].z) << i;
    else
      EXPECT_LT (std::abs (out[i].z), 0.05f) << i;
  }
}

TEST (LaplacianSmoothing, UtmOffsetGivesTheSameResult)
{
  // Grid steps of 1 are exact floats at 5e6 (float spacing 0.5 there), so both clouds
  // hold the same geometry.
  Cloud::Ptr near_grid = noisyGrid (40, 1.0, 0.4f, 4);
  Cloud::Ptr far_grid (new Cloud (*near_grid));
  for (auto& p : *far_grid)
    p.x += 5.0e6f, p.y += 5.0e6f;
  const Cloud a = smooth (near_grid, Scheme::taubin, Weighting::geometric, 5);
  const Cloud b = smooth (far_grid, Scheme::taubin, Weighting::geometric, 5);
  ASSERT_EQ (a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR (a[i].z, b[i].z, 1e-3f) << i;
}

TEST (LaplacianSmoothing, BadInputIsRefusedOrCopied)
{
  Smoothing smoothing;
  Cloud out;
  smoothing.setInputCloud (Cloud::Ptr (new Cloud));
  smoothing.process (out);
  EXPECT_TRUE (out.empty());

  Cloud::Ptr nan_cloud (new Cloud);
  for (int i = 0; i < 10; ++i)
    nan_cloud->push_back (pcl::PointXYZ (std::nanf (""), 0.0f, 0.0f));
  smoothing.setInputCloud (nan_cloud);
  smoothing.process (out);
  ASSERT_EQ (out.size(), 10u);
  EXPECT_TRUE (std::isnan (out[3].x));

  Cloud::Ptr tiny = fan_mesh_test::makeGrid (2, 2, 1.0); // fewer points than K
  tiny->push_back (pcl::PointXYZ (0.5f, 0.5f, 0.3f));
  smoothing.setInputCloud (tiny);
  smoothing.process (out);
  ASSERT_EQ (out.size(), 5u);
  for (const auto& p : out)
    EXPECT_TRUE (std::isfinite (p.x) && std::isfinite (p.z));

  Cloud::Ptr grid = fan_mesh_test::makeGrid (10, 10, 1.0);
  (*grid)[5].z = 0.7f;
  smoothing.setInputCloud (grid);
  smoothing.setIterations (0); // a copy
  smoothing.process (out);
  EXPECT_EQ (out[5].z, 0.7f);
  for (const auto& bad : std::vector<std::function<void (Smoothing&)>>{
           [] (Smoothing& s) { s.setKSearch (1); },
           [] (Smoothing& s) { s.setKSearch (100000); },
           [] (Smoothing& s) { s.setIterations (-1); },
           [] (Smoothing& s) { s.setLambda (0.0); },
           [] (Smoothing& s) { s.setLambda (std::nan ("")); },
           [] (Smoothing& s) { s.setMu (-0.1); },
           [] (Smoothing& s) { s.setNormalSigma (0.0); },
           [] (Smoothing& s) { s.setDistanceSigma (100.0); }}) {
    Smoothing refused;
    refused.setInputCloud (grid);
    bad (refused);
    refused.process (out);
    ASSERT_EQ (out.size(), grid->size()); // refused: the input, unchanged
    EXPECT_EQ (out[5].z, 0.7f);
  }
}

TEST (FanMeshReconstruction, SmoothingOptionMeshesTheSmoothedPositionsAtTheInputIndices)
{
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  const Cloud::Ptr noisy = noisyScan (*sphere, 20000, 0.5);
  (*noisy)[17].x = std::numeric_limits<float>::quiet_NaN();
  Smoothing::Ptr smoothing (new Smoothing);
  smoothing->setIterations (8);

  pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
  fan_mesh.setInputCloud (noisy);
  fan_mesh.setSmoothing (smoothing);
  pcl::PolygonMesh mesh;
  fan_mesh.reconstruct (mesh);
  EXPECT_EQ (smoothing->getInputCloud(), nullptr); // the caller's object is not changed

  // The same as smoothing first and meshing the smoothed cloud.
  smoothing->setInputCloud (noisy);
  const Cloud::Ptr smoothed (new Cloud);
  smoothing->process (*smoothed);
  const pcl::PolygonMesh reference = fan_mesh_test::reconstruct (smoothed);
  ASSERT_GT (mesh.polygons.size(), 30000u);
  ASSERT_EQ (mesh.polygons.size(), reference.polygons.size());
  for (std::size_t t = 0; t < mesh.polygons.size(); ++t)
    ASSERT_EQ (mesh.polygons[t].vertices, reference.polygons[t].vertices) << t;
  Cloud vertices;
  pcl::fromPCLPointCloud2 (mesh.cloud, vertices);
  ASSERT_EQ (vertices.size(), noisy->size());
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (i != 17)
      ASSERT_EQ (vertices[i].getVector3fMap(), (*smoothed)[i].getVector3fMap()) << i;

  // And closer to the sphere than the mesh of the noisy points.
  const double h = fan_mesh_test::spacingOf (*smoothed);
  const auto quality = [&] (const pcl::PolygonMesh& m) {
    return (fan_mesh_tools::evaluateAgainstShape (
        fan_mesh_tools::toTriangleSoup (m), *sphere, h, 50000));
  };
  const auto raw = quality (fan_mesh_test::reconstruct (noisy)), clean = quality (mesh);
  RecordProperty ("raw_accuracy_h", std::to_string (raw.accuracy_mean_h));
  RecordProperty ("smoothed_accuracy_h", std::to_string (clean.accuracy_mean_h));
  EXPECT_LT (clean.accuracy_mean_h, 0.5 * raw.accuracy_mean_h);
  fan_mesh.setSmoothing (nullptr);
  fan_mesh.reconstruct (mesh);
  pcl::fromPCLPointCloud2 (mesh.cloud, vertices);
  EXPECT_EQ (vertices[5].getVector3fMap(),
             (*noisy)[5].getVector3fMap()); // off again: the input positions
}
