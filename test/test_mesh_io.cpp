/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Cloud loading and atomic mesh saving of the tools.
 */

#include "mesh_io.h"

#include <pcl/conversions.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace
{
  std::string
  scratch (const std::string& name)
  {
    const auto folder = std::filesystem::temp_directory_path () / "fan_mesh_io_test";
    std::filesystem::create_directories (folder);
    return ((folder / name).string ());
  }

  void
  write (const std::string& path, const std::string& text)
  {
    std::ofstream (path) << text;
  }
} // namespace

TEST (MeshIo, LoadsDoubleCoordinatePly)
{
  const std::string path = scratch ("double.ply");
  write (path, "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
               "end_header\n1.5 -2.25 3\n4 5 6.5\n-7 8 9\n");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  ASSERT_TRUE (fan_mesh_tools::loadCloud (path, cloud, error)) << error;
  ASSERT_EQ (cloud.size (), 3u);
  EXPECT_FLOAT_EQ (cloud[0].y, -2.25f);
  EXPECT_FLOAT_EQ (cloud[1].z, 6.5f);
  EXPECT_FLOAT_EQ (cloud[2].x, -7.0f);
}

TEST (MeshIo, LoadsXyzTextAndRejectsMalformedLines)
{
  const std::string good = scratch ("good.xyz"), bad = scratch ("bad.xyz");
  write (good, "# comment\n0 0 0\n1 2 3 0.5 0.5 0.5\n");
  write (bad, "0 0 0\n1 two 3\n");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  ASSERT_TRUE (fan_mesh_tools::loadCloud (good, cloud, error)) << error;
  EXPECT_EQ (cloud.size (), 2u);
  EXPECT_FALSE (fan_mesh_tools::loadCloud (bad, cloud, error));
  EXPECT_NE (error.find ("line 2"), std::string::npos) << error;
}

TEST (MeshIo, MissingCorruptAndUnsupportedFilesAreErrors)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  EXPECT_FALSE (fan_mesh_tools::loadCloud (scratch ("absent.pcd"), cloud, error));
  const std::string corrupt_ply = scratch ("corrupt.ply"), corrupt_pcd = scratch ("corrupt.pcd"), odd = scratch ("cloud.las");
  write (corrupt_ply, "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\nend_header\n\x01\x02");
  write (corrupt_pcd, "# .PCD v0.7\nFIELDS x y\nnonsense\n");
  write (odd, "0 0 0\n");
  error.clear ();
  EXPECT_FALSE (fan_mesh_tools::loadCloud (corrupt_ply, cloud, error));
  EXPECT_FALSE (error.empty ());
  EXPECT_FALSE (fan_mesh_tools::loadCloud (corrupt_pcd, cloud, error));
  EXPECT_FALSE (fan_mesh_tools::loadCloud (odd, cloud, error));
  EXPECT_NE (error.find ("unsupported"), std::string::npos) << error;
}

TEST (MeshIo, SavesAtomicallyAndRefusesBadTargets)
{
  pcl::PointCloud<pcl::PointXYZ> points;
  points.push_back (pcl::PointXYZ (0, 0, 0));
  points.push_back (pcl::PointXYZ (1, 0, 0));
  points.push_back (pcl::PointXYZ (0, 1, 0));
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2 (points, mesh.cloud);
  pcl::Vertices t;
  t.vertices = {0, 1, 2};
  mesh.polygons.push_back (t);
  std::string error;
  for (const std::string ext : {"ply", "vtk", "obj", "stl"})
  {
    const std::string path = scratch ("mesh." + ext);
    std::filesystem::remove (path);
    EXPECT_TRUE (fan_mesh_tools::saveMesh (path, mesh, false, error)) << ext << ": " << error;
    EXPECT_GT (std::filesystem::file_size (path), 0u) << ext;
  }
  const std::string folder = std::filesystem::path (scratch ("x")).parent_path ().string ();
  for (const auto& entry : std::filesystem::directory_iterator (folder))
    EXPECT_EQ (entry.path ().filename ().string ().find (".tmp"), std::string::npos) << "temporary left: " << entry.path ();
  EXPECT_FALSE (fan_mesh_tools::saveMesh (scratch ("mesh.xyz"), mesh, false, error));
  EXPECT_FALSE (fan_mesh_tools::saveMesh ("/nonexistent-folder/mesh.ply", mesh, false, error));
  EXPECT_FALSE (std::filesystem::exists ("/nonexistent-folder/mesh.ply"));
}
