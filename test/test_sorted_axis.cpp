/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl::search::SortedAxis: exact mode against pcl::search::KdTree (FLANN) on random,
 * scan-like, duplicated and NaN-riddled clouds, full and index subsets; the paper
 * mode's recall; bad input.
 */

#include <pcl/common/point_tests.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/sorted_axis.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "eval/scan_simulator.h"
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
using SortedAxis = pcl::search::SortedAxis<Point>;

/** \brief Exact mode equals KdTree for k-NN (k = 1, 8, 50, by point and by index) and
 * radius search (all, max_nn, sorted and not) on cloud (or cloud[indices]). */
void
expectExactMatchesKdTree (const Cloud::ConstPtr& cloud,
                          const pcl::IndicesConstPtr& indices,
                          const std::string& name)
{
  SortedAxis sorted_axis;
  sorted_axis.setInputCloud (cloud, indices);
  const float h = sorted_axis.getSpacingEstimate();
  ASSERT_GT (h, 0.0f) << name;
  expectSameNeighboursAsKdTree (sorted_axis, cloud, indices, h, name);
}

} // namespace

TEST (SortedAxis, ExactModeEqualsKdTreeOnRandomCloud)
{
  expectExactMatchesKdTree (randomCloud (5000, 1), nullptr, "random");
}

TEST (SortedAxis, ExactModeEqualsKdTreeOnScanOfTorus)
{
  expectExactMatchesKdTree (torusScan (30000), nullptr, "torus scan");
}

TEST (SortedAxis, ExactModeEqualsKdTreeOnScanOfAxisAlignedBox)
{
  expectExactMatchesKdTree (boxScan (20000), nullptr, "box scan");
}

TEST (SortedAxis, ExactModeEqualsKdTreeWithDuplicatesAndNaNs)
{
  expectExactMatchesKdTree (
      duplicatesAndNaNs (*randomCloud (4000, 2)), nullptr, "random dup/NaN");
  expectExactMatchesKdTree (
      duplicatesAndNaNs (*torusScan (10000)), nullptr, "torus dup/NaN");
}

TEST (SortedAxis, ExactModeEqualsKdTreeOnIndexSubsets)
{
  const Cloud::Ptr random = duplicatesAndNaNs (*randomCloud (4000, 3));
  expectExactMatchesKdTree (random, subset (*random, 4), "random subset");
  const Cloud::Ptr torus = torusScan (20000);
  expectExactMatchesKdTree (torus, subset (*torus, 5), "torus subset");
}

TEST (SortedAxis, UnsortedRadiusSearchReturnsTheSameSet)
{
  const Cloud::Ptr cloud = torusScan (10000);
  SortedAxis sorted_axis (false);
  sorted_axis.setInputCloud (cloud);
  expectUnsortedRadiusSearchReturnsTheSameSet (
      sorted_axis, cloud, 4.0 * sorted_axis.getSpacingEstimate());
}

TEST (SortedAxis, LargeKUsesTheWholeCloudInOrder)
{
  // k above the small-k container (32) and k = n: the heap path, sorted, every point
  // once.
  SortedAxis sorted_axis;
  expectLargeKUsesTheWholeCloudInOrder (sorted_axis, {33, 200});
}

TEST (SortedAxis, PaperModeRecallOnDenseScanAtDefaultWindow)
{
  // Recall = share of returned neighbours within the true k-th distance (ties count).
  const Cloud::Ptr cloud = torusScan (50000);
  SortedAxis exact, paper;
  exact.setInputCloud (cloud);
  paper.setInputCloud (cloud);
  paper.setMode (SortedAxis::Mode::paper);
  EXPECT_EQ (paper.getMode(), SortedAxis::Mode::paper);
  EXPECT_EQ (paper.getWindowSize(), SortedAxis::default_window_size);
  pcl::Indices ref_i, got_i;
  std::vector<float> ref_d, got_d;
  for (const int k : {8, 16}) {
    std::size_t hits = 0, total = 0;
    for (pcl::index_t i = 0; i < static_cast<pcl::index_t> (cloud->size()); i += 10) {
      exact.nearestKSearch (i, k, ref_i, ref_d);
      ASSERT_EQ (paper.nearestKSearch (i, k, got_i, got_d), k);
      ASSERT_TRUE (std::is_sorted (got_d.cbegin(), got_d.cend()));
      ASSERT_EQ (std::set<pcl::index_t> (got_i.cbegin(), got_i.cend()).size(),
                 got_i.size());
      hits += std::count_if (
          got_d.cbegin(), got_d.cend(), [&] (float d) { return d <= ref_d.back(); });
      total += k;
    }
    const double recall = static_cast<double> (hits) / static_cast<double> (total);
    EXPECT_GE (recall, 0.98) << "k = " << k;
    EXPECT_LT (recall, 1.0 + 1e-12);
  }
  // The window matters: a tiny one loses neighbours (the paper's mode is approximate).
  paper.setWindowSize (16);
  std::size_t hits = 0, total = 0;
  for (pcl::index_t i = 0; i < static_cast<pcl::index_t> (cloud->size()); i += 10) {
    exact.nearestKSearch (i, 8, ref_i, ref_d);
    paper.nearestKSearch (i, 8, got_i, got_d);
    hits += std::count_if (
        got_d.cbegin(), got_d.cend(), [&] (float d) { return d <= ref_d.back(); });
    total += 8;
  }
  EXPECT_LT (static_cast<double> (hits) / static_cast<double> (total), 0.9);
}

TEST (SortedAxis, BadInputGivesNoNeighboursWithoutCrashing)
{
  SortedAxis sorted_axis;
  expectBadInputGivesNoNeighbours (sorted_axis);
  // A window < 1 is refused.
  sorted_axis.setWindowSize (0);
  EXPECT_EQ (sorted_axis.getWindowSize(), SortedAxis::default_window_size);
}

TEST (SortedAxis, SinglePointAndAllEqualPoints)
{
  SortedAxis sorted_axis;
  expectSinglePointAndAllEqualPoints (sorted_axis);
  EXPECT_EQ (sorted_axis.getSpacingEstimate(), 0.0f); // 50 copies of one point
}

TEST (SortedAxis, IsAPclSearchWithItsNameAndOtherPointTypes)
{
  expectAPclSearchWithItsNameAndOtherPointTypes<pcl::search::SortedAxis> ("SortedAxis");
  SortedAxis::ConstPtr const_ptr (new SortedAxis);
  EXPECT_EQ (const_ptr->getMode(), SortedAxis::Mode::exact);
}

TEST (SortedAxis, ConcurrentQueriesGiveTheSameResults)
{
  SortedAxis sorted_axis;
  expectConcurrentQueriesGiveTheSameResults (sorted_axis);
}
