/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl::search::UniformGrid against pcl::search::KdTree (FLANN) on random, scan-like,
 * duplicated and NaN-riddled clouds, full and index subsets, UTM-like offsets and huge
 * outliers; bad input; a Fan-Meshes reconstruction through it.
 */

#include <pcl/common/point_tests.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/uniform_grid.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "eval/mesh_metrics.h"
#include "eval/scan_simulator.h"
#include "fan_mesh_test_support.h"
#include "search_test_support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace search_test;
using UniformGrid = pcl::search::UniformGrid<Point>;

/** \brief The grid equals KdTree for k-NN (k = 1, 8, 50, by point and by index) and
 * radius search (all, max_nn) on cloud (or cloud[indices]); radii in units of spacing
 * h. */
void
expectMatchesKdTree (const Cloud::ConstPtr& cloud,
                     const pcl::IndicesConstPtr& indices,
                     double h,
                     const std::string& name,
                     double cell_size = 0.0,
                     const std::vector<Point>& extra_queries = {})
{
  UniformGrid grid;
  grid.setCellSize (cell_size);
  grid.setInputCloud (cloud, indices);
  ASSERT_GT (grid.getEffectiveCellSize(), 0.0) << name;
  expectSameNeighboursAsKdTree (grid, cloud, indices, h, name, extra_queries);
}

double
spacing (const Cloud& cloud)
{
  return fan_mesh_tools::meanSpacing (cloud);
}

} // namespace

TEST (UniformGrid, EqualsKdTreeOnRandomCloud)
{
  const Cloud::Ptr cloud = randomCloud (5000, 1);
  expectMatchesKdTree (cloud, nullptr, spacing (*cloud), "random");
}

TEST (UniformGrid, EqualsKdTreeOnScanOfTorus)
{
  const Cloud::Ptr cloud = torusScan (30000);
  expectMatchesKdTree (cloud, nullptr, spacing (*cloud), "torus scan");
}

TEST (UniformGrid, EqualsKdTreeOnScanOfAxisAlignedBox)
{
  const Cloud::Ptr cloud = boxScan (20000);
  expectMatchesKdTree (cloud, nullptr, spacing (*cloud), "box scan");
}

TEST (UniformGrid, EqualsKdTreeWithDuplicatesAndNaNs)
{
  const Cloud::Ptr random = duplicatesAndNaNs (*randomCloud (4000, 2));
  expectMatchesKdTree (random, nullptr, spacing (*random), "random dup/NaN");
  const Cloud::Ptr torus = duplicatesAndNaNs (*torusScan (10000));
  expectMatchesKdTree (torus, nullptr, spacing (*torus), "torus dup/NaN");
}

TEST (UniformGrid, EqualsKdTreeOnIndexSubsets)
{
  const Cloud::Ptr random = duplicatesAndNaNs (*randomCloud (4000, 3));
  expectMatchesKdTree (random, subset (*random, 4), spacing (*random), "random subset");
  const Cloud::Ptr torus = torusScan (20000);
  expectMatchesKdTree (torus, subset (*torus, 5), spacing (*torus), "torus subset");
}

TEST (UniformGrid, AnyCellSizeGivesTheSameNeighbours)
{
  // Cells much smaller than the spacing (rings run out: the all-columns path) and much
  // larger.
  const Cloud::Ptr torus = torusScan (10000);
  const double h = spacing (*torus);
  for (const double cell : {0.05 * h, 0.5 * h, 7.0 * h, 100.0 * h})
    expectMatchesKdTree (
        torus, nullptr, h, "torus cell " + std::to_string (cell / h) + "h", cell);
}

TEST (UniformGrid, UtmOffsetGivesTheSameNeighboursAsTheCloudAtTheOrigin)
{
  // A torus of 100 m at UTM-like coordinates: the offset floats (ulp 0.5 m) and the
  // same floats moved to the origin (exact) have the same differences, hence the same
  // neighbours.
  const Cloud::Ptr base = torusScan (20000);
  Cloud::Ptr offset (new Cloud), local (new Cloud);
  for (const Point& p : *base) {
    const Point far (
        100.0f * p.x + 5.0e6f, 100.0f * p.y + 4.2e6f, 100.0f * p.z + 300.0f);
    offset->push_back (far);
    local->push_back (Point (far.x - 5.0e6f, far.y - 4.2e6f, far.z - 300.0f));
  }
  UniformGrid at_utm, at_origin;
  at_utm.setInputCloud (offset);
  at_origin.setInputCloud (local);
  KdTree kdtree;
  kdtree.setInputCloud (local);
  const std::vector<bool> allowed = allowedIndices (*local, nullptr);
  pcl::Indices utm_i, local_i, ref_i;
  std::vector<float> utm_d, local_d, ref_d;
  for (pcl::index_t i = 0; i < static_cast<pcl::index_t> (local->size()); i += 37) {
    for (const int k : {1, 8, 50}) {
      at_utm.nearestKSearch (i, k, utm_i, utm_d);
      at_origin.nearestKSearch (i, k, local_i, local_d);
      kdtree.nearestKSearch (i, k, ref_i, ref_d);
      expectSameNeighbours (
          *local, allowed, (*local)[i], ref_i, ref_d, local_i, local_d, true, "origin");
      expectSameNeighbours (
          *local, allowed, (*local)[i], local_i, local_d, utm_i, utm_d, true, "utm");
      ASSERT_EQ (utm_d, local_d) << "the same float differences, the same distances";
    }
  }
  expectMatchesKdTree (offset, nullptr, spacing (*local), "utm");
}

