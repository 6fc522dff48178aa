/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Scans as sensors take them: outliers make no spikes (the triangle screen's edge
 * ratio), a range image is meshed by its image grid with no triangle across a depth
 * jump, the same for any thread count, and the screen's parameters are checked.
 */

#include <gtest/gtest.h>

#include "eval/mesh_topology.h"
#include "eval/range_camera.h"
#include "eval/scan_scenes.h"
#include "fan_mesh_test_support.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

using namespace fan_mesh_test;

namespace {
/** The longest edge of triangle \a t of \a cloud. */
double
longestEdge (const Cloud& cloud, const pcl::Vertices& t)
{
  double longest = 0.0;
  for (int c = 0; c < 3; ++c) {
    const auto& a = cloud[t.vertices[c]];
    const auto& b = cloud[t.vertices[(c + 1) % 3]];
    longest = std::max (
        longest,
        static_cast<double> ((a.getVector3fMap() - b.getVector3fMap()).norm()));
  }
  return (longest);
}

/** The box-before-wall range image (eval/scan_scenes.h) of width x height pixels. */
Cloud::Ptr
boxBeforeWall (int width, int height, double noise = 0.0)
{
  const fan_mesh_tools::Shape::ConstPtr scene = fan_mesh_tools::makeBoxBeforeWall();
  fan_mesh_tools::RangeCamera camera =
      fan_mesh_tools::boxBeforeWallCamera (width, height);
  camera.range_noise_sigma = noise;
  return (Cloud::Ptr (new Cloud (
      fan_mesh_tools::scanRangeImage (fan_mesh_tools::targetOf (*scene), camera))));
}

/** The triangles of \a mesh with corners on both the box (z < 1.5 m) and the wall. */
std::size_t
trianglesAcrossTheJump (const pcl::PolygonMesh& mesh, const Cloud& cloud)
{
  std::size_t across = 0;
  for (const pcl::Vertices& t : mesh.polygons) {
    bool near = false, far = false;
    for (const pcl::index_t v : t.vertices)
      (cloud[v].z < 1.5f ? near : far) = true;
    across += near && far;
  }
  return (across);
}
} // namespace

TEST (SensorScans, PlantedOutliersGetNoLongTriangle)
{
  // A 120 x 120 grid (spacing 1) with 40 outliers planted 20 to 60 spacings above it.
  Cloud::Ptr cloud = makeGrid (120, 120, 1.0, {}, 0.2);
  const std::size_t surface = cloud->size();
  std::mt19937 rng (3);
  std::uniform_real_distribution<float> across (5.0f, 115.0f), up (20.0f, 60.0f);
  for (int i = 0; i < 40; ++i)
    cloud->push_back (pcl::PointXYZ (across (rng), across (rng), up (rng)));
  for (const bool fans : {false, true}) {
    SCOPED_TRACE (fans ? "fans" : "manifold");
    pcl::FanMeshStatistics statistics, plain;
    const auto mode = [&] (Reconstruction& r) {
      if (fans)
        r.setOutputMode (Reconstruction::OutputMode::fans);
    };
    const pcl::PolygonMesh mesh = reconstruct (cloud, mode, &statistics);
    // No triangle joins an outlier to the surface, and none of the surface's reaches
    // an outlier's height (outliers far from each other and from the surface may still
    // form triangles of their own in fans mode, which the manifold mode removes as
    // slivers).
    const auto surfaceSpikes = [&] (const pcl::PolygonMesh& m, double& longest) {
      std::size_t joined = 0;
      longest = 0.0;
      for (const pcl::Vertices& t : m.polygons) {
        const std::size_t outliers =
            std::count_if (t.vertices.begin(), t.vertices.end(), [&] (pcl::index_t v) {
              return (static_cast<std::size_t> (v) >= surface);
            });
        joined += outliers > 0 && outliers < 3;
        if (outliers == 0)
          longest = std::max (longest, longestEdge (*cloud, t));
      }
      return (joined);
    };
    double longest = 0.0;
    EXPECT_EQ (surfaceSpikes (mesh, longest), 0u);
    EXPECT_LT (longest, 20.0); // below the lowest outlier
    if (!fans)
      for (const pcl::Vertices& t : mesh.polygons)
        for (const pcl::index_t v : t.vertices)
          EXPECT_LT (static_cast<std::size_t> (v), surface);
    // Without the screen the outliers do make spikes: the test sees them.
    const pcl::PolygonMesh spiked = reconstruct (
        cloud,
        [&] (Reconstruction& r) {
          mode (r);
          r.setMaximumEdgeRatio (0.0);
        },
        &plain);
    double spiked_longest = 0.0;
    if (fans)
      EXPECT_GT (surfaceSpikes (spiked, spiked_longest), 0u);
    EXPECT_GT (statistics.spikes_removed, 0u);
    EXPECT_EQ (plain.spikes_removed, 0u);
  }
}

TEST (SensorScans, TheScreenKeepsAPlainScanWhole)
{
  // No triangle of a jittered grid is a spike; the planar patch stays one component.
  const Cloud::Ptr cloud = makeGrid (60, 60, 1.0, {}, 0.3);
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (cloud, {}, &statistics);
  EXPECT_EQ (statistics.spikes_removed, 0u);
  EXPECT_EQ (statistics.veils_removed, 0u); // no sensor: no veil rule
  const auto topology =
      fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (mesh));
  EXPECT_EQ (topology.components, 1u);
  EXPECT_GT (static_cast<double> (topology.used_vertices), 0.998 * cloud->size());
}

