/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * FanMeshTiler (§6, partition and merge) against the untiled FanMeshReconstruction on a
 * scan.
 */

#include <pcl/surface/fan_mesh_tiler.h>
#include <pcl/conversions.h>

#include <gtest/gtest.h>

#include "eval/mesh_metrics.h"
#include "eval/scan_simulator.h"
#include "fan_mesh_test_support.h"

#include <cmath>
#include <iostream>
#include <memory>

namespace {
using namespace fan_mesh_test;
using Tiler = pcl::FanMeshTiler<pcl::PointXYZ>;
using TriangleSet = std::set<std::array<pcl::index_t, 3>>;

/** Share of the untiled triangles that are not in both sets (symmetric difference /
 * untiled count). */
double
differenceOf (const TriangleSet& tiled, const TriangleSet& untiled)
{
  std::size_t only = 0;
  for (const auto& t : tiled)
    only += untiled.count (t) == 0;
  for (const auto& t : untiled)
    only += tiled.count (t) == 0;
  return (static_cast<double> (only) / static_cast<double> (untiled.size()));
}

/** A scan of a torus (~200k points) and its untiled fans, made once; the tiles' fans
 * are compared with them (OutputMode::fans), and the tiles' manifold mesh is checked
 * across its seams. */
class TiledTorus : public ::testing::Test {
protected:
  static void
  SetUpTestSuite ()
  {
    torus_ = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
    cloud_.reset (new Cloud (fan_mesh_tools::scanToSize (
        *torus_, fan_mesh_tools::viewsAround (*torus_, 6), 200000)));
    // One walk over the whole cloud (no internal tiles:
    // FanMeshReconstruction::setPointsPerTile).
    untiled_ = reconstruct (
        cloud_, fan_mesh_test::inFansMode ([] (auto& r) { r.setPointsPerBatch (0); }));
    untiled_set_ = triangleSet (untiled_.polygons);
  }

  static pcl::PolygonMesh
  tiled (
      unsigned int threads,
      double halo_scale = 32.0,
      Tiler::SeamRule rule = Tiler::SeamRule::core_center,
      Tiler::Statistics* statistics = nullptr,
      Tiler::Reconstruction::OutputMode mode = Tiler::Reconstruction::OutputMode::fans)
  {
    Tiler tiler;
    tiler.getReconstruction()->setOutputMode (mode);
    tiler.setInputCloud (cloud_);
    tiler.setHaloScale (halo_scale);
    tiler.setTileSize (0.6); // 5 x 5 x 2 tiles over the torus' 2.7 x 2.7 x 0.7
    tiler.setNumberOfThreads (threads);
    tiler.setSeamRule (rule);
    pcl::PolygonMesh mesh;
    tiler.reconstruct (mesh);
    if (statistics)
      *statistics = tiler.getStatistics();
    return (mesh);
  }

  static fan_mesh_tools::Shape::ConstPtr torus_;
  static Cloud::Ptr cloud_;
  static pcl::PolygonMesh untiled_;
  static TriangleSet untiled_set_;
};

fan_mesh_tools::Shape::ConstPtr TiledTorus::torus_;
Cloud::Ptr TiledTorus::cloud_;
pcl::PolygonMesh TiledTorus::untiled_;
TriangleSet TiledTorus::untiled_set_;
} // namespace

TEST_F (TiledTorus, TiledTriangleSetMatchesUntiled)
{
  Tiler::Statistics statistics;
  const pcl::PolygonMesh mesh =
      tiled (2, 32.0, Tiler::SeamRule::core_center, &statistics);
  const double difference = differenceOf (triangleSet (mesh.polygons), untiled_set_);
  std::cout << "points " << cloud_->size() << ", pieces " << statistics.pieces
            << ", largest piece " << statistics.max_points_per_piece << ", halo "
            << statistics.halo << ", seam duplicates removed "
            << statistics.seam_duplicates_removed << ", triangles "
            << mesh.polygons.size() << " (untiled " << untiled_.polygons.size()
            << "), difference " << 100.0 * difference << " %\n";
  EXPECT_GE (statistics.pieces, 16u);
  EXPECT_GT (statistics.seam_duplicates_removed, 0u);
  EXPECT_LT (difference, 0.001);
  EXPECT_EQ (Tiler().getHaloScale(), 32.0)
      << "the default halo is the one measured here";
}

