/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Near copies (a lidar's first and last returns off one spot): they take no part, so a
 * scan with a near copy beside every other point meshes as the scan alone, while a
 * scan without them keeps its mesh.
 */

#include <gtest/gtest.h>

#include "eval/scan_simulator.h"
#include "fan_mesh_test_support.h"

#include <random>
#include <set>

using namespace fan_mesh_test;

namespace {
const fan_mesh_tools::Shape&
sphere ()
{
  static const auto shape = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  return (*shape);
}

Cloud::Ptr
sphereScan (std::size_t points)
{
  return (Cloud::Ptr (new Cloud (fan_mesh_tools::scanToSize (
      sphere(), fan_mesh_tools::viewsAround (sphere(), 6), points))));
}

double
coverageOf (const pcl::PolygonMesh& mesh, const Cloud& cloud)
{
  return (
      fan_mesh_tools::evaluateAgainstShape (
          fan_mesh_tools::toTriangleSoup (mesh), sphere(), spacingOf (cloud), 100000)
          .coverage_01h_pct);
}
} // namespace

TEST (NearCopies, ANearCopyBesideEveryOtherPointTakesNoPart)
{
  // Every other point gets a second return 1 % of the spacing off it, appended after
  // the scan: those are near copies, and the mesh is the scan's own, as manifold and as
  // full.
  const Cloud::Ptr scan = sphereScan (20000);
  const double h = spacingOf (*scan);
  const Cloud::Ptr doubled (new Cloud (*scan));
  std::mt19937 random (7);
  std::normal_distribution<float> jitter (0.0f, 1.0f);
  std::size_t added = 0;
  for (std::size_t i = 0; i < scan->size(); i += 2, ++added) {
    Eigen::Vector3f offset (jitter (random), jitter (random), jitter (random));
    offset *= static_cast<float> (0.01 * h) / offset.norm();
    pcl::PointXYZ p = (*scan)[i];
    p.getVector3fMap() += offset;
    doubled->push_back (p);
  }
  pcl::FanMeshStatistics statistics, alone_statistics;
  const pcl::PolygonMesh mesh = reconstruct (doubled, {}, &statistics);
  const pcl::PolygonMesh alone = reconstruct (scan, {}, &alone_statistics);
  // The scan's own near copies (where its views overlap) may leave the second return
  // beside one of them as the point that takes part; no other is used.
  EXPECT_GE (statistics.near_copies, added);
  EXPECT_LE (statistics.near_copies, added + alone_statistics.near_copies);
  std::set<std::uint32_t> used_added;
  for (const pcl::Vertices& t : mesh.polygons)
    for (const std::uint32_t v : t.vertices)
      if (v >= scan->size())
        used_added.insert (v);
  EXPECT_LE (used_added.size(), alone_statistics.near_copies);
  expectManifold (
      fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (mesh)));
  EXPECT_NEAR (static_cast<double> (mesh.polygons.size()),
               static_cast<double> (alone.polygons.size()),
               0.01 * static_cast<double> (alone.polygons.size()));
  EXPECT_NEAR (coverageOf (mesh, *scan), coverageOf (alone, *scan), 0.3);
  // With the rule off they take part: the mesh uses them.
  pcl::FanMeshStatistics off;
  const pcl::PolygonMesh with_them = reconstruct (
      doubled, [] (Reconstruction& r) { r.setNearCopyRatio (0.0); }, &off);
  EXPECT_EQ (off.near_copies, 0u);
  bool uses = false;
  for (const pcl::Vertices& t : with_them.polygons)
    for (const std::uint32_t v : t.vertices)
      uses = uses || v >= scan->size();
  EXPECT_TRUE (uses);
}

TEST (NearCopies, AScanOfSixViewsKeepsItsCoverage)
{
  // Six overlapping views put a few points very near another: as near copies they cost
  // the scan no coverage (within 0.3 points of the mesh that keeps them).
  const Cloud::Ptr scan = sphereScan (60000);
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (scan, {}, &statistics);
  const pcl::PolygonMesh kept =
      reconstruct (scan, [] (Reconstruction& r) { r.setNearCopyRatio (0.0); });
  EXPECT_LT (statistics.near_copies, scan->size() / 100);
  EXPECT_NEAR (coverageOf (mesh, *scan), coverageOf (kept, *scan), 0.3);
  expectManifold (
      fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (mesh)));
}

TEST (NearCopies, SameForAnyThreadCount)
{
  const Cloud::Ptr scan = sphereScan (20000);
  const Cloud::Ptr doubled (new Cloud (*scan));
  for (std::size_t i = 0; i < scan->size(); i += 3) {
    pcl::PointXYZ p = (*scan)[i];
    p.z += 1e-4f;
    doubled->push_back (p);
  }
  std::vector<pcl::PolygonMesh> meshes;
  for (const unsigned int threads : {1u, 2u, 3u})
    meshes.push_back (reconstruct (
        doubled, [&] (Reconstruction& r) { r.setNumberOfThreads (threads); }));
  for (std::size_t m = 1; m < meshes.size(); ++m) {
    ASSERT_EQ (meshes[m].polygons.size(), meshes[0].polygons.size());
    for (std::size_t t = 0; t < meshes[0].polygons.size(); ++t)
      ASSERT_EQ (meshes[m].polygons[t].vertices, meshes[0].polygons[t].vertices);
  }
}
