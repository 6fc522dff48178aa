/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * FanMeshReconstruction through any pcl::search::Search: the paper's sorted-axis search
 * (exact mode) gives the same mesh as FLANN, every exact search gives the same mesh on
 * a quantized cloud full of equal distances, and the paper's window mode still meshes.
 */

#include <pcl/io/pcd_io.h>
#include <pcl/search/brute_force.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/octree.h>
#include <pcl/search/sorted_axis.h>
#include <pcl/search/uniform_grid.h>

#include <gtest/gtest.h>

#include "eval/scan_simulator.h"
#include "fan_mesh_test_support.h"

using namespace fan_mesh_test;

namespace {
Cloud::Ptr
torusScan (std::size_t points = 40000)
{
  // A scan without exact distance ties (a perfect grid has them, and then which of the
  // tied K-th neighbours a search returns is its own choice).
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  return (Cloud::Ptr (new Cloud (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 6), points))));
}
/** A torus scan on an integer grid (a spacing of about 2.8 units): quantized
 * coordinates, as depth sensors give, with many neighbours at equal distances. */
Cloud::Ptr
quantizedScan ()
{
  Cloud::Ptr cloud = torusScan (12000);
  for (auto& p : cloud->points)
    p.getVector3fMap() = (p.getVector3fMap() * 83.0f).array().round().matrix();
  return (cloud);
}

/** The exact searches a user may set, by name. */
std::vector<std::pair<std::string, pcl::search::Search<pcl::PointXYZ>::Ptr>>
exactSearches ()
{
  using Point = pcl::PointXYZ;
  return {{"UniformGrid", pcl::make_shared<pcl::search::UniformGrid<Point>>()},
          {"KdTree (FLANN)", pcl::make_shared<pcl::search::KdTree<Point>>()},
          {"SortedAxis", pcl::make_shared<pcl::search::SortedAxis<Point>>()},
          {"Octree", pcl::make_shared<pcl::search::Octree<Point>> (4.0)},
          {"BruteForce", pcl::make_shared<pcl::search::BruteForce<Point>>()}};
}

/** How many neighbours of the cloud's points are tied with their 8-th nearest: the test
 * means something only when there are many. */
std::size_t
tiesAtEighth (const Cloud& cloud)
{
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud (pcl::make_shared<Cloud> (cloud));
  std::size_t ties = 0;
  pcl::Indices found;
  std::vector<float> sqr;
  for (const auto& p : cloud.points) {
    tree.nearestKSearch (p, 10, found, sqr);
    ties += sqr.size() == 10 && sqr[8] == sqr[9];
  }
  return (ties);
}
} // namespace

TEST (FanMeshSearch, EveryExactSearchGivesTheSameTrianglesOnAQuantizedCloud)
{
  const Cloud::Ptr cloud = quantizedScan();
  ASSERT_GT (tiesAtEighth (*cloud), cloud->size() / 10)
      << "the cloud has too few equal distances to test how ties are broken";
  for (const bool smoothing : {false, true}) {
    std::vector<std::array<pcl::index_t, 3>> first; // in order, as oriented
    for (const auto& [name, search] : exactSearches()) {
      const pcl::PolygonMesh mesh = reconstruct (cloud, [&] (Reconstruction& r) {
        r.setSearchMethod (search);
        if (smoothing) {
          auto smoother = pcl::make_shared<Reconstruction::Smoothing>();
          smoother->setSearchMethod (search);
          r.setSmoothing (smoother);
        }
      });
      ASSERT_GT (mesh.polygons.size(), cloud->size()) << name;
      const auto triangles = orderedTriangles (mesh.polygons);
      if (first.empty())
        first = triangles;
      else
        EXPECT_TRUE (triangles == first)
            << triangles.size() << " triangles against " << first.size() << ", " << name
            << " differs from UniformGrid, smoothing " << smoothing;
    }
  }
}

TEST (FanMeshSearch, EveryExactSearchGivesTheSameTrianglesOnARealKinectFrame)
{
  // Quantized depth: the sensor's own equal distances.
  const std::string path =
      std::string (FAN_MESH_SHARED_DATA_DIR) + "/real/kinect_objects.pcd";
  Cloud::Ptr cloud (new Cloud);
  if (pcl::io::loadPCDFile (path, *cloud) < 0)
    GTEST_SKIP() << path
                 << " is absent (the shared data sits beside the checkout in CI)";
  std::vector<std::array<pcl::index_t, 3>> first;
  for (const auto& [name, search] : exactSearches()) {
    if (name == "Octree" || name == "BruteForce")
      continue; // slow on 200k points, and compared above
    const pcl::PolygonMesh mesh =
        reconstruct (cloud, [&] (Reconstruction& r) { r.setSearchMethod (search); });
    const auto triangles = orderedTriangles (mesh.polygons);
    ASSERT_GT (triangles.size(), 100000u) << name;
    if (first.empty())
      first = triangles;
    else
      EXPECT_TRUE (triangles == first)
          << triangles.size() << " triangles against " << first.size() << ", " << name;
  }
}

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
