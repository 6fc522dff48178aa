/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Clouds far from unit scale: a power of two changes no triangle, the output keeps the
 * user's coordinates, and a span beyond float's range is refused, not mis-meshed.
 */

#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/laplacian_smoothing.h>
#include <pcl/conversions.h>

#include <gtest/gtest.h>

#include "eval/range_camera.h"
#include "eval/scan_scenes.h"
#include "fan_mesh_test_support.h"

#include <algorithm>
#include <cmath>

using namespace fan_mesh_test;

namespace {
/** \a cloud times \a scale. */
Cloud::Ptr
scaled (const Cloud& cloud, double scale)
{
  Cloud::Ptr out (new Cloud (cloud));
  for (pcl::PointXYZ& p : *out)
    p.getArray3fMap() *= static_cast<float> (scale);
  out->sensor_origin_.head<3>() *= static_cast<float> (scale);
  return (out);
}

/** A jittered, bumpy 40 x 40 grid of spacing 1. */
Cloud::Ptr
bumpyGrid ()
{
  Cloud::Ptr cloud = makeGrid (40, 40, 1.0, {}, 0.25);
  for (pcl::PointXYZ& p : *cloud)
    p.z = 0.3f * std::sin (0.4f * p.x) * std::cos (0.3f * p.y);
  return (cloud);
}
} // namespace

TEST (ExtremeScales, AnyPowerOfTwoChangesNoTriangle)
{
  // Spans from 40 * 2^-100 = 3e-29 to 40 * 2^100 = 5e31: beyond 2^-20 and 2^40 the
  // cloud is meshed at a power of two of its scale, exactly.
  const Cloud::Ptr cloud = bumpyGrid();
  const auto reference = orderedTriangles (reconstruct (cloud).polygons);
  ASSERT_GT (reference.size(), 2000u);
  for (const int exponent : {-100, -60, -20, 20, 60, 100}) {
    SCOPED_TRACE (exponent);
    EXPECT_EQ (orderedTriangles (
                   reconstruct (scaled (*cloud, std::ldexp (1.0, exponent))).polygons),
               reference);
  }
}

TEST (ExtremeScales, SmoothedAndMeshedAtAnyScaleInTheUsersCoordinates)
{
  // Smoothed and meshed at 2^-100 as at 1: the same triangles, and the smoothed cloud
  // and the mesh's cloud in the user's scale.
  const Cloud::Ptr cloud = bumpyGrid();
  const double scale = std::ldexp (1.0, -100);
  const auto smoothAndMesh = [] (const Cloud::Ptr& input, pcl::PolygonMesh& mesh) {
    Reconstruction fan_mesh;
    fan_mesh.setSmoothing (pcl::make_shared<pcl::LaplacianSmoothing<pcl::PointXYZ>>());
    fan_mesh.getSmoothing()->setIterations (2);
    fan_mesh.setInputCloud (input);
    fan_mesh.reconstruct (mesh);
    return (fan_mesh.getSmoothedCloud());
  };
  pcl::PolygonMesh unit, tiny;
  const auto unit_smoothed = smoothAndMesh (cloud, unit);
  const auto tiny_smoothed = smoothAndMesh (scaled (*cloud, scale), tiny);
  ASSERT_FALSE (unit.polygons.empty());
  EXPECT_EQ (orderedTriangles (tiny.polygons), orderedTriangles (unit.polygons));
  ASSERT_TRUE (unit_smoothed && tiny_smoothed);
  ASSERT_EQ (tiny_smoothed->size(), unit_smoothed->size());
  Cloud written;
  pcl::fromPCLPointCloud2 (tiny.cloud, written);
  ASSERT_EQ (written.size(), cloud->size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const Eigen::Array3f expected =
        (*unit_smoothed)[i].getArray3fMap() * static_cast<float> (scale);
    EXPECT_TRUE (((*tiny_smoothed)[i].getArray3fMap() == expected).all()) << i;
    EXPECT_TRUE ((written[i].getArray3fMap() == expected).all()) << i;
  }
}

