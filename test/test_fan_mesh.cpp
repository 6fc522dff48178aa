/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * FanMeshReconstruction on inputs of known geometry: planes, holes, density jumps,
 * scans of analytic shapes; the API contract (indices, both reconstruct overloads,
 * point types, determinism).
 */

#include <pcl/common/io.h>
#include <pcl/surface/fan_mesh.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "eval/scan_simulator.h"
#include "fan_mesh_test_support.h"
#include "triangle_fan.h" // src/: the fan of one centre, tested on its own

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

using namespace fan_mesh_test;

namespace {
/** Angles (degrees) of the triangle (a, b, c). */
std::array<double, 3>
anglesOf (const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c)
{
  const auto angle = [] (const Eigen::Vector3f& p,
                         const Eigen::Vector3f& q,
                         const Eigen::Vector3f& r) {
    const Eigen::Vector3d u = (q - p).cast<double>(), w = (r - p).cast<double>();
    return (std::atan2 (u.cross (w).norm(), u.dot (w)) * 180.0 / M_PI);
  };
  return {angle (a, b, c), angle (b, c, a), angle (c, a, b)};
}

Eigen::Vector3f
centroidOf (const Cloud& cloud, const pcl::Vertices& t)
{
  return ((cloud[t.vertices[0]].getVector3fMap() +
           cloud[t.vertices[1]].getVector3fMap() +
           cloud[t.vertices[2]].getVector3fMap()) /
          3.0f);
}

struct ShapeResult {
  fan_mesh_tools::MeshQuality quality;
  pcl::FanMeshStatistics statistics;
};

ShapeResult
meshScan (const fan_mesh_tools::Shape& shape,
          int views,
          std::size_t points,
          const std::function<void (Reconstruction&)>& configure = {})
{
  Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (
      shape, fan_mesh_tools::viewsAround (shape, views), points)));
  ShapeResult result;
  const pcl::PolygonMesh mesh = reconstruct (cloud, configure, &result.statistics);
  result.quality = fan_mesh_tools::evaluateAgainstShape (
      fan_mesh_tools::toTriangleSoup (mesh), shape, spacingOf (*cloud), 100000);
  return (result);
}

/** A 60k-point scan of \a shape from the six axis views is covered at 0.1 h by the
 * fans, accurately, once. */
void
expectCoveredScan (const fan_mesh_tools::Shape& shape)
{
  const ShapeResult r = meshScan (shape, 6, 60000, inFansMode());
  EXPECT_GE (r.quality.coverage_01h_pct, 99.0);
  EXPECT_LE (r.quality.accuracy_mean_h, 0.05);
  EXPECT_EQ (r.quality.duplicate_triangles, 0u);
}
} // namespace

TEST (FanMeshReconstruction, RegularPlaneGivesRegularFans)
{
  const Cloud::Ptr cloud = makeGrid (40, 40, 1.0);
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (cloud, inFansMode(), &statistics);
  ASSERT_GT (mesh.polygons.size(), 2u * 39u * 39u);
  for (const pcl::Vertices& t : mesh.polygons) {
    ASSERT_EQ (t.vertices.size(), 3u);
    for (const double angle : anglesOf ((*cloud)[t.vertices[0]].getVector3fMap(),
                                        (*cloud)[t.vertices[1]].getVector3fMap(),
                                        (*cloud)[t.vertices[2]].getVector3fMap())) {
      EXPECT_GE (angle, 30.0 - 1e-3);
      EXPECT_LE (angle, 135.0 + 1e-3);
    }
    const Eigen::Vector3f c = centroidOf (*cloud, t);
    EXPECT_TRUE (c.x() > 0.0f && c.x() < 39.0f && c.y() > 0.0f && c.y() < 39.0f)
        << "triangle outside the grid";
  }
  EXPECT_EQ (triangleSet (mesh.polygons).size(), mesh.polygons.size())
      << "duplicate triangles";
  EXPECT_DOUBLE_EQ (rectangleCoverage (mesh, 0.0f, 39.0f, 0.0f, 39.0f, 1e-4), 100.0);
  EXPECT_EQ (statistics.triangles + statistics.duplicates_removed +
                 statistics.overlaps_skipped,
             statistics.triangles_before_tsr);
}

