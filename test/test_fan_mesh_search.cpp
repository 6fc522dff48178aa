/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * FanMeshReconstruction through any pcl::search::Search: the paper's sorted-axis search
 * (exact mode) gives the same mesh as FLANN, and the paper's window mode still meshes.
 */

#include <pcl/search/kdtree.h>
#include <pcl/search/sorted_axis.h>

#include <gtest/gtest.h>

#include "eval/scan_simulator.h"
#include "fan_mesh_test_support.h"

using namespace fan_mesh_test;

namespace {
Cloud::Ptr
torusScan ()
{
  // A scan without exact distance ties (a perfect grid has them, and then which of the
  // tied K-th neighbours a search returns is its own choice).
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  return (Cloud::Ptr (new Cloud (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 6), 40000))));
}
} // namespace

TEST (FanMeshSearch, SortedAxisExactGivesTheSameTrianglesAsFlann)
{
  const Cloud::Ptr cloud = torusScan();
  const pcl::PolygonMesh flann = reconstruct (cloud, [] (Reconstruction& r) {
    r.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (
        new pcl::search::KdTree<pcl::PointXYZ>));
  });
  const pcl::PolygonMesh sorted_axis = reconstruct (cloud, [] (Reconstruction& r) {
    r.setSearchMethod (pcl::search::SortedAxis<pcl::PointXYZ>::Ptr (
        new pcl::search::SortedAxis<pcl::PointXYZ>));
  });
  ASSERT_GT (flann.polygons.size(), cloud->size());
  EXPECT_EQ (triangleSet (sorted_axis.polygons), triangleSet (flann.polygons));
}

TEST (FanMeshSearch, SortedAxisPaperModeMeshesNearlyTheSame)
{
  const Cloud::Ptr cloud = torusScan();
  const pcl::PolygonMesh flann = reconstruct (cloud);
  pcl::search::SortedAxis<pcl::PointXYZ>::Ptr paper (
      new pcl::search::SortedAxis<pcl::PointXYZ>);
  paper->setMode (pcl::search::SortedAxis<pcl::PointXYZ>::Mode::paper);
  const pcl::PolygonMesh windowed =
      reconstruct (cloud, [&] (Reconstruction& r) { r.setSearchMethod (paper); });
  const auto a = triangleSet (flann.polygons), b = triangleSet (windowed.polygons);
  std::size_t common = 0;
  for (const auto& t : b)
    common += a.count (t);
  // Approximate neighbours change a few fans: at least 95 % of the triangles are the
  // same.
  EXPECT_GT (static_cast<double> (common) / static_cast<double> (a.size()), 0.95);
}

TEST (FanMeshSearch, UserSearchIsKeptAndReused)
{
  const Cloud::Ptr cloud = torusScan();
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree (new pcl::search::KdTree<pcl::PointXYZ>);
  Reconstruction r;
  r.setInputCloud (cloud);
  r.setSearchMethod (tree);
  pcl::PolygonMesh first, second;
  r.reconstruct (first);
  r.reconstruct (second);
  EXPECT_EQ (r.getSearchMethod(), tree) << "the user's search is not replaced";
  EXPECT_EQ (triangleSet (first.polygons), triangleSet (second.polygons));
  Reconstruction without;
  without.setInputCloud (cloud);
  without.reconstruct (first);
  EXPECT_FALSE (without.getSearchMethod())
      << "no search is stored when the user gave none";
}