TEST (ExtremeScales, SmoothedAlongEachPointsOwnRayAtAnyScale)
{
  // Points with their own viewpoints (two views, above either side of the grid),
  // smoothed along their rays inside the reconstruction: at 2^-100 the viewpoints are
  // scaled with the points, so the smoothed cloud is the one at 1, scaled.
  using ViewCloud = pcl::PointCloud<pcl::PointWithViewpoint>;
  const Cloud::Ptr grid = bumpyGrid();
  const auto withViews = [&] (double scale) {
    ViewCloud::Ptr cloud (new ViewCloud);
    for (std::size_t i = 0; i < grid->size(); ++i) {
      const Eigen::Vector3f p = (*grid)[i].getVector3fMap(),
                            view (i % 2 ? -20.0f : 60.0f, 20.0f, 30.0f);
      const auto s = static_cast<float> (scale);
      cloud->push_back (pcl::PointWithViewpoint (
          s * p.x(), s * p.y(), s * p.z(), s * view.x(), s * view.y(), s * view.z()));
    }
    return (cloud);
  };
  const auto smoothed = [] (const ViewCloud::Ptr& input) {
    pcl::FanMeshReconstruction<pcl::PointWithViewpoint> fan_mesh;
    fan_mesh.setSmoothing (
        pcl::make_shared<pcl::LaplacianSmoothing<pcl::PointWithViewpoint>>());
    fan_mesh.getSmoothing()->setIterations (2);
    fan_mesh.getSmoothing()->setAlongViewingRays (true);
    fan_mesh.setInputCloud (input);
    pcl::PolygonMesh mesh;
    fan_mesh.reconstruct (mesh);
    EXPECT_FALSE (mesh.polygons.empty());
    return (fan_mesh.getSmoothedCloud());
  };
  const double scale = std::ldexp (1.0, -100);
  const ViewCloud::Ptr unit_input = withViews (1.0);
  const auto unit = smoothed (unit_input);
  const auto tiny = smoothed (withViews (scale));
  ASSERT_TRUE (unit && tiny);
  ASSERT_EQ (tiny->size(), unit->size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < unit->size(); ++i) {
    const Eigen::Array3f expected =
        (*unit)[i].getArray3fMap() * static_cast<float> (scale);
    EXPECT_TRUE (((*tiny)[i].getArray3fMap() == expected).all()) << i;
    moved += (*unit)[i].getVector3fMap() != (*unit_input)[i].getVector3fMap();
  }
  EXPECT_GT (moved, unit->size() / 2);
}

TEST (ExtremeScales, ARangeImageSeenFromAwayFromTheOriginAtAnyScale)
{
  // The sensor's rules (the image grid's depth rule, facing the sensor) see the sensor
  // where the points are meshed: the box before a wall, moved away from the origin
  // with its sensor, gives the same triangles at 2^-60 and 2^60 as at 1.
  const fan_mesh_tools::Shape::ConstPtr scene = fan_mesh_tools::makeBoxBeforeWall();
  Cloud::Ptr frame (new Cloud (
      fan_mesh_tools::scanRangeImage (fan_mesh_tools::targetOf (*scene),
                                      fan_mesh_tools::boxBeforeWallCamera (80, 60))));
  const Eigen::Vector3f offset (3.0f, -2.0f, 5.0f);
  for (pcl::PointXYZ& p : *frame)
    p.getVector3fMap() += offset;
  frame->sensor_origin_.head<3>() += offset;
  ASSERT_TRUE (frame->isOrganized());
  for (const bool fans : {false, true}) {
    SCOPED_TRACE (fans ? "fans" : "manifold");
    const auto mode = [&] (Reconstruction& r) {
      if (fans)
        r.setOutputMode (Reconstruction::OutputMode::fans);
    };
    const auto reference = orderedTriangles (reconstruct (frame, mode).polygons);
    ASSERT_GT (reference.size(), 1000u);
    for (const int exponent : {-60, 60}) {
      SCOPED_TRACE (exponent);
      EXPECT_EQ (
          orderedTriangles (
              reconstruct (scaled (*frame, std::ldexp (1.0, exponent)), mode).polygons),
          reference);
    }
  }
}

TEST (ExtremeScales, SpansBeyondFloatAreRefused)
{
  Cloud::Ptr cloud = bumpyGrid();
  (*cloud)[0].x = -3e38f;
  (*cloud)[1].x = 3e38f;
  pcl::FanMeshStatistics statistics;
  EXPECT_TRUE (reconstruct (cloud, {}, &statistics).polygons.empty());
  EXPECT_EQ (statistics.points, 0u);
}