TEST (FanMeshReconstruction, WideHoleStaysOpen)
{
  // A 22 x 22 spacing hole is wider than the insertion reach (the 200 nearest
  // neighbours reach about 11 spacings on a hole's wall): its walls are boundaries.
  // Within the reach, a corner of the hole is cut (a wall point sees the adjacent wall
  // inside its open half-plane), never deeper than a few spacings; no triangle joins
  // opposite walls and the middle stays open.
  const auto in_hole = [] (int i, int j) {
    return (i >= 19 && i <= 40 && j >= 19 && j <= 40);
  };
  const Cloud::Ptr cloud = makeGrid (60, 60, 1.0, in_hole);
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (cloud, inFansMode(), &statistics);
  EXPECT_GT (statistics.fans_boundary, 0u);
  for (const pcl::Vertices& t : mesh.polygons) {
    const Eigen::Vector3f c = centroidOf (*cloud, t);
    // Depth of the centroid into the hole, whose walls are the lines 18 and 41.
    const float depth =
        std::min ({c.x() - 18.0f, 41.0f - c.x(), c.y() - 18.0f, 41.0f - c.y()});
    EXPECT_LT (depth, 3.0f) << "triangle reaches into the hole at " << c.transpose();
  }
  EXPECT_LT (rectangleCoverage (mesh, 22.0f, 37.0f, 22.0f, 37.0f, 0.1), 0.1);
  EXPECT_GT (rectangleCoverage (mesh, 0.0f, 59.0f, 0.0f, 17.0f, 1e-4), 99.9);
  // With a reach below the corner's span, the hole keeps its square corners.
  const pcl::PolygonMesh square = reconstruct (
      cloud, inFansMode ([] (Reconstruction& r) { r.setInsertionLimit (48); }));
  for (const pcl::Vertices& t : square.polygons) {
    const Eigen::Vector3f c = centroidOf (*cloud, t);
    EXPECT_FALSE (c.x() > 19.0f && c.x() < 40.0f && c.y() > 19.0f && c.y() < 40.0f)
        << c.transpose();
  }
}

TEST (FanMeshReconstruction, ShortReachKeepsSmallHoleOpen)
{
  const auto in_hole = [] (int i, int j) {
    return (i >= 14 && i <= 17 && j >= 14 && j <= 17);
  };
  const Cloud::Ptr cloud = makeGrid (32, 32, 1.0, in_hole);
  const pcl::PolygonMesh open = reconstruct (
      cloud, inFansMode ([] (Reconstruction& r) { r.setInsertionLimit (12); }));
  EXPECT_LT (rectangleCoverage (open, 14.2f, 16.8f, 14.2f, 16.8f, 0.1), 1.0);
  // With the default reach the hole's middle stays open too: a hole has no points to
  // insert.
  const pcl::PolygonMesh default_reach = reconstruct (cloud, inFansMode());
  EXPECT_LT (rectangleCoverage (default_reach, 14.8f, 16.2f, 14.8f, 16.2f, 0.1), 1.0);
}

TEST (FanMeshReconstruction, SparsePatchIsSpannedByFarInsertion)
{
  // Dense unit grid with a 10-spacing wide strip sampled 4x sparser: the strip's
  // triangles need neighbours beyond the K nearest, which all lie on the dense side.
  const Cloud::Ptr cloud (new Cloud);
  for (int j = 0; j <= 40; ++j)
    for (int i = 0; i <= 40; ++i) {
      const bool strip = i > 15 && i < 25;
      if (!strip || (j % 4 == 0 && i % 4 == 0))
        cloud->push_back (
            pcl::PointXYZ (static_cast<float> (i), static_cast<float> (j), 0.0f));
    }
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (cloud, inFansMode(), &statistics);
  EXPECT_GT (statistics.fans_searched_far, 0u);
  EXPECT_GT (statistics.fans_inserted, 0u);
  EXPECT_GT (rectangleCoverage (mesh, 0.0f, 40.0f, 0.0f, 40.0f, 1e-4), 99.5);
  const pcl::PolygonMesh short_reach = reconstruct (
      cloud, inFansMode ([] (Reconstruction& r) { r.setInsertionLimit (8); }));
  EXPECT_LT (rectangleCoverage (short_reach, 0.0f, 40.0f, 0.0f, 40.0f, 1e-4),
             rectangleCoverage (mesh, 0.0f, 40.0f, 0.0f, 40.0f, 1e-4) - 1.0);
}