// The centre walk is sequential: whether a point is a centre depends on the fans before
// it, so the truncated fans at a halo's outer edge change fans further in. A wider halo
// keeps that away from the core.
TEST_F (TiledTorus, WiderHaloComesCloserToUntiled)
{
  const double narrowest =
      differenceOf (triangleSet (tiled (2, 4.0).polygons), untiled_set_);
  const double narrow =
      differenceOf (triangleSet (tiled (2, 8.0).polygons), untiled_set_);
  const double middle =
      differenceOf (triangleSet (tiled (2, 16.0).polygons), untiled_set_);
  const double wide =
      differenceOf (triangleSet (tiled (2, 32.0).polygons), untiled_set_);
  const double by_vertex = differenceOf (
      triangleSet (tiled (2, 32.0, Tiler::SeamRule::core_vertex).polygons),
      untiled_set_);
  std::cout << "difference to untiled: halo 4 K-th distances " << 100.0 * narrowest
            << " %, 8 " << 100.0 * narrow << " %, 16 " << 100.0 * middle << " %, 32 "
            << 100.0 * wide << " % (core_vertex rule " << 100.0 * by_vertex << " %)\n";
  EXPECT_LT (wide, narrow / 4.0);
}

TEST_F (TiledTorus, NoDuplicateTriangleSurvivesAtTheSeams)
{
  const pcl::PolygonMesh mesh = tiled (2);
  EXPECT_EQ (triangleSet (mesh.polygons).size(), mesh.polygons.size());
}

TEST_F (TiledTorus, SameOutputForOneAndTwoThreads)
{
  const pcl::PolygonMesh one = tiled (1), two = tiled (2);
  ASSERT_EQ (one.polygons.size(), two.polygons.size());
  for (std::size_t i = 0; i < one.polygons.size(); ++i)
    ASSERT_EQ (one.polygons[i].vertices, two.polygons[i].vertices) << "triangle " << i;
}

TEST_F (TiledTorus, CoverageAsUntiled)
{
  const double h = spacingOf (*cloud_);
  const auto untiled = fan_mesh_tools::evaluateAgainstShape (
      fan_mesh_tools::toTriangleSoup (untiled_), *torus_, h);
  const auto tiles = fan_mesh_tools::evaluateAgainstShape (
      fan_mesh_tools::toTriangleSoup (tiled (2)), *torus_, h);
  std::cout << "coverage@0.1h untiled " << untiled.coverage_01h_pct << " %, tiled "
            << tiles.coverage_01h_pct << " %\n";
  EXPECT_GE (tiles.coverage_01h_pct, untiled.coverage_01h_pct - 0.1);
}

TEST_F (TiledTorus, PointsPerTileDerivesTheGrid)
{
  Tiler tiler;
  tiler.setInputCloud (cloud_);
  tiler.setPointsPerTile (20000);
  pcl::PolygonMesh mesh;
  tiler.reconstruct (mesh);
  const Tiler::Statistics& statistics = tiler.getStatistics();
  const double core_points =
      static_cast<double> (cloud_->size()) / static_cast<double> (statistics.pieces);
  std::cout << "20000 points per tile asked: tile " << statistics.tile_size << ", "
            << statistics.pieces << " pieces, " << core_points
            << " core points per piece on average\n";
  EXPECT_GT (core_points, 10000.0);
  EXPECT_LT (core_points, 40000.0);
  EXPECT_EQ (triangleSet (mesh.polygons).size(), mesh.polygons.size());
}

