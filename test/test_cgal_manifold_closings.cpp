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

#include "eval_cgal/intersecting_triangle_pairs.h"
#include "fan_mesh_test_support.h"

using namespace fan_mesh_test;

TEST (ManifoldClosings, SixViewScansCloseWithNoTrianglesCrossing)
{
  for (const ClosedShapeCase& s : closedShapes()) {
    SCOPED_TRACE (s.name);
    const ClosedShape r = meshClosedShape (*s.shape, 200);
    expectManifold (r.topology);
    EXPECT_EQ (r.topology.boundary_loops, 0u) << "watertight";
    EXPECT_GT (r.statistics.holes_filled, 0u);
    const fan_mesh_tools::TriangleSoup soup = fan_mesh_tools::toTriangleSoup (r.mesh);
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