TEST (SensorScans, BoxBeforeWallGetsNoTriangleBetweenThem)
{
  const Cloud::Ptr frame = boxBeforeWall (320, 240, 0.001);
  ASSERT_TRUE (frame->isOrganized());
  // The image grid (default for a range image), and the walk with a grid search:
  // neither bridges box and wall, and both give a manifold mesh facing the sensor.
  for (const bool image_grid : {true, false}) {
    SCOPED_TRACE (image_grid ? "image grid" : "uniform grid");
    pcl::FanMeshStatistics statistics;
    const pcl::PolygonMesh mesh = reconstruct (
        frame,
        [&] (Reconstruction& r) { r.setUseImageGrid (image_grid); },
        &statistics);
    ASSERT_GT (mesh.polygons.size(), 10000u);
    EXPECT_EQ (trianglesAcrossTheJump (mesh, *frame), 0u);
    const auto topology =
        fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (mesh));
    EXPECT_EQ (topology.nonmanifold_edge_pct, 0.0);
    EXPECT_EQ (topology.nonmanifold_vertex_pct, 0.0);
    EXPECT_EQ (topology.inconsistent_edge_pct, 0.0);
    // Facing the sensor at the origin: the normals point back along the rays.
    std::size_t facing = 0;
    for (const pcl::Vertices& t : mesh.polygons) {
      const Eigen::Vector3f a = (*frame)[t.vertices[0]].getVector3fMap();
      const Eigen::Vector3f b = (*frame)[t.vertices[1]].getVector3fMap();
      const Eigen::Vector3f c = (*frame)[t.vertices[2]].getVector3fMap();
      facing += (b - a).cross (c - a).dot (a) < 0.0f;
    }
    EXPECT_GT (static_cast<double> (facing), 0.99 * mesh.polygons.size());
  }
}

TEST (SensorScans, ImageGridMeshesEveryPixelOfAPlane)
{
  // A 64 x 48 range image of a plane seen head on: every pixel in the mesh, one
  // component, one border loop.
  Cloud::Ptr frame (new Cloud (64, 48));
  for (int r = 0; r < 48; ++r)
    for (int c = 0; c < 64; ++c)
      (*frame) (c, r) = pcl::PointXYZ (static_cast<float> (c - 32) / 500.0f,
                                       static_cast<float> (r - 24) / 500.0f,
                                       1.0f);
  ASSERT_TRUE (frame->isOrganized());
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (frame, {}, &statistics);
  const auto topology =
      fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (mesh));
  EXPECT_EQ (topology.used_vertices, frame->size());
  EXPECT_EQ (topology.components, 1u);
  EXPECT_EQ (topology.boundary_loops, 1u);
  EXPECT_EQ (topology.nonmanifold_vertex_pct, 0.0);
  // The fans of the even pixels tile the image: two triangles a square, none refused.
  EXPECT_EQ (mesh.polygons.size(), 2u * 63u * 47u);
  EXPECT_EQ (statistics.centers, 32u * 24u);
  EXPECT_EQ (statistics.refused_overlap + statistics.refused_edge, 0u);
}

TEST (SensorScans, ACloudWhoseLayoutDoesNotFitItsSizeIsMeshedByTheWalk)
{
  // height > 1 but width x height != size (a cloud resized by hand): no image grid, and
  // no read beyond the points.
  Cloud::Ptr frame = boxBeforeWall (64, 48);
  frame->resize (64 * 40); // keeps width 64 and height 1: a flat cloud again
  frame->height = 48;      // claims 48 rows of 64
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (frame, {}, &statistics);
  EXPECT_FALSE (mesh.polygons.empty());
  EXPECT_GT (statistics.fans_boundary + statistics.fans_dropped,
             0u); // the walk's figures
  // The mesh's cloud holds what it claims: flat, every point (PCL's conversion kept the
  // 64 x 48 layout over 64 x 40 points' data, and asserts in a Debug build).
  EXPECT_EQ (mesh.cloud.width, 64u * 40u);
  EXPECT_EQ (mesh.cloud.height, 1u);
  EXPECT_EQ (mesh.cloud.data.size(),
             std::size_t{mesh.cloud.width} * mesh.cloud.height * mesh.cloud.point_step);
}

TEST (SensorScans, ImageGridGivesTheSameTrianglesForAnyThreadCount)
{
  const Cloud::Ptr frame = boxBeforeWall (200, 150, 0.002);
  std::vector<std::vector<pcl::Vertices>> meshes;
  for (const unsigned int threads : {1u, 2u, 3u}) {
    const pcl::PolygonMesh mesh = reconstruct (
        frame, [&] (Reconstruction& r) { r.setNumberOfThreads (threads); });
    meshes.push_back (mesh.polygons);
  }
  ASSERT_GT (meshes[0].size(), 1000u);
  for (std::size_t i = 1; i < meshes.size(); ++i)
    EXPECT_EQ (orderedTriangles (meshes[i]), orderedTriangles (meshes[0]));
}

TEST (SensorScans, ScreenParametersOutOfRangeAreRefused)
{
  const Cloud::Ptr cloud = makeGrid (20, 20, 1.0);
  for (const double ratio : {0.5, 101.0, -1.0, std::nan ("")}) {
    SCOPED_TRACE (ratio);
    EXPECT_TRUE (reconstruct (cloud, [&] (Reconstruction& r) {
                   r.setMaximumEdgeRatio (ratio);
                 }).polygons.empty());
  }
  for (const double angle : {-0.1, 1.6, std::nan ("")}) {
    SCOPED_TRACE (angle);
    EXPECT_TRUE (reconstruct (cloud, [&] (Reconstruction& r) {
                   r.setMaximumViewAngle (angle);
                 }).polygons.empty());
  }
  EXPECT_FALSE (reconstruct (cloud, [] (Reconstruction& r) {
                  r.setMaximumEdgeRatio (0.0);
                  r.setMaximumViewAngle (M_PI / 2.0);
                }).polygons.empty());
}