TEST (FanMeshReconstruction, SphereScanIsCovered)
{
  expectCoveredScan (*fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0));
}

TEST (FanMeshReconstruction, TorusScanIsCovered)
{
  expectCoveredScan (*fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35));
}

TEST (FanMeshReconstruction, CubeScanKeepsSharpEdgesCovered)
{
  expectCoveredScan (*fan_mesh_tools::makeBox (Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Constant (1.0)));
}

TEST (FanMeshReconstruction, SharpEdgeRuleRunsOnCubeAndCostsNoCoverage)
{
  // With the paper's insertion rule and no reach beyond K, fans on a cube scanned from
  // 14 views (interleaved grids) keep wide gaps; the sharp-edge rule then rebuilds
  // their plane.
  const auto cube = fan_mesh_tools::makeBox (Eigen::Vector3d::Zero(),
                                             Eigen::Vector3d::Constant (1.0));
  const auto paper = [] (bool rebuild) {
    return [rebuild] (Reconstruction& r) {
      r.setOutputMode (Reconstruction::OutputMode::fans);
      r.setInsertionRule (pcl::fan_mesh::InsertionRule::regular_split);
      r.setInsertionLimit (r.getK());
      r.setSharpEdgeRebuild (rebuild);
    };
  };
  const ShapeResult with_rule = meshScan (*cube, 14, 60000, paper (true));
  const ShapeResult without = meshScan (*cube, 14, 60000, paper (false));
  EXPECT_GT (with_rule.statistics.fans_sharp_edge_tried, 100u);
  EXPECT_GT (with_rule.statistics.fans_sharp_edge, 0u);
  EXPECT_EQ (without.statistics.fans_sharp_edge_tried, 0u);
  EXPECT_GE (with_rule.quality.coverage_01h_pct,
             without.quality.coverage_01h_pct - 0.05);
  EXPECT_LE (with_rule.quality.accuracy_mean_h, without.quality.accuracy_mean_h * 1.05);
}

TEST (FanMeshReconstruction, HonoursIndices)
{
  const Cloud::Ptr cloud = makeGrid (30, 30, 1.0);
  pcl::IndicesPtr left (new pcl::Indices);
  for (std::size_t i = 0; i < cloud->size(); ++i)
    if ((*cloud)[i].x < 14.5f)
      left->push_back (static_cast<pcl::index_t> (i));
  Reconstruction fan_mesh;
  fan_mesh.setInputCloud (cloud);
  fan_mesh.setIndices (left);
  pcl::PolygonMesh mesh;
  fan_mesh.reconstruct (mesh);
  ASSERT_FALSE (mesh.polygons.empty());
  EXPECT_EQ (mesh.cloud.width * mesh.cloud.height, cloud->size())
      << "the output keeps the whole input cloud";
  for (const pcl::Vertices& t : mesh.polygons)
    for (const pcl::index_t v : t.vertices)
      EXPECT_LT ((*cloud)[v].x, 14.5f);
  EXPECT_EQ (fan_mesh.getStatistics().points, left->size());
  EXPECT_GT (rectangleCoverage (mesh, 0.0f, 14.0f, 0.0f, 29.0f, 1e-4), 99.9);
}

TEST (FanMeshReconstruction, StatisticsSayWhatThePointsCount)
{
  // 900 grid points, 3 of them not finite, and 60 copies: 20 positions copied 3 times.
  const Cloud::Ptr cloud = makeGrid (30, 30, 1.0);
  for (int i = 0; i < 3; ++i)
    (*cloud)[100 + i].x = std::numeric_limits<float>::quiet_NaN();
  for (int c = 0; c < 20; ++c)
    for (int i = 0; i < 3; ++i)
      cloud->push_back ((*cloud)[static_cast<std::size_t> (200 + 17 * c)]);
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (cloud, {}, &statistics);
  EXPECT_EQ (statistics.input_points, 960u);
  EXPECT_EQ (statistics.points, 957u);
  EXPECT_EQ (statistics.copies, 60u);
  for (const pcl::Vertices& t : mesh.polygons)
    for (const pcl::index_t v : t.vertices)
      EXPECT_LT (v, 900) << "a copy is in a triangle";
  std::ostringstream printed;
  printed << statistics;
  EXPECT_NE (
      printed.str().find ("957 finite of 960 given, 60 of them copies of another"),
      std::string::npos)
      << printed.str();
}

