/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The streamed PLY writer of pcl_fan_mesh_tiles, on pieces that bring no triangle of a
 * kind (no inner, no seam or none at all).
 */

#include <pcl/io/ply_io.h>
#include <pcl/PolygonMesh.h>

#include <gtest/gtest.h>

#include "out_of_core/streamed_mesh_writer.h"

#include <filesystem>
#include <utility>
#include <vector>

TEST (StreamedMeshWriter, PiecesWithoutTrianglesOfAKindWriteAWholeFile)
{
  // Under UBSan this failed: an empty vector's null data() went to fwrite.
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / "fan_mesh_streamed_writer_test";
  std::filesystem::create_directories (folder);
  const std::filesystem::path path = folder / "pieces.ply";
  fan_mesh_tools::StreamedMeshWriter writer;
  ASSERT_TRUE (writer.open (path, 4, false));
  const std::vector<Eigen::Vector3f> points{
      {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {1.0f, 1.0f, 0.0f}};
  ASSERT_TRUE (writer.writePoints (points, {}));
  ASSERT_TRUE (writer.writePoints ({}, {})); // an empty block
  fan_mesh_tools::OutOfCoreReport report;
  ASSERT_TRUE (writer.pieceDone (0, fan_mesh_tools::PieceTriangles{}, report));
  fan_mesh_tools::PieceTriangles seam_only;
  seam_only.seam.push_back ({1, 3, 2});
  ASSERT_TRUE (writer.pieceDone (1, std::move (seam_only), report));
  ASSERT_TRUE (writer.close());

  pcl::PolygonMesh mesh;
  ASSERT_EQ (pcl::io::loadPLYFile (path.string(), mesh), 0);
  EXPECT_EQ (mesh.cloud.width * mesh.cloud.height, 4u);
  ASSERT_EQ (mesh.polygons.size(), 1u);
  EXPECT_EQ (mesh.polygons[0].vertices, (pcl::Indices{1, 3, 2}));
  EXPECT_EQ (report.seam_duplicates_removed, 0u);
  std::filesystem::remove_all (folder);
}
