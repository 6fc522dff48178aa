/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Threads and batches: the triangles are the same for any thread count and from run to
 * run; batches change them only at their seams, leave no duplicate there, and cost no
 * coverage.
 */

#include <gtest/gtest.h>

#include "eval/scan_simulator.h"
#include "fan_mesh_test_support.h"

#include <algorithm>
#include <array>
#include <set>
#include <vector>

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Triangle = std::array<int, 3>;

const fan_mesh_tools::Shape&
torus ()
{
  static const auto shape =
      fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  return (*shape);
}

const Cloud::ConstPtr&
torusScan ()
{
  static const Cloud::ConstPtr cloud (new Cloud (fan_mesh_tools::scanToSize (
      torus(), fan_mesh_tools::viewsAround (torus(), 8), 240000)));
  return (cloud);
}

pcl::PolygonMesh
mesh (unsigned int threads,
      std::size_t points_per_batch,
      pcl::FanMeshStatistics* statistics = nullptr)
{
  return (fan_mesh_test::reconstruct (
      torusScan(),
      [&] (fan_mesh_test::Reconstruction& r) {
        r.setNumberOfThreads (threads);
        r.setPointsPerBatch (points_per_batch);
      },
      statistics));
}

/** Coverage at 0.1 h of the torus by \a m, in %. */
double
coverageOf (const pcl::PolygonMesh& m)
{
  const double h = fan_mesh_tools::meanSpacing (*torusScan());
  return (fan_mesh_tools::evaluateAgainstShape (
              fan_mesh_tools::toTriangleSoup (m), torus(), h, 100000)
              .coverage_01h_pct);
}

std::set<Triangle>
triangleSet (const pcl::PolygonMesh& m)
{
  std::set<Triangle> set;
  for (const auto& p : m.polygons) {
    Triangle t{p.vertices[0], p.vertices[1], p.vertices[2]};
    std::sort (t.begin(), t.end());
    set.insert (t);
  }
  return (set);
}
} // namespace

TEST (FanMeshReconstruction, SameTrianglesForAnyThreadCountAndRun)
{
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh one = mesh (1, 40000, &statistics);
  ASSERT_GE (statistics.batches, 6u);
  ASSERT_GT (one.polygons.size(), 400000u);
  for (const unsigned int threads : {2u, 3u, 0u, 2u}) {
    const pcl::PolygonMesh other = mesh (threads, 40000);
    ASSERT_EQ (other.polygons.size(), one.polygons.size()) << threads << " threads";
    for (std::size_t t = 0; t < one.polygons.size(); ++t)
      ASSERT_EQ (other.polygons[t].vertices, one.polygons[t].vertices)
          << threads << " threads, triangle " << t;
  }
}

TEST (FanMeshReconstruction, BatchesChangeOnlyTheirSeamsAndLeaveNoDuplicate)
{
  pcl::FanMeshStatistics unbatched_statistics, batched_statistics;
  const pcl::PolygonMesh unbatched = mesh (2, 0, &unbatched_statistics);
  const pcl::PolygonMesh batched = mesh (2, 40000, &batched_statistics);
  EXPECT_EQ (unbatched_statistics.batches, 1u);
  const std::set<Triangle> a = triangleSet (unbatched), b = triangleSet (batched);
  EXPECT_EQ (b.size(), batched.polygons.size()); // no duplicate survives the merge
  std::size_t only_a = 0, only_b = 0;
  for (const Triangle& t : a)
    only_a += !b.count (t);
  for (const Triangle& t : b)
    only_b += !a.count (t);
  const double changed =
      static_cast<double> (only_a + only_b) / static_cast<double> (a.size());
  RecordProperty ("batches", std::to_string (batched_statistics.batches));
  RecordProperty ("only_unbatched", std::to_string (only_a));
  RecordProperty ("only_batched", std::to_string (only_b));
  RecordProperty ("seam_duplicates_removed",
                  std::to_string (batched_statistics.seam_duplicates_removed));
  RecordProperty ("changed_fraction", std::to_string (changed));
  EXPECT_GT (batched_statistics.seam_duplicates_removed, 0u);
  EXPECT_LT (changed, 0.02); // the seams' share of the fans (measured: see the README)

  const double unbatched_coverage = coverageOf (unbatched),
               batched_coverage = coverageOf (batched);
  RecordProperty ("coverage_unbatched", std::to_string (unbatched_coverage));
  RecordProperty ("coverage_batched", std::to_string (batched_coverage));
  EXPECT_GE (batched_coverage, unbatched_coverage - 0.1);
}

