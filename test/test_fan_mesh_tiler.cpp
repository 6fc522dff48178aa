/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * FanMeshTiler (§6, partition and merge) against the untiled FanMeshReconstruction on a scan.
 */

#include "fan_mesh_test_support.h"
#include "mesh_metrics.h"
#include "scan_simulator.h"

#include <pcl/surface/fan_mesh_tiler.h>

#include <gtest/gtest.h>

#include <iostream>
#include <memory>

namespace
{
  using namespace fan_mesh_test;
  using Tiler = pcl::FanMeshTiler<pcl::PointXYZ>;
  using TriangleSet = std::set<std::array<pcl::index_t, 3>>;

  /** Share of the untiled triangles that are not in both sets (symmetric difference / untiled count). */
  double
  differenceOf (const TriangleSet& tiled, const TriangleSet& untiled)
  {
    std::size_t only = 0;
    for (const auto& t : tiled)
      only += untiled.count (t) == 0;
    for (const auto& t : untiled)
      only += tiled.count (t) == 0;
    return (static_cast<double> (only) / static_cast<double> (untiled.size ()));
  }

  /** A scan of a torus (~200k points) and its untiled mesh, made once. */
  class TiledTorus : public ::testing::Test
  {
    protected:
      static void
      SetUpTestSuite ()
      {
        torus_ = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero (), 1.0, 0.35);
        cloud_.reset (new Cloud (fan_mesh_tools::scanToSize (*torus_, fan_mesh_tools::viewsAround (*torus_, 6), 200000)));
        untiled_ = reconstruct (cloud_);
        untiled_set_ = triangleSet (untiled_.polygons);
      }

      static pcl::PolygonMesh
      tiled (unsigned int threads, double halo_scale = 32.0, Tiler::SeamRule rule = Tiler::SeamRule::core_center,
             Tiler::Statistics* statistics = nullptr)
      {
        Tiler tiler;
        tiler.setInputCloud (cloud_);
        tiler.setHaloScale (halo_scale);
        tiler.setTileSize (0.6);  // 5 x 5 x 2 tiles over the torus' 2.7 x 2.7 x 0.7
        tiler.setNumberOfThreads (threads);
        tiler.setSeamRule (rule);
        pcl::PolygonMesh mesh;
        tiler.reconstruct (mesh);
        if (statistics)
          *statistics = tiler.getStatistics ();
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
  const pcl::PolygonMesh mesh = tiled (2, 32.0, Tiler::SeamRule::core_center, &statistics);
  const double difference = differenceOf (triangleSet (mesh.polygons), untiled_set_);
  std::cout << "points " << cloud_->size () << ", pieces " << statistics.pieces << ", largest piece "
            << statistics.max_points_per_piece << ", halo " << statistics.halo << ", seam duplicates removed "
            << statistics.seam_duplicates_removed << ", triangles " << mesh.polygons.size () << " (untiled "
            << untiled_.polygons.size () << "), difference " << 100.0 * difference << " %\n";
  EXPECT_GE (statistics.pieces, 16u);
  EXPECT_GT (statistics.seam_duplicates_removed, 0u);
  EXPECT_LT (difference, 0.001);
}

// The centre walk is sequential: whether a point is a centre depends on the fans before it, so the
// truncated fans at a halo's outer edge change fans further in. A wider halo keeps that away from the core.
TEST_F (TiledTorus, WiderHaloComesCloserToUntiled)
{
  const double narrow = differenceOf (triangleSet (tiled (2, 8.0).polygons), untiled_set_);
  const double wide = differenceOf (triangleSet (tiled (2, 32.0).polygons), untiled_set_);
  const double by_vertex = differenceOf (triangleSet (tiled (2, 32.0, Tiler::SeamRule::core_vertex).polygons), untiled_set_);
  std::cout << "difference to untiled: halo 8 K-th distances " << 100.0 * narrow << " %, 32 " << 100.0 * wide
            << " % (core_vertex rule " << 100.0 * by_vertex << " %)\n";
  EXPECT_LT (wide, narrow / 4.0);
}

TEST_F (TiledTorus, NoDuplicateTriangleSurvivesAtTheSeams)
{
  const pcl::PolygonMesh mesh = tiled (2);
  EXPECT_EQ (triangleSet (mesh.polygons).size (), mesh.polygons.size ());
}

TEST_F (TiledTorus, SameOutputForOneAndTwoThreads)
{
  const pcl::PolygonMesh one = tiled (1), two = tiled (2);
  ASSERT_EQ (one.polygons.size (), two.polygons.size ());
  for (std::size_t i = 0; i < one.polygons.size (); ++i)
    ASSERT_EQ (one.polygons[i].vertices, two.polygons[i].vertices) << "triangle " << i;
}

TEST_F (TiledTorus, CoverageAsUntiled)
{
  const double h = spacingOf (*cloud_);
  const auto untiled = fan_mesh_tools::evaluateAgainstShape (fan_mesh_tools::toTriangleSoup (untiled_), *torus_, h);
  const auto tiles = fan_mesh_tools::evaluateAgainstShape (fan_mesh_tools::toTriangleSoup (tiled (2)), *torus_, h);
  std::cout << "coverage@0.1h untiled " << untiled.coverage_01h_pct << " %, tiled " << tiles.coverage_01h_pct << " %\n";
  EXPECT_GE (tiles.coverage_01h_pct, untiled.coverage_01h_pct - 0.1);
}