TEST (FanMeshReconstruction, CopiesOfPointsChangeNoTriangle)
{
  // A sphere scan, then the same with 10 % of its points copied at random and 20,000
  // copies of one point appended: the same triangles, in the same order, in both
  // outputs, with smoothing too.
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  const Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (
      *sphere, fan_mesh_tools::viewsAround (*sphere, 6), 20000)));
  const Cloud::Ptr copied (new Cloud (*cloud));
  std::mt19937 rng (11);
  std::uniform_int_distribution<std::size_t> any (0, cloud->size() - 1);
  for (std::size_t i = 0; i < cloud->size() / 10; ++i)
    copied->push_back ((*cloud)[any (rng)]);
  for (int i = 0; i < 20000; ++i)
    copied->push_back ((*cloud)[123]);
  for (const bool fans : {false, true})
    for (const bool smoothing : {false, true}) {
      const auto configure = [&] (Reconstruction& r) {
        if (fans)
          r.setOutputMode (Reconstruction::OutputMode::fans);
        if (smoothing)
          r.setSmoothing (pcl::make_shared<Reconstruction::Smoothing>());
      };
      pcl::FanMeshStatistics statistics;
      const pcl::PolygonMesh plain = reconstruct (cloud, configure);
      const pcl::PolygonMesh with_copies = reconstruct (copied, configure, &statistics);
      ASSERT_GT (plain.polygons.size(), cloud->size());
      EXPECT_EQ (statistics.copies, copied->size() - cloud->size());
      EXPECT_TRUE (orderedTriangles (plain.polygons) ==
                   orderedTriangles (with_copies.polygons))
          << plain.polygons.size() << " triangles against "
          << with_copies.polygons.size() << ", fans " << fans << ", smoothing "
          << smoothing;
    }
}

TEST (FanMeshReconstruction, BothReconstructOverloadsAgreeAndAreDeterministic)
{
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.4);
  Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 8), 20000)));
  Reconstruction fan_mesh;
  fan_mesh.setInputCloud (cloud);
  pcl::PolygonMesh mesh;
  fan_mesh.reconstruct (mesh);
  std::vector<pcl::Vertices> polygons;
  fan_mesh.reconstruct (polygons);
  ASSERT_EQ (polygons.size(), mesh.polygons.size());
  for (std::size_t i = 0; i < polygons.size(); ++i)
    EXPECT_EQ (polygons[i].vertices, mesh.polygons[i].vertices);
  const pcl::PolygonMesh again = reconstruct (cloud);
  EXPECT_EQ (triangleSet (again.polygons), triangleSet (mesh.polygons));
}

TEST (FanMeshReconstruction, AMeshReusedForTheNextCloudHoldsItsTrianglesAlone)
{
  // A mesh reconstructed into again (a sensor's frames, one after another) keeps its
  // polygons' storage, and holds exactly what a fresh mesh would: after a larger cloud
  // and after a smaller one, and none after a cloud with no point to mesh.
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.4);
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  const Cloud::Ptr large (new Cloud (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 8), 20000)));
  const Cloud::Ptr small (new Cloud (fan_mesh_tools::scanToSize (
      *sphere, fan_mesh_tools::viewsAround (*sphere, 6), 3000)));
  Reconstruction fan_mesh;
  pcl::PolygonMesh reused;
  for (const Cloud::Ptr& cloud : {large, small, large}) {
    fan_mesh.setInputCloud (cloud);
    fan_mesh.reconstruct (reused);
    const pcl::PolygonMesh fresh = reconstruct (cloud);
    ASSERT_EQ (reused.polygons.size(), fresh.polygons.size());
    for (std::size_t i = 0; i < fresh.polygons.size(); ++i)
      ASSERT_EQ (reused.polygons[i].vertices, fresh.polygons[i].vertices);
    EXPECT_EQ (reused.cloud.width * reused.cloud.height, cloud->size());
  }
  const Cloud::Ptr nothing (new Cloud);
  nothing->push_back (pcl::PointXYZ (std::numeric_limits<float>::quiet_NaN(), 0, 0));
  fan_mesh.setInputCloud (nothing);
  fan_mesh.reconstruct (reused);
  EXPECT_TRUE (reused.polygons.empty());
}

