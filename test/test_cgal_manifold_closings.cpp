/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The manifold mesh's hole closings cross nothing: vertex-disjoint intersecting
 * triangle pairs by CGAL (eval_cgal/intersecting_triangle_pairs.h), on six-view scans
 * closed with holes of up to 200 edges (as test_manifold_mesh closes them) and on the
 * paper's horse, with the defaults, against its true mesh.
 * Built where CGAL is found; the horse skips with a message where its data is absent.
 */

#include <gtest/gtest.h>

#include "eval/scan_simulator.h"
#include "eval_cgal/intersecting_triangle_pairs.h"
#include "fan_mesh_test_support.h"

using namespace fan_mesh_test;

TEST (ManifoldClosings, SixViewScansCloseWithNoTrianglesCrossing)
{
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  const auto cube = fan_mesh_tools::makeBox (Eigen::Vector3d::Zero(),
                                             Eigen::Vector3d::Constant (1.0));
  const struct {
    const char* name;
    const fan_mesh_tools::Shape* shape;
  } shapes[] = {{"sphere", sphere.get()}, {"torus", torus.get()}, {"cube", cube.get()}};
  for (const auto& s : shapes) {
    SCOPED_TRACE (s.name);
    const Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (
        *s.shape, fan_mesh_tools::viewsAround (*s.shape, 6), 50000)));
    pcl::FanMeshStatistics statistics;
    const pcl::PolygonMesh mesh = reconstruct (
        cloud, [] (Reconstruction& r) { r.setMaximumHoleSize (200); }, &statistics);
    const fan_mesh_tools::TriangleSoup soup = fan_mesh_tools::toTriangleSoup (mesh);
    const auto topology = fan_mesh_tools::measureTopology (soup);
    expectManifold (topology);
    EXPECT_EQ (topology.boundary_loops, 0u) << "watertight";
    EXPECT_GT (statistics.holes_filled, 0u);
    EXPECT_EQ (fan_mesh_tools::countIntersectingTrianglePairs (soup).pairs, 0u);
  }
}

TEST (ManifoldClosings, HorseCrossesNoMoreThanItsTrueMesh)
{
  fan_mesh_tools::TriangleSoup ground_truth;
  const Cloud::Ptr cloud = horseOrSkip (&ground_truth);
  if (!cloud)
    GTEST_SKIP() << "horse.ply not found in " << FAN_MESH_SHARED_DATA_DIR;
  pcl::FanMeshStatistics statistics;
  const fan_mesh_tools::TriangleSoup soup =
      fan_mesh_tools::toTriangleSoup (reconstruct (cloud, {}, &statistics));
  const std::size_t truth =
      fan_mesh_tools::countIntersectingTrianglePairs (ground_truth).pairs;
  EXPECT_LE (fan_mesh_tools::countIntersectingTrianglePairs (soup).pairs, truth);
  EXPECT_LE (statistics.boundary_loops, 1u);
  EXPECT_GT (statistics.holes_filled, 0u);
}
