/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Points far out from the bulk of a cloud (a stray return) are meshed apart: one stray
 * point changes no triangle of the bulk, in the reconstruction and in the tiler, and a
 * far group gets the triangles it gets alone.
 */

#include <pcl/surface/fan_mesh/far_points.h>
#include <pcl/surface/fan_mesh_tiler.h>

#include <gtest/gtest.h>

#include "eval/scan_simulator.h"
#include "fan_mesh_test_support.h"

#include <cmath>
#include <limits>

using namespace fan_mesh_test;

namespace {
/** A six-view scan of a sphere of \a radius at \a center, of about \a points points. */
Cloud::Ptr
sphereScan (const Eigen::Vector3d& center, double radius, std::size_t points)
{
  const auto sphere = fan_mesh_tools::makeSphere (center, radius);
  return (Cloud::Ptr (new Cloud (fan_mesh_tools::scanToSize (
      *sphere, fan_mesh_tools::viewsAround (*sphere, 6), points))));
}

/** \a cloud with \a extra appended. */
Cloud::Ptr
withPoints (const Cloud& cloud, const Cloud& extra)
{
  Cloud::Ptr out (new Cloud (cloud));
  *out += extra;
  return (out);
}

/** The far-point rule of all of \a cloud's points. */
pcl::fan_mesh::FarPointRule
ruleOf (const Cloud& cloud)
{
  pcl::Indices all (cloud.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    all[i] = static_cast<pcl::index_t> (i);
  return (pcl::fan_mesh::farPointRule (pcl::fan_mesh::PointPositions (cloud), all));
}

const Cloud stray_point = [] {
  Cloud stray;
  stray.push_back (pcl::PointXYZ (1e9f, 1e9f, 1e9f));
  return (stray);
}();
} // namespace

TEST (FarPointRule, SeparatesOnlyAcrossAGapOfOverAThousandExtents)
{
  const Cloud::Ptr grid = makeGrid (50, 50, 0.02); // 1 x 1
  EXPECT_FALSE (ruleOf (*grid).separates());
  for (const float x : {500.0f, 2000.0f}) {
    Cloud lone;
    lone.push_back (pcl::PointXYZ (x, 0.5f, 0.0f));
    const auto rule = ruleOf (*withPoints (*grid, lone));
    SCOPED_TRACE (x);
    EXPECT_EQ (rule.separates(), x > 1100.0f);
    if (rule.separates()) {
      EXPECT_TRUE (rule.isFar (lone[0].getVector3fMap()));
      EXPECT_FALSE (rule.isFar (grid->back().getVector3fMap()));
      EXPECT_NEAR (rule.bulkUpper().x(), 0.98f, 1e-5f);
    }
  }
  // Points thinning out by factors of 2 leave no gap: none of them is far, however far
  // out the last one lies.
  Cloud spread;
  for (float x = 2.0f; x < 1e30f; x *= 2.0f)
    spread.push_back (pcl::PointXYZ (x, 0.0f, 0.0f));
  EXPECT_FALSE (ruleOf (*withPoints (*grid, spread)).separates());
}

TEST (FarPointRule, BoundsThatCannotHoldAFarPointNeedNoPass)
{
  const pcl::fan_mesh::FarPointRule rule (Eigen::Vector3d::Zero(),
                                          Eigen::Vector3d::Ones());
  EXPECT_FALSE (rule.canSeparate (Eigen::Vector3f::Constant (-1000.0f),
                                  Eigen::Vector3f::Constant (1000.0f)));
  EXPECT_TRUE (
      rule.canSeparate (Eigen::Vector3f::Zero(), Eigen::Vector3f::Constant (1e9f)));
  EXPECT_FALSE (pcl::fan_mesh::FarPointRule().canSeparate (
      Eigen::Vector3f::Zero(), Eigen::Vector3f::Constant (1e9f)));
}

TEST (FarPoints, OneStrayPointChangesNoTriangleInEitherOutput)
{
  const Cloud::Ptr sphere = sphereScan (Eigen::Vector3d::Zero(), 1.0, 20000);
  const Cloud::Ptr stray = withPoints (*sphere, stray_point);
  for (const bool fans : {false, true}) {
    SCOPED_TRACE (fans ? "fans" : "manifold");
    const auto configure =
        fans ? inFansMode() : std::function<void (Reconstruction&)>();
    pcl::FanMeshStatistics alone, with_stray;
    const auto reference =
        orderedTriangles (reconstruct (sphere, configure, &alone).polygons);
    ASSERT_GT (reference.size(), 20000u);
    EXPECT_EQ (orderedTriangles (reconstruct (stray, configure, &with_stray).polygons),
               reference);
    EXPECT_EQ (with_stray.far_points, 1u);
    EXPECT_EQ (with_stray.points, alone.points + 1);
    EXPECT_EQ (with_stray.centers, alone.centers);
    EXPECT_EQ (alone.far_points, 0u);
  }
}

TEST (FarPoints, SmoothedWithAStrayPointAsWithout)
{
  const Cloud::Ptr sphere = sphereScan (Eigen::Vector3d::Zero(), 1.0, 5000);
  const Cloud::Ptr stray = withPoints (*sphere, stray_point);
  const auto smoothAndMesh = [] (const Cloud::Ptr& input, pcl::PolygonMesh& mesh) {
    Reconstruction fan_mesh;
    fan_mesh.setSmoothing (pcl::make_shared<pcl::LaplacianSmoothing<pcl::PointXYZ>>());
    fan_mesh.setInputCloud (input);
    fan_mesh.reconstruct (mesh);
    return (fan_mesh.getSmoothedCloud());
  };
  pcl::PolygonMesh alone, with_stray;
  const auto smoothed_alone = smoothAndMesh (sphere, alone);
  const auto smoothed_stray = smoothAndMesh (stray, with_stray);
  ASSERT_FALSE (alone.polygons.empty());
  EXPECT_EQ (orderedTriangles (with_stray.polygons), orderedTriangles (alone.polygons));
  ASSERT_TRUE (smoothed_alone && smoothed_stray);
  ASSERT_EQ (smoothed_stray->size(), sphere->size() + 1);
  for (std::size_t i = 0; i < sphere->size(); ++i)
    EXPECT_TRUE (
        ((*smoothed_stray)[i].getArray3fMap() == (*smoothed_alone)[i].getArray3fMap())
            .all())
        << i;
  EXPECT_TRUE (
      (smoothed_stray->back().getArray3fMap() == stray_point[0].getArray3fMap()).all());
}

TEST (FarPoints, AFarGroupIsMeshedAsItIsAlone)
{
  // A sphere of 1 % of the points, 5,000 radii away from one of radius 0.1: far from
  // it, and meshed apart, as on its own.
  const Cloud::Ptr bulk = sphereScan (Eigen::Vector3d::Zero(), 0.1, 20000);
  const Cloud::Ptr group = sphereScan (Eigen::Vector3d (500.0, 0.0, 0.0), 1.0, 200);
  const Cloud::Ptr both = withPoints (*bulk, *group);
  pcl::FanMeshStatistics statistics;
  const auto triangles =
      orderedTriangles (reconstruct (both, {}, &statistics).polygons);
  EXPECT_EQ (statistics.far_points, group->size());
  auto expected = orderedTriangles (reconstruct (bulk).polygons);
  const auto group_alone = orderedTriangles (reconstruct (group).polygons);
  ASSERT_GT (group_alone.size(), 100u);
  for (auto t : group_alone) {
    for (pcl::index_t& i : t)
      i += static_cast<pcl::index_t> (bulk->size());
    expected.push_back (t);
  }
  EXPECT_EQ (triangles, expected);
}

TEST (FarPoints, TheTilerCutsAndMeshesTheBulkAsWithout)
{
  using Tiler = pcl::FanMeshTiler<pcl::PointXYZ>;
  const Cloud::Ptr sphere = sphereScan (Eigen::Vector3d::Zero(), 1.0, 20000);
  const auto tiled = [] (const Cloud::Ptr& cloud, Tiler::Statistics& statistics) {
    Tiler tiler;
    tiler.setInputCloud (cloud);
    tiler.setPointsPerTile (4000);
    pcl::PolygonMesh mesh;
    tiler.reconstruct (mesh);
    statistics = tiler.getStatistics();
    return (orderedTriangles (mesh.polygons));
  };
  Tiler::Statistics alone, with_stray;
  const auto reference = tiled (sphere, alone);
  ASSERT_GT (alone.pieces, 3u);
  EXPECT_EQ (tiled (withPoints (*sphere, stray_point), with_stray), reference);
  EXPECT_LE (with_stray.pieces, alone.pieces + 1); // the stray point's own tile
  EXPECT_EQ (with_stray.tile_size, alone.tile_size);
}

TEST (FarPoints, TheLowestFloatIsMeshedApartFromAParaboloid)
{
  // Found by fuzz_fan_mesh_reconstruction: a 24 x 24 paraboloid, a point beside it and
  // one at float's lowest. Before the far-point rule that point set the meshing scale,
  // under which the paraboloid's squared distances underflow to ties, and the run took
  // 20 to 35 s with the sanitizers in searchNeighbors (its removal of copies among tied
  // distances, each search widened to its limit). Now it is meshed apart: the
  // paraboloid gets the triangles and fans it gets alone.
  const Cloud::Ptr bulk (new Cloud);
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < 24; ++i) {
      const float u = i - 12.0f, v = j - 12.0f;
      bulk->push_back (pcl::PointXYZ (
          256.0f + i, 30.0f + j, -124.0f - 105.0f / 256.0f * (u * u + v * v)));
    }
  bulk->push_back (pcl::PointXYZ (256.0f, -70.0f, 0.0f));
  Cloud lowest;
  lowest.push_back (pcl::PointXYZ (std::numeric_limits<float>::lowest(),
                                   std::numeric_limits<float>::lowest(),
                                   std::numeric_limits<float>::lowest()));
  const auto configure = [] (Reconstruction& fan_mesh) {
    fan_mesh.setK (16);
    fan_mesh.setMaximumHoleSize (100);
  };
  pcl::FanMeshStatistics alone, with_lowest;
  const auto reference =
      orderedTriangles (reconstruct (bulk, configure, &alone).polygons);
  ASSERT_GT (reference.size(), 800u);
  EXPECT_EQ (
      orderedTriangles (
          reconstruct (withPoints (*bulk, lowest), configure, &with_lowest).polygons),
      reference);
  EXPECT_EQ (with_lowest.far_points, 1u);
  EXPECT_EQ (with_lowest.centers, alone.centers);
  EXPECT_EQ (with_lowest.fans_searched_far, alone.fans_searched_far);
}