TEST (FanMeshReconstruction, OtherPointTypesKeepTheirFields)
{
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZRGB>);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      pcl::PointXYZRGB p (static_cast<std::uint8_t> (i * 10), 7, 200);
      p.x = static_cast<float> (i);
      p.y = static_cast<float> (j);
      p.z = 0.0f;
      cloud->push_back (p);
    }
  pcl::FanMeshReconstruction<pcl::PointXYZRGB> fan_mesh;
  fan_mesh.setInputCloud (cloud);
  pcl::PolygonMesh mesh;
  fan_mesh.reconstruct (mesh);
  EXPECT_GE (mesh.polygons.size(), 2u * 19u * 19u);
  pcl::PointCloud<pcl::PointXYZRGB> back;
  pcl::fromPCLPointCloud2 (mesh.cloud, back);
  ASSERT_EQ (back.size(), cloud->size());
  EXPECT_EQ (back[25].r, (*cloud)[25].r);
  EXPECT_EQ (back[25].b, 200);

  pcl::PointCloud<pcl::PointNormal>::Ptr with_normals (
      new pcl::PointCloud<pcl::PointNormal>);
  pcl::copyPointCloud (*cloud, *with_normals);
  pcl::FanMeshReconstruction<pcl::PointNormal> normal_mesh;
  normal_mesh.setInputCloud (with_normals);
  std::vector<pcl::Vertices> polygons;
  normal_mesh.reconstruct (polygons);
  EXPECT_EQ (triangleSet (polygons), triangleSet (mesh.polygons))
      << "the point type does not change the mesh";
}

TEST (TriangleFan, OrdersNeighboursCounterClockwiseAboutTheNormal)
{
  pcl::fan_mesh::TriangleFan fan;
  std::vector<pcl::fan_mesh::Neighbor> neighbors;
  const int k = 8;
  for (int i = 0; i < k; ++i) {
    // A regular octagon, listed out of order, slightly tilted out of the xy plane.
    const double a = 2.0 * M_PI * ((i * 3) % k) / k;
    const Eigen::Vector3f offset (static_cast<float> (std::cos (a)),
                                  static_cast<float> (std::sin (a)),
                                  0.05f * static_cast<float> (std::cos (a)));
    neighbors.push_back ({i + 1, offset, offset.squaredNorm()});
  }
  ASSERT_TRUE (fan.organizeNeighbors (neighbors, k));
  EXPECT_FALSE (fan.remeshWithinFan());
  EXPECT_FALSE (fan.hasWideGap());
  EXPECT_EQ (fan.markBoundary(), 0u);
  ASSERT_EQ (fan.size(), static_cast<std::size_t> (k));
  for (std::size_t i = 0; i < fan.size(); ++i) {
    EXPECT_NEAR (fan.gapAngle (i), 2.0 * M_PI / k, 1e-3);
    ASSERT_TRUE (fan.emits (i));
    // Triangle (0, Pi, Pi+1) turns counter-clockwise about the fan normal.
    const auto& a = neighbors[fan.neighborIndex (i) - 1].offset;
    const auto& b = neighbors[fan.neighborIndex ((i + 1) % fan.size()) - 1].offset;
    EXPECT_GT (a.cross (b).dot (fan.normal()), 0.0f);
  }
}