TEST (FanMeshReconstruction, AutomaticBatchesCutSmallCloudsIntoEqualBatches)
{
  using R = fan_mesh_test::Reconstruction;
  EXPECT_EQ (R().getPointsPerBatch(), R::automatic_batches);
  EXPECT_EQ (R::pointsPerBatchFor (0), 1u);
  EXPECT_EQ (R::pointsPerBatchFor (8191), 8191u);    // one batch under 2 x 4096
  EXPECT_EQ (R::pointsPerBatchFor (50436), 4203u);   // 12 batches of at least 4096
  EXPECT_EQ (R::pointsPerBatchFor (505748), 31610u); // 16 batches
  EXPECT_EQ (R::pointsPerBatchFor (16 * R::largest_batch), R::largest_batch);
  EXPECT_EQ (R::pointsPerBatchFor (3000000), R::largest_batch);

  // The default on a 240k scan: 16 batches, the same triangles for any thread count, no
  // duplicate, and the coverage of one walk.
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh one = mesh (1, R::automatic_batches, &statistics);
  const pcl::PolygonMesh two = mesh (2, R::automatic_batches);
  EXPECT_EQ (statistics.batches, 16u);
  ASSERT_EQ (two.polygons.size(), one.polygons.size());
  for (std::size_t t = 0; t < one.polygons.size(); ++t)
    ASSERT_EQ (two.polygons[t].vertices, one.polygons[t].vertices) << "triangle " << t;
  EXPECT_EQ (triangleSet (one).size(), one.polygons.size());
  const double walk_coverage = coverageOf (mesh (1, 0)),
               batches_coverage = coverageOf (one);
  RecordProperty ("coverage_one_walk", std::to_string (walk_coverage));
  RecordProperty ("coverage_automatic_batches", std::to_string (batches_coverage));
  EXPECT_GE (batches_coverage, walk_coverage - 0.1);
}