TEST (FanMeshTiler, BadInputGivesAnEmptyMeshWithoutCrash)
{
  Tiler tiler;
  pcl::PolygonMesh mesh;
  tiler.reconstruct (mesh); // no input
  EXPECT_TRUE (mesh.polygons.empty());
  const Cloud::Ptr grid = makeGrid (40, 40, 0.01);
  tiler.setInputCloud (grid);
  tiler.setReconstruction (nullptr);
  tiler.reconstruct (mesh);
  EXPECT_TRUE (mesh.polygons.empty());
  tiler.setReconstruction (Tiler::ReconstructionPtr (new Tiler::Reconstruction));
  tiler.setTileSize (-1.0);
  tiler.reconstruct (mesh);
  EXPECT_TRUE (mesh.polygons.empty());
  tiler.setTileSize (1e-9); // far more than the largest grid of tiles
  tiler.reconstruct (mesh);
  EXPECT_TRUE (mesh.polygons.empty());
  tiler.setTileSize (0.1);
  tiler.setIndices (pcl::IndicesPtr (new pcl::Indices{0, 1, 5000}));
  tiler.reconstruct (mesh);
  EXPECT_TRUE (mesh.polygons.empty());
  Cloud::Ptr nan (new Cloud);
  nan->push_back (pcl::PointXYZ (std::nanf (""), 0.0f, 0.0f));
  tiler.setInputCloud (nan);
  tiler.setIndices (pcl::IndicesPtr());
  tiler.reconstruct (mesh);
  EXPECT_TRUE (mesh.polygons.empty());
  tiler.setInputCloud (grid); // and usable again
  tiler.reconstruct (mesh);
  EXPECT_GT (mesh.polygons.size(), grid->size());
  // Smoothing with a reconstruction that refuses its parameters: no triangle, the
  // points unmoved.
  const Tiler::ReconstructionPtr refusing (new Tiler::Reconstruction);
  refusing->setSmoothing (
      Tiler::Reconstruction::SmoothingPtr (new Tiler::Reconstruction::Smoothing));
  refusing->setK (100);
  tiler.setReconstruction (refusing);
  tiler.reconstruct (mesh);
  EXPECT_TRUE (mesh.polygons.empty());
  Cloud unmoved;
  pcl::fromPCLPointCloud2 (mesh.cloud, unmoved);
  ASSERT_EQ (unmoved.size(), grid->size());
  for (std::size_t i = 0; i < grid->size(); ++i)
    ASSERT_EQ (unmoved[i].getVector3fMap(), (*grid)[i].getVector3fMap())
        << "point " << i;
}

TEST (FanMeshTiler, SmoothedCorePositionsAsUntiled)
{
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  const double h = spacingOf (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 6), 30000));
  const Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 6), 30000, 0.3 * h, 5)));
  const Reconstruction::SmoothingPtr smoothing (new Reconstruction::Smoothing);
  const pcl::PolygonMesh untiled =
      reconstruct (cloud, [&] (Reconstruction& r) { r.setSmoothing (smoothing); });
  Tiler tiler;
  tiler.setInputCloud (cloud);
  tiler.setTileSize (0.6);
  tiler.getReconstruction()->setSmoothing (smoothing);
  pcl::PolygonMesh tiled;
  tiler.reconstruct (tiled);
  Cloud untiled_points, tiled_points;
  pcl::fromPCLPointCloud2 (untiled.cloud, untiled_points);
  pcl::fromPCLPointCloud2 (tiled.cloud, tiled_points);
  ASSERT_EQ (tiled_points.size(), cloud->size());
  // The same neighbours in another search order may round differently: equal up to 1e-3
  // h.
  std::size_t moved = 0, same = 0;
  float largest = 0.0f;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const float deviation =
        (tiled_points[i].getVector3fMap() - untiled_points[i].getVector3fMap()).norm();
    largest = std::max (largest, deviation);
    moved += tiled_points[i].getVector3fMap() != (*cloud)[i].getVector3fMap();
    same += deviation <= 1e-3 * h;
  }
  std::cout << "smoothed: " << moved << " of " << cloud->size() << " points moved, "
            << same << " as untiled within 1e-3 h, largest deviation " << largest / h
            << " h\n";
  EXPECT_GT (moved, cloud->size() * 9 / 10);
  EXPECT_GE (same, cloud->size() * 999 / 1000);
}