TEST (TriangleFan, DropsNeighbourAtNarrowAngleAndInsertsIntoWideOne)
{
  pcl::fan_mesh::TriangleFan fan;
  std::vector<pcl::fan_mesh::Neighbor> neighbors;
  const auto add = [&] (int index, double degrees, float radius) {
    const double a = degrees * M_PI / 180.0;
    const Eigen::Vector3f offset (radius * static_cast<float> (std::cos (a)),
                                  radius * static_cast<float> (std::sin (a)),
                                  0.0f);
    neighbors.push_back ({index, offset, offset.squaredNorm()});
  };
  // Six at 0, 10, 60, 120, 170, 210 degrees: 0-10 is below 30 degrees, 210-360 above
  // 135 degrees.
  add (1, 0, 1.0f);
  add (2, 10, 1.1f);
  add (3, 60, 1.0f);
  add (4, 120, 1.0f);
  add (5, 170, 1.0f);
  add (6, 210, 1.0f);
  add (7, 300, 2.5f); // a further neighbour inside the wide angle
  ASSERT_TRUE (fan.organizeNeighbors (neighbors, 6));
  EXPECT_TRUE (fan.remeshWithinFan());
  EXPECT_EQ (fan.size(), 5u);
  for (std::size_t i = 0; i < fan.size(); ++i)
    EXPECT_NE (fan.neighborIndex (i), 2)
        << "the farther of the two close neighbours is dropped";
  ASSERT_TRUE (fan.hasWideGap());
  EXPECT_EQ (fan.adjustNeighbors (neighbors, 6), 1u);
  EXPECT_FALSE (fan.hasWideGap());
  EXPECT_EQ (fan.markBoundary(), 0u);
}

TEST (TriangleFan, BoundaryGapEmitsNoTriangle)
{
  pcl::fan_mesh::TriangleFan fan;
  std::vector<pcl::fan_mesh::Neighbor> neighbors;
  for (int i = 0; i <= 4; ++i) // a half fan: 0 to 180 degrees
  {
    const double a = M_PI * i / 4.0;
    const Eigen::Vector3f offset (
        static_cast<float> (std::cos (a)), static_cast<float> (std::sin (a)), 0.0f);
    neighbors.push_back ({i + 1, offset, offset.squaredNorm()});
  }
  ASSERT_TRUE (fan.organizeNeighbors (neighbors, neighbors.size()));
  EXPECT_EQ (fan.adjustNeighbors (neighbors, neighbors.size()), 0u);
  EXPECT_FALSE (fan.rebuildPlane());
  EXPECT_EQ (fan.markBoundary(), 1u);
  std::size_t emitted = 0;
  for (std::size_t i = 0; i < fan.size(); ++i)
    emitted += fan.emits (i);
  EXPECT_EQ (emitted, 4u)
      << "four triangles on the half fan, none across the open half";
}

TEST (TriangleFan, RebuildPlaneClosesAFanTheFitPlaneLeavesOpen)
{
  // Neighbours whose smallest-eigenvalue plane leaves a wide gap that no neighbour
  // fills, while the plane of the largest eigenvalue orders them into a closed fan
  // (found by a random search).
  const std::vector<Eigen::Vector3f> offsets = {{0.131653f, 0.324596f, 0.527818f},
                                                {-0.511793f, -0.14562f, -0.482618f},
                                                {-0.707715f, -0.16477f, 1.01526f},
                                                {0.435477f, -0.387331f, -1.64964f},
                                                {-1.7837f, -0.0206384f, 2.61929f},
                                                {-1.07338f, -0.27494f, -3.76437f},
                                                {0.528175f, 0.0543031f, 4.44817f},
                                                {0.340824f, -0.348429f, -4.87152f}};
  std::vector<pcl::fan_mesh::Neighbor> neighbors;
  for (std::size_t i = 0; i < offsets.size(); ++i)
    neighbors.push_back (
        {static_cast<pcl::index_t> (i + 1), offsets[i], offsets[i].squaredNorm()});
  pcl::fan_mesh::TriangleFan fan;
  ASSERT_TRUE (fan.organizeNeighbors (neighbors, neighbors.size()));
  fan.remeshWithinFan();
  ASSERT_TRUE (fan.hasWideGap());
  EXPECT_EQ (fan.adjustNeighbors (neighbors, neighbors.size()), 0u);
  const Eigen::Vector3f fit_normal = fan.normal();
  EXPECT_TRUE (fan.rebuildPlane());
  EXPECT_FALSE (fan.hasWideGap());
  EXPECT_LT (std::abs (fan.normal().dot (fit_normal)), 1e-3f)
      << "the rebuilt plane is another eigenvector's";
  EXPECT_EQ (fan.markBoundary(), 0u);

  pcl::fan_mesh::FanParameters off;
  off.sharp_edge_rebuild = false;
  pcl::fan_mesh::TriangleFan plain (off);
  ASSERT_TRUE (plain.organizeNeighbors (neighbors, neighbors.size()));
  plain.remeshWithinFan();
  EXPECT_FALSE (plain.rebuildPlane()) << "switched off, the rule does nothing";
}
