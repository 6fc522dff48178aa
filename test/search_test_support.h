/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * What the tests of the project's searches (SortedAxis, UniformGrid) share: reference
 * results from pcl::search::KdTree, test clouds, and comparisons that allow for ties at
 * the K-th distance.
 */
#pragma once

#include <pcl/common/point_tests.h>
#include <pcl/search/kdtree.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "eval/scan_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace search_test {

using Point = pcl::PointXYZ;
using Cloud = pcl::PointCloud<Point>;
using KdTree = pcl::search::KdTree<Point>;

inline constexpr float not_a_number = std::numeric_limits<float>::quiet_NaN();

inline float
sqrDistance (const Point& a, const Point& b)
{
  const float dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

inline bool
nearlyEqual (float a, float b)
{
  return std::abs (a - b) <= 1e-6f * std::max (1.0f, std::max (a, b));
}

inline Cloud::Ptr
randomCloud (std::size_t n, std::uint32_t seed)
{
  std::mt19937 rng (seed);
  std::uniform_real_distribution<float> u (-1.0f, 1.0f);
  Cloud::Ptr cloud (new Cloud);
  for (std::size_t i = 0; i < n; ++i)
    cloud->push_back (Point (u (rng), 0.5f * u (rng), 2.0f * u (rng)));
  return cloud;
}

/** \brief Scan-like: a regular angular grid per view, several overlapping views. */
inline Cloud::Ptr
scanCloud (const fan_mesh_tools::Shape& shape, std::size_t n, int views)
{
  return Cloud::Ptr (new Cloud (fan_mesh_tools::scanToSize (
      shape, fan_mesh_tools::viewsAround (shape, views), n)));
}

inline Cloud::Ptr
torusScan (std::size_t n)
{
  const auto torus =
      fan_mesh_tools::makeTorus (Eigen::Vector3d (0.3, -0.2, 0.1), 1.0, 0.35);
  return scanCloud (*torus, n, 8);
}

/** \brief Axis-aligned faces: thousands of points share each key of a table. */
inline Cloud::Ptr
boxScan (std::size_t n)
{
  const auto box = fan_mesh_tools::makeBox (Eigen::Vector3d::Zero(),
                                            Eigen::Vector3d (1.0, 0.6, 0.4));
  return scanCloud (*box, n, 6);
}

/** \brief Every 7th point twice more (exact duplicates), every 11th NaN, every 13th
 * +Inf. */
inline Cloud::Ptr
duplicatesAndNaNs (const Cloud& base)
{
  Cloud::Ptr cloud (new Cloud);
  for (std::size_t i = 0; i < base.size(); ++i) {
    Point p = base[i];
    if (i % 11 == 0)
      p.y = not_a_number;
    else if (i % 13 == 0)
      p.z = std::numeric_limits<float>::infinity();
    cloud->push_back (p);
    if (i % 7 == 0) {
      cloud->push_back (p);
      cloud->push_back (p);
    }
  }
  cloud->is_dense = false;
  return cloud;
}

/** \brief Every other index, shuffled, plus a few indices of non-finite points. */
inline pcl::IndicesPtr
subset (const Cloud& cloud, std::uint32_t seed)
{
  pcl::IndicesPtr indices (new pcl::Indices);
  for (pcl::index_t i = 0; i < static_cast<pcl::index_t> (cloud.size()); i += 2)
    indices->push_back (i);
  std::mt19937 rng (seed);
  std::shuffle (indices->begin(), indices->end(), rng);
  return indices;
}

/** \brief Queries: cloud points (some non-finite ones skipped) and points off the
 * cloud. */
inline std::vector<Point>
queries (const Cloud& cloud, std::size_t count, std::uint32_t seed)
{
  std::mt19937 rng (seed);
  std::vector<Point> result;
  for (std::size_t i = 0; i < count / 2; ++i) {
    const Point& p = cloud[rng() % cloud.size()];
    if (pcl::isFinite (p))
      result.push_back (p);
  }
  std::uniform_real_distribution<float> u (-2.5f, 2.5f);
  while (result.size() < count)
    result.emplace_back (u (rng), u (rng), u (rng));
  return result;
}

/** \brief allowed[i]: the index may be returned (finite, in the subset). */
inline std::vector<bool>
allowedIndices (const Cloud& cloud, const pcl::IndicesConstPtr& indices)
{
  std::vector<bool> allowed (cloud.size(), indices == nullptr);
  if (indices)
    for (const auto i : *indices)
      allowed[i] = true;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    allowed[i] = allowed[i] && pcl::isFinite (cloud[i]);
  return allowed;
}

/** \brief The same neighbours as the reference: same count and squared distances,
 * sorted when required, each index allowed, distinct, at its reported distance; the
 * same index set below the largest distance (at that distance, ties may be broken
 * either way). */
inline void
expectSameNeighbours (const Cloud& cloud,
                      const std::vector<bool>& allowed,
                      const Point& query,
                      const pcl::Indices& ref_indices,
                      const std::vector<float>& ref_dists,
                      const pcl::Indices& indices,
                      const std::vector<float>& dists,
                      bool sorted,
                      const std::string& what)
{
  ASSERT_EQ (indices.size(), dists.size()) << what;
  ASSERT_EQ (ref_indices.size(), indices.size()) << what;
  std::vector<float> sorted_ref = ref_dists, sorted_got = dists;
  std::sort (sorted_ref.begin(), sorted_ref.end());
  std::sort (sorted_got.begin(), sorted_got.end());
  for (std::size_t i = 0; i < dists.size(); ++i) {
    ASSERT_TRUE (nearlyEqual (sorted_ref[i], sorted_got[i])) << what << " rank " << i;
    ASSERT_TRUE (allowed[indices[i]]) << what << " returned index " << indices[i];
    ASSERT_TRUE (nearlyEqual (dists[i], sqrDistance (cloud[indices[i]], query)))
        << what;
    if (sorted && i > 0) {
      ASSERT_LE (dists[i - 1], dists[i]) << what;
    }
  }
  ASSERT_EQ (std::set<pcl::index_t> (indices.cbegin(), indices.cend()).size(),
             indices.size())
      << what;
  if (dists.empty())
    return;
  const float last = sorted_ref.back();
  std::set<pcl::index_t> below_ref, below_got;
  for (std::size_t i = 0; i < dists.size(); ++i) {
    if (ref_dists[i] < last && !nearlyEqual (ref_dists[i], last))
      below_ref.insert (ref_indices[i]);
    if (dists[i] < last && !nearlyEqual (dists[i], last))
      below_got.insert (indices[i]);
  }
  ASSERT_EQ (below_ref, below_got) << what;
}

/** \brief \a search (set on cloud, or cloud[indices]) holds the finite points of the
 * set and equals KdTree for k-NN (k = 1, 8, 50, by point and by index) and radius
 * search (0.7, 2.3 and 6.1 h; all, and max_nn 5) at 300 queries plus \a extra_queries.
 */
template <typename SearchT>
void
expectSameNeighboursAsKdTree (const SearchT& search,
                              const Cloud::ConstPtr& cloud,
                              const pcl::IndicesConstPtr& indices,
                              double h,
                              const std::string& name,
                              const std::vector<Point>& extra_queries = {})
{
  const std::vector<bool> allowed = allowedIndices (*cloud, indices);
  ASSERT_EQ (
      search.size(),
      static_cast<std::size_t> (std::count (allowed.cbegin(), allowed.cend(), true)))
      << name;
  KdTree kdtree;
  kdtree.setInputCloud (cloud, indices);
  pcl::Indices ref_i, got_i;
  std::vector<float> ref_d, got_d;
  std::vector<Point> points = queries (*cloud, 300, 7);
  points.insert (points.end(), extra_queries.cbegin(), extra_queries.cend());
  for (std::size_t q = 0; q < points.size(); ++q) {
    for (const int k : {1, 8, 50}) {
      const std::string what =
          name + " k=" + std::to_string (k) + " query " + std::to_string (q);
      kdtree.nearestKSearch (points[q], k, ref_i, ref_d);
      const int found = search.nearestKSearch (points[q], k, got_i, got_d);
      ASSERT_EQ (found, static_cast<int> (got_i.size())) << what;
      expectSameNeighbours (
          *cloud, allowed, points[q], ref_i, ref_d, got_i, got_d, true, what);
    }
    for (const double r : {0.7 * h, 2.3 * h, 6.1 * h}) {
      for (const unsigned int max_nn : {0u, 5u}) {
        const std::string what = name + " r=" + std::to_string (r / h) +
                                 "h max_nn=" + std::to_string (max_nn) + " query " +
                                 std::to_string (q);
        kdtree.radiusSearch (points[q], r, ref_i, ref_d, max_nn);
        const int found = search.radiusSearch (points[q], r, got_i, got_d, max_nn);
        ASSERT_EQ (found, static_cast<int> (got_i.size())) << what;
        expectSameNeighbours (
            *cloud, allowed, points[q], ref_i, ref_d, got_i, got_d, true, what);
      }
    }
  }
  // The index overloads (through the using-declarations): position in indices, or cloud
  // index.
  const std::size_t positions = indices ? indices->size() : cloud->size();
  for (pcl::index_t i = 0; i < static_cast<pcl::index_t> (positions); i += 97) {
    const pcl::index_t cloud_index = indices ? (*indices)[i] : i;
    if (!allowed[cloud_index])
      continue;
    kdtree.nearestKSearch (i, 8, ref_i, ref_d);
    search.nearestKSearch (i, 8, got_i, got_d);
    expectSameNeighbours (*cloud,
                          allowed,
                          (*cloud)[cloud_index],
                          ref_i,
                          ref_d,
                          got_i,
                          got_d,
                          true,
                          name + " index " + std::to_string (i));
    EXPECT_EQ (got_d.front(), 0.0f) << "a cloud point is its own nearest neighbour";
  }
}

/** \brief Radius search of \a search (set on \a cloud, its results not sorted) finds
 * the same neighbours as KdTree within \a radius, at 200 queries. */
template <typename SearchT>
void
expectUnsortedRadiusSearchReturnsTheSameSet (SearchT& search,
                                             const Cloud::ConstPtr& cloud,
                                             double radius)
{
  EXPECT_FALSE (search.getSortedResults());
  KdTree kdtree;
  kdtree.setInputCloud (cloud);
  pcl::Indices ref_i, got_i;
  std::vector<float> ref_d, got_d;
  const std::vector<bool> allowed = allowedIndices (*cloud, nullptr);
  for (const Point& q : queries (*cloud, 200, 8)) {
    kdtree.radiusSearch (q, radius, ref_i, ref_d);
    search.radiusSearch (q, radius, got_i, got_d);
    expectSameNeighbours (
        *cloud, allowed, q, ref_i, ref_d, got_i, got_d, false, "unsorted radius");
  }
}

/** \brief k-NN of \a search for each k of \a large_ks and k = n, on a random cloud with
 * duplicates and non-finite points, equals KdTree's (sorted, every point once); a k
 * above n is clamped to n. */
template <typename SearchT>
void
expectLargeKUsesTheWholeCloudInOrder (SearchT& search, const std::vector<int>& large_ks)
{
  const Cloud::Ptr cloud = duplicatesAndNaNs (*randomCloud (600, 9));
  search.setInputCloud (cloud);
  KdTree kdtree;
  kdtree.setInputCloud (cloud);
  const std::vector<bool> allowed = allowedIndices (*cloud, nullptr);
  pcl::Indices ref_i, got_i;
  std::vector<float> ref_d, got_d;
  std::vector<int> ks = large_ks;
  ks.push_back (static_cast<int> (search.size()));
  for (const int k : ks) {
    for (const Point& q : queries (*cloud, 20, 10)) {
      kdtree.nearestKSearch (q, k, ref_i, ref_d);
      search.nearestKSearch (q, k, got_i, got_d);
      expectSameNeighbours (*cloud,
                            allowed,
                            q,
                            ref_i,
                            ref_d,
                            got_i,
                            got_d,
                            true,
                            "k=" + std::to_string (k));
    }
  }
  EXPECT_EQ (search.nearestKSearch (Point (0.0f, 0.0f, 0.0f), 100000, got_i, got_d),
             static_cast<int> (search.size()))
      << "k > n is clamped to n";
}

/** \brief The contract for bad input that every search of the project keeps: no input,
 * null, empty and all non-finite input, k <= 0, radius <= 0 or NaN, a non-finite query
 * (0 neighbours, outputs emptied), and k or max_nn beyond the cloud (all 100 points of
 * a random cloud). */
template <typename SearchT>
void
expectBadInputGivesNoNeighbours (SearchT& search)
{
  pcl::Indices indices{1, 2};
  std::vector<float> dists{1.0f, 2.0f};
  const Point origin (0.0f, 0.0f, 0.0f);
  EXPECT_EQ (search.nearestKSearch (origin, 3, indices, dists), 0);
  EXPECT_TRUE (indices.empty() && dists.empty());
  search.setInputCloud (nullptr);
  EXPECT_EQ (search.radiusSearch (origin, 1.0, indices, dists), 0);
  search.setInputCloud (Cloud::Ptr (new Cloud));
  EXPECT_EQ (search.size(), 0u);
  EXPECT_EQ (search.nearestKSearch (origin, 3, indices, dists), 0);
  Cloud::Ptr invalid (new Cloud);
  invalid->push_back (Point (not_a_number, 0.0f, 0.0f));
  search.setInputCloud (invalid);
  EXPECT_EQ (search.nearestKSearch (origin, 1, indices, dists), 0);
  EXPECT_TRUE (indices.empty() && dists.empty());

  const Cloud::Ptr cloud = randomCloud (100, 11);
  search.setInputCloud (cloud);
  for (const int k : {0, -1, -1000}) {
    indices = {1};
    EXPECT_EQ (search.nearestKSearch (origin, k, indices, dists), 0) << "k = " << k;
    EXPECT_TRUE (indices.empty() && dists.empty());
  }
  for (const double r : {0.0, -1.0, static_cast<double> (not_a_number)}) {
    indices = {1};
    EXPECT_EQ (search.radiusSearch (origin, r, indices, dists), 0) << "radius = " << r;
    EXPECT_TRUE (indices.empty() && dists.empty());
  }
  for (const Point& bad :
       {Point (not_a_number, 0.0f, 0.0f),
        Point (0.0f, std::numeric_limits<float>::infinity(), 0.0f)}) {
    EXPECT_EQ (search.nearestKSearch (bad, 5, indices, dists), 0);
    EXPECT_EQ (search.radiusSearch (bad, 0.5, indices, dists), 0);
    EXPECT_TRUE (indices.empty() && dists.empty());
  }
  // k > n: all n points; max_nn >= n: all within the radius.
  EXPECT_EQ (search.nearestKSearch (origin, 1000, indices, dists), 100);
  EXPECT_EQ (search.radiusSearch (origin, 100.0, indices, dists, 1000), 100);
  EXPECT_EQ (search.radiusSearch (origin, 100.0, indices, dists, 7), 7);
}

/** \brief One point (found whatever k), then 50 copies of it (any 8 at distance 0, all
 * 50 within a small radius). \a search is left on the 50 copies. */
template <typename SearchT>
void
expectSinglePointAndAllEqualPoints (SearchT& search)
{
  Cloud::Ptr cloud (new Cloud);
  cloud->push_back (Point (1.0f, 2.0f, 3.0f));
  search.setInputCloud (cloud);
  pcl::Indices indices;
  std::vector<float> dists;
  EXPECT_EQ (search.nearestKSearch (Point (0.0f, 0.0f, 0.0f), 4, indices, dists), 1);
  EXPECT_EQ (indices, pcl::Indices{0});
  EXPECT_FLOAT_EQ (dists[0], 14.0f);
  for (int i = 0; i < 49; ++i)
    cloud->push_back (Point (1.0f, 2.0f, 3.0f));
  search.setInputCloud (cloud);
  EXPECT_EQ (search.nearestKSearch ((*cloud)[0], 8, indices, dists), 8);
  EXPECT_EQ (std::count (dists.cbegin(), dists.cend(), 0.0f), 8);
  EXPECT_EQ (search.radiusSearch ((*cloud)[0], 1e-3, indices, dists), 50);
}

/** \brief Two threads querying one search at once get what one thread gets alone. */
template <typename SearchT>
void
expectConcurrentQueriesGiveTheSameResults (SearchT& search)
{
  const Cloud::Ptr cloud = torusScan (20000);
  search.setInputCloud (cloud);
  const auto run = [&] (std::vector<pcl::Indices>& out) {
    std::vector<float> dists;
    out.resize (cloud->size() / 5);
    for (std::size_t i = 0; i < out.size(); ++i)
      search.nearestKSearch (static_cast<pcl::index_t> (5 * i), 12, out[i], dists);
  };
  std::vector<pcl::Indices> serial, a, b;
  run (serial);
  std::thread first (run, std::ref (a)), second (run, std::ref (b));
  first.join();
  second.join();
  EXPECT_EQ (serial, a);
  EXPECT_EQ (serial, b);
}

/** \brief \a SearchT is a pcl::search::Search called \a name, and its index overload of
 * nearestKSearch works for a point type with more fields (PointNormal): it must not
 * turn an int into a point, as BruteForce<PointNormal> did. */
template <template <typename> class SearchT>
void
expectAPclSearchWithItsNameAndOtherPointTypes (const std::string& name)
{
  pcl::search::Search<Point>::Ptr search (new SearchT<Point>);
  EXPECT_EQ (search->getName(), name);
  const Cloud::Ptr cloud = randomCloud (1000, 12);
  search->setInputCloud (cloud);
  EXPECT_EQ (search->getInputCloud(), cloud);
  pcl::PointCloud<pcl::PointNormal>::Ptr normals (
      new pcl::PointCloud<pcl::PointNormal>);
  for (const Point& p : *cloud) {
    pcl::PointNormal n;
    n.x = p.x;
    n.y = p.y;
    n.z = p.z;
    normals->push_back (n);
  }
  SearchT<pcl::PointNormal> by_normal;
  by_normal.setInputCloud (normals);
  pcl::Indices indices;
  std::vector<float> dists;
  ASSERT_EQ (by_normal.nearestKSearch (17, 3, indices, dists), 3);
  EXPECT_EQ (indices[0], 17);
  EXPECT_EQ (dists[0], 0.0f);
}

} // namespace search_test