TEST (UniformGrid, HugeOutlierKeepsSmallCellsAndExactAnswers)
{
  const Cloud::Ptr cloud = torusScan (20000);
  const double h = spacing (*cloud);
  cloud->push_back (Point (1.0e6f, -1.0e6f, 1.0e6f));
  UniformGrid grid;
  grid.setInputCloud (cloud);
  EXPECT_LT (grid.getEffectiveCellSize(), 10.0 * h)
      << "the outlier does not blow up the cells";
  // Queries: cloud points, near the outlier, half way, beyond it.
  expectMatchesKdTree (cloud,
                       nullptr,
                       h,
                       "outlier",
                       0.0,
                       {Point (1.0e6f, -1.0e6f, 1.0e6f),
                        Point (1.0e6f + 3.0f, -1.0e6f, 1.0e6f),
                        Point (5.0e5f, -5.0e5f, 5.0e5f),
                        Point (-3.0e7f, 2.0e7f, 1.0e7f),
                        Point (1.0e15f, 0.0f, -1.0e15f)});
  pcl::Indices indices;
  std::vector<float> dists;
  ASSERT_EQ (grid.nearestKSearch (Point (2.0e6f, -2.0e6f, 2.0e6f), 1, indices, dists),
             1);
  EXPECT_EQ (indices[0], static_cast<pcl::index_t> (cloud->size() - 1));
  // Squared distances overflow (FLANN then returns index 0 three times at distance 0):
  // k distinct neighbours at infinity.
  ASSERT_EQ (grid.nearestKSearch (Point (1.0e30f, 0.0f, -1.0e30f), 3, indices, dists),
             3);
  EXPECT_EQ (std::set<pcl::index_t> (indices.cbegin(), indices.cend()).size(), 3u);
  EXPECT_EQ (
      std::count (dists.cbegin(), dists.cend(), std::numeric_limits<float>::infinity()),
      3);
}

TEST (UniformGrid, UnsortedRadiusSearchReturnsTheSameSet)
{
  const Cloud::Ptr cloud = torusScan (10000);
  UniformGrid grid (false);
  grid.setInputCloud (cloud);
  expectUnsortedRadiusSearchReturnsTheSameSet (grid, cloud, 4.0 * spacing (*cloud));
}

TEST (UniformGrid, LargeKUsesTheWholeCloudInOrder)
{
  UniformGrid grid;
  expectLargeKUsesTheWholeCloudInOrder (grid, {33, 64, 200});
}

TEST (UniformGrid, BadInputGivesNoNeighboursWithoutCrashing)
{
  UniformGrid grid;
  expectBadInputGivesNoNeighbours (grid);
  // A huge radius finds all 100 points of the random cloud left in place.
  pcl::Indices indices;
  std::vector<float> dists;
  EXPECT_EQ (grid.radiusSearch (Point (0.0f, 0.0f, 0.0f), 1e30, indices, dists), 100);
  // Bad cell sizes are refused.
  for (const double cell : {-1.0,
                            static_cast<double> (not_a_number),
                            std::numeric_limits<double>::infinity()}) {
    grid.setCellSize (cell);
    EXPECT_EQ (grid.getCellSize(), 0.0);
  }
}

TEST (UniformGrid, SinglePointAndAllEqualPoints)
{
  UniformGrid grid;
  expectSinglePointAndAllEqualPoints (grid);
}

TEST (UniformGrid, IsAPclSearchWithItsNameAndOtherPointTypes)
{
  expectAPclSearchWithItsNameAndOtherPointTypes<pcl::search::UniformGrid> (
      "UniformGrid");
}

TEST (UniformGrid, ConcurrentQueriesGiveTheSameResults)
{
  UniformGrid grid;
  expectConcurrentQueriesGiveTheSameResults (grid);
}

TEST (UniformGrid, FanMeshGivesTheSameTrianglesAsWithFlann)
{
  // As test_fan_mesh_search: a scan without exact distance ties.
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  const Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 6), 40000)));
  const pcl::PolygonMesh flann =
      fan_mesh_test::reconstruct (cloud, [] (fan_mesh_test::Reconstruction& r) {
        r.setSearchMethod (KdTree::Ptr (new KdTree));
      });
  const pcl::PolygonMesh grid =
      fan_mesh_test::reconstruct (cloud, [] (fan_mesh_test::Reconstruction& r) {
        r.setSearchMethod (UniformGrid::Ptr (new UniformGrid));
      });
  ASSERT_GT (flann.polygons.size(), cloud->size());
  EXPECT_EQ (fan_mesh_test::triangleSet (grid.polygons),
             fan_mesh_test::triangleSet (flann.polygons));
}

TEST (UniformGrid, AutomaticCellsOfParallelLinesHoldAboutTheTargetOccupancy)
{
  // 10 lines 1 apart, of 20,000 points each over a length of 1: the box's surface
  // estimate gives cells of hundreds of points of a line; the corrections bring them to
  // a few dozen (a cell side near 36 spacings along a line).
  pcl::PointCloud<Point>::Ptr cloud (new pcl::PointCloud<Point>);
  for (int line = 0; line < 10; ++line)
    for (int i = 0; i < 20000; ++i)
      cloud->push_back (Point (i / 20000.0f, static_cast<float> (line), 0.0f));
  UniformGrid grid;
  grid.setInputCloud (cloud);
  const double spacing = 1.0 / 20000.0;
  EXPECT_GT (grid.getEffectiveCellSize(), 36.0 * spacing / 2.5);
  EXPECT_LT (grid.getEffectiveCellSize(), 36.0 * spacing * 2.5);
}
