/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The manifold mesh of the paper's horse (../shared/data/horse.ply) against its
 * ground truth, and Open3D's own manifold checks on it (Debian's python3-open3d). Each
 * skips with a message where its data or Open3D is absent.
 */

#include <pcl/io/ply_io.h>

#include <gtest/gtest.h>

#include "eval/mesh_topology.h"
#include "fan_mesh_test_support.h"

#include <filesystem>

using namespace fan_mesh_test;

TEST (ManifoldHorse, OneOrientedManifoldComponentWithTheTrueArea)
{
  fan_mesh_tools::TriangleSoup ground_truth;
  const Cloud::Ptr cloud = horseOrSkip (&ground_truth);
  if (!cloud)
    GTEST_SKIP() << "horse.ply not found in " << FAN_MESH_SHARED_DATA_DIR;
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (cloud, {}, &statistics);
  const fan_mesh_tools::TriangleSoup soup = fan_mesh_tools::toTriangleSoup (mesh);
  const auto topology = fan_mesh_tools::measureTopology (soup, ground_truth);
  const auto quality = fan_mesh_tools::evaluateAgainstMesh (soup, ground_truth);
  std::cout << "triangles " << mesh.polygons.size() << ", components "
            << topology.components << ", boundary loops " << topology.boundary_loops
            << ", area ratio " << topology.area_ratio << ", coverage@0.1h "
            << quality.coverage_01h_pct << " %, regular " << quality.regular_pct
            << " %, accuracy p99 " << quality.accuracy_p99_h << " h\n";
  expectManifold (topology);
  EXPECT_EQ (topology.components, 1u);
  EXPECT_LE (topology.boundary_loops, 1u) << "the loop around an ear's crest";
  EXPECT_GE (topology.area_ratio, 0.98);
  EXPECT_LE (topology.area_ratio, 1.02);
  EXPECT_GE (quality.coverage_01h_pct, 99.0);
  EXPECT_GE (quality.regular_pct, 91.5);
  EXPECT_LE (quality.accuracy_p99_h, 0.1);
  EXPECT_EQ (quality.duplicate_triangles, 0u);
  EXPECT_EQ (statistics.components, 1u);
}

TEST (ManifoldHorse, Open3DFindsItEdgeAndVertexManifoldAndOrientable)
{
  const Cloud::Ptr cloud = horseOrSkip (nullptr);
  if (!cloud)
    GTEST_SKIP() << "horse.ply not found in " << FAN_MESH_SHARED_DATA_DIR;
  if (commandOutput ("/usr/bin/python3 -c 'import open3d' 2>/dev/null && echo yes") !=
      "yes\n")
    GTEST_SKIP() << "/usr/bin/python3 has no open3d (Debian: apt-get install "
                    "python3-open3d)";
  const pcl::PolygonMesh mesh = reconstruct (cloud);
  const std::filesystem::path dir =
      std::filesystem::path (FAN_MESH_BINARY_DIR) / "test" / "open3d_horse";
  std::filesystem::create_directories (dir);
  const std::string file = (dir / "horse_manifold.ply").string();
  ASSERT_EQ (pcl::io::savePLYFileBinary (file, mesh), 0);
  const std::string out = commandOutput (
      "/usr/bin/python3 -c \"import open3d as o3d; m = o3d.io.read_triangle_mesh('" +
      file +
      "'); print(len(m.triangles), m.is_edge_manifold(allow_boundary_edges=True), "
      "m.is_vertex_manifold(), m.is_orientable())\" 2>/dev/null");
  std::cout << "Open3D: triangles, edge manifold, vertex manifold, orientable: " << out;
  EXPECT_EQ (out, std::to_string (mesh.polygons.size()) + " True True True\n");
}