TEST (TileGrid, EveryPointInOneCoreAndInTheHalosWithinReach)
{
  pcl::fan_mesh::TileGrid grid;
  const Eigen::Vector3f lower (-1.0f, 0.0f, 2.0f), upper (1.0f, 0.5f, 2.8f);
  ASSERT_TRUE (grid.setup (lower, upper, 0.3, 0.07));
  EXPECT_EQ (grid.counts(), (std::array<int, 3>{7, 2, 3}));
  EXPECT_FALSE (grid.setup (lower, upper, 0.0, 0.07));
  EXPECT_FALSE (grid.setup (upper, lower, 0.3, 0.07));
  ASSERT_TRUE (grid.setup (lower, upper, 0.3, 0.07));
  std::mt19937 rng (3);
  std::uniform_real_distribution<float> unit (0.0f, 1.0f);
  const auto check = [&] (const Eigen::Vector3f& p) {
    std::vector<std::uint32_t> visited, cores;
    grid.forEachPiece (p, [&] (std::uint32_t tile, bool core) {
      visited.push_back (tile);
      if (core)
        cores.push_back (tile);
    });
    ASSERT_EQ (cores, std::vector<std::uint32_t>{grid.coreTile (p)});
    ASSERT_TRUE (std::is_sorted (visited.begin(), visited.end()));
    // Brute force: the tiles whose cell, grown by the halo, holds p (outer cells
    // unbounded outwards).
    std::vector<std::uint32_t> expected;
    const auto& c = grid.counts();
    for (int z = 0; z < c[2]; ++z)
      for (int y = 0; y < c[1]; ++y)
        for (int x = 0; x < c[0]; ++x) {
          const int cell[3] = {x, y, z};
          double sqr = 0.0;
          for (int a = 0; a < 3; ++a) {
            const double low = lower[a] + cell[a] * 0.3, high = low + 0.3;
            if (cell[a] > 0 && p[a] < low)
              sqr += (low - p[a]) * (low - p[a]);
            if (cell[a] < c[a] - 1 && p[a] > high)
              sqr += (p[a] - high) * (p[a] - high);
          }
          if (sqr <= 0.07 * 0.07)
            expected.push_back (static_cast<std::uint32_t> ((z * c[1] + y) * c[0] + x));
        }
    ASSERT_EQ (visited, expected) << p.transpose();
  };
  for (int n = 0; n < 2000; ++n)
    check (lower +
           (upper - lower)
               .cwiseProduct (Eigen::Vector3f (unit (rng), unit (rng), unit (rng))));
  // Ties: points a few floats from the halo's edge off a face between cells.
  for (int n = 0; n < 2000; ++n) {
    Eigen::Vector3f p =
        lower +
        (upper - lower)
            .cwiseProduct (Eigen::Vector3f (unit (rng), unit (rng), unit (rng)));
    const int a = n % 3;
    const int face =
        1 + static_cast<int> (rng() % static_cast<unsigned> (grid.counts()[a] - 1));
    float v = static_cast<float> (lower[a] + face * 0.3 + (n % 2 == 0 ? 0.07 : -0.07));
    for (int step = static_cast<int> (rng() % 7); step > 0; --step)
      v = std::nextafter (v, n % 4 < 2 ? 10.0f : -10.0f);
    p[a] = v;
    check (p);
  }
}