TEST (FanMeshReconstruction, ConcatenateFillsPreparedRoom)
{
  using pcl::fan_mesh::TriangleList;
  const auto lists = [] {
    return (std::vector<TriangleList>{
        {{0, 1, 2}, {1, 2, 3}}, {}, {{4, 5, 6}, {7, 8, 9}, {2, 4, 6}}});
  };
  const std::vector<pcl::Indices> expected{
      {0, 1, 2}, {1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {2, 4, 6}};
  // Room made ahead for more, as many and fewer triangles than come, and none (no
  // longer busy).
  for (const std::size_t prepared : {9u, 5u, 2u, 0u})
    for (const int threads : {1, 2}) {
      std::vector<pcl::Vertices> polygons;
      pcl::fan_mesh::prepareRoom (
          polygons, prepared, prepared + 1, [] { return (true); });
      ASSERT_EQ (polygons.size(), prepared);
      for (const pcl::Vertices& v : polygons)
        EXPECT_EQ (v.vertices.size(), 3u);
      std::vector<TriangleList> input = lists();
      pcl::fan_mesh::concatenate (input, polygons, threads);
      ASSERT_EQ (polygons.size(), expected.size()) << prepared << " prepared";
      for (std::size_t t = 0; t < expected.size(); ++t)
        EXPECT_EQ (polygons[t].vertices, expected[t])
            << prepared << " prepared, triangle " << t;
      for (const TriangleList& list : input)
        EXPECT_TRUE (list.empty());
    }
  std::vector<pcl::Vertices> idle;
  pcl::fan_mesh::prepareRoom (
      idle, 100, 100, [] { return (false); }); // the others are done: nothing made
  EXPECT_TRUE (idle.empty());
  TriangleList plain{{3, 3, 3}};
  pcl::fan_mesh::prepareRoom (
      plain, 10, 10, [] { return (true); }); // nothing to do ahead for triples
  std::vector<TriangleList> input = lists();
  pcl::fan_mesh::concatenate (input, plain, 2);
  ASSERT_EQ (plain.size(), expected.size());
  for (std::size_t t = 0; t < expected.size(); ++t)
    EXPECT_EQ (pcl::Indices (plain[t].begin(), plain[t].end()), expected[t]);
  // Triangles marked by a negative first index, counted per list, are left out.
  const std::vector<std::size_t> dropped{1, 0, 1};
  const std::vector<pcl::Indices> kept{{0, 1, 2}, {7, 8, 9}, {2, 4, 6}};
  for (const int threads : {1, 2}) {
    std::vector<TriangleList> marked{
        {{0, 1, 2}, {-1, 2, 3}}, {}, {{-1, 5, 6}, {7, 8, 9}, {2, 4, 6}}};
    std::vector<pcl::Vertices> polygons;
    pcl::fan_mesh::concatenate (marked, polygons, threads, &dropped);
    ASSERT_EQ (polygons.size(), kept.size()) << threads << " threads";
    for (std::size_t t = 0; t < kept.size(); ++t)
      EXPECT_EQ (polygons[t].vertices, kept[t])
          << threads << " threads, triangle " << t;
  }
}

TEST (FanMeshReconstruction, MarkRepeatedTrianglesKeepsTheFirstForAnyThreadCount)
{
  using pcl::fan_mesh::TriangleList;
  // {1, 2, 3} repeats across lists and in another vertex order, {4, 5, 6} within a
  // list, {7, 7, 8} is degenerate; {2, 3, 9} is new.
  const auto lists = [] {
    return (std::vector<TriangleList>{{{1, 2, 3}, {4, 5, 6}, {6, 4, 5}},
                                      {{3, 1, 2}, {2, 3, 9}},
                                      {{7, 7, 8}, {2, 1, 3}}});
  };
  const std::vector<std::vector<bool>> expected{
      {false, false, true}, {true, false}, {true, true}};
  for (const int threads : {1, 2, 3, 4}) {
    std::vector<TriangleList> marked = lists();
    const std::vector<std::size_t> counts =
        pcl::fan_mesh::markRepeatedTriangles (marked, nullptr, 10, threads);
    EXPECT_EQ (counts, (std::vector<std::size_t>{1, 1, 2})) << threads << " threads";
    for (std::size_t i = 0; i < expected.size(); ++i)
      for (std::size_t k = 0; k < expected[i].size(); ++k)
        EXPECT_EQ (marked[i][k][0] < 0, expected[i][k])
            << threads << " threads, list " << i << ", triangle " << k;
  }
  // With candidates, only those are looked at: the first {1, 2, 3} and list 1's {3, 1,
  // 2} are left out.
  std::vector<TriangleList> marked = lists();
  const std::vector<std::vector<std::uint32_t>> candidates{{1, 2}, {1}, {1}};
  EXPECT_EQ (pcl::fan_mesh::markRepeatedTriangles (marked, &candidates, 10, 2),
             (std::vector<std::size_t>{1, 0, 0}));
  EXPECT_LT (marked[0][2][0], 0);
  EXPECT_GE (marked[2][1][0], 0);
}

TEST (FanMeshReconstruction, TriangleListHoldsThePolygons)
{
  using R = fan_mesh_test::Reconstruction;
  R r;
  R::TriangleList triangles{{1, 2, 3}};
  r.reconstruct (triangles); // no input: an error, no triangle
  EXPECT_TRUE (triangles.empty());
  r.setInputCloud (torusScan());
  r.setNumberOfThreads (2);
  r.reconstruct (triangles);
  const pcl::PolygonMesh polygons = mesh (2, R::automatic_batches);
  ASSERT_EQ (triangles.size(), polygons.polygons.size());
  for (std::size_t t = 0; t < triangles.size(); ++t)
    ASSERT_EQ (pcl::Indices (triangles[t].begin(), triangles[t].end()),
               polygons.polygons[t].vertices)
        << "triangle " << t;
  EXPECT_EQ (r.getStatistics().triangles, triangles.size());
}
