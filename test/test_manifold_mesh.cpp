/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The manifold output (FanMeshReconstruction's default): every edge in at most two
 * triangles running along it opposite ways, one fan around each vertex, closed shapes
 * closed and facing outward, open scans facing their sensor, borders kept open. The
 * figures are eval's measureTopology, eval_mesh.py's definitions.
 */

#include <pcl/surface/fan_mesh_tiler.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "eval/mesh_topology.h"
#include "fan_mesh_test_support.h"

#include <map>
#include <memory>
#include <set>

using namespace fan_mesh_test;

namespace {
/** The signed volume of \a mesh's triangles (positive when a closed mesh faces out). */
double
signedVolume (const pcl::PolygonMesh& mesh, const Cloud& cloud)
{
  double volume = 0.0;
  for (const pcl::Vertices& t : mesh.polygons) {
    const Eigen::Vector3d a = cloud[t.vertices[0]].getVector3fMap().cast<double>();
    const Eigen::Vector3d b = cloud[t.vertices[1]].getVector3fMap().cast<double>();
    const Eigen::Vector3d c = cloud[t.vertices[2]].getVector3fMap().cast<double>();
    volume += a.dot (b.cross (c)) / 6.0;
  }
  return (volume);
}

} // namespace

TEST (ManifoldMesh, ClosedShapesAreClosedOneComponentAndFaceOutward)
{
  for (const ClosedShapeCase& s : closedShapes()) {
    const ClosedShape r = meshClosedShape (*s.shape, 200);
    SCOPED_TRACE (s.name);
    expectManifold (r.topology);
    EXPECT_EQ (r.topology.components, 1u);
    EXPECT_EQ (r.topology.boundary_loops, 0u) << "watertight";
    EXPECT_EQ (r.topology.boundary_edge_pct, 0.0);
    EXPECT_EQ (r.statistics.components, 1u);
    EXPECT_EQ (r.statistics.closed_components, 1u);
    const double volume = signedVolume (r.mesh, *r.cloud);
    EXPECT_NEAR (volume, s.volume, 0.02 * s.volume) << "faces outward";
  }
}

TEST (ManifoldMesh, PlanarPatchIsOneComponentWithOneLoopAlongItsBorder)
{
  const Cloud::Ptr cloud = makeGrid (40, 40, 1.0);
  const pcl::PolygonMesh mesh = reconstruct (cloud);
  const auto topology =
      fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (mesh));
  expectManifold (topology);
  EXPECT_EQ (mesh.polygons.size(), 2u * 39u * 39u) << "the grid, each cell once";
  EXPECT_EQ (topology.components, 1u);
  EXPECT_EQ (topology.boundary_loops, 1u);
  EXPECT_DOUBLE_EQ (rectangleCoverage (mesh, 0.0f, 39.0f, 0.0f, 39.0f, 1e-4), 100.0);
  // The loop's vertices are the grid's border points, and only they.
  std::map<std::pair<pcl::index_t, pcl::index_t>, int> edges;
  for (const pcl::Vertices& t : mesh.polygons)
    for (int i = 0; i < 3; ++i) {
      pcl::index_t a = t.vertices[i], b = t.vertices[(i + 1) % 3];
      if (a > b)
        std::swap (a, b);
      ++edges[{a, b}];
    }
  std::set<pcl::index_t> border;
  for (const auto& [edge, count] : edges)
    if (count == 1) {
      border.insert (edge.first);
      border.insert (edge.second);
    }
  EXPECT_EQ (border.size(), 4u * 39u);
  for (const pcl::index_t v : border) {
    const pcl::PointXYZ& p = (*cloud)[v];
    EXPECT_TRUE (p.x == 0.0f || p.x == 39.0f || p.y == 0.0f || p.y == 39.0f)
        << p.x << " " << p.y;
  }
}

TEST (ManifoldMesh, WideHoleStaysOpenAndSmallOneIsClosed)
{
  // A plane with a 22 x 22 spacing hole (a loop of far more than the default 40 edges)
  // and a 2 x 2 one (a few edges).
  const auto in_hole = [] (int i, int j) {
    return ((i >= 19 && i <= 40 && j >= 19 && j <= 40) ||
            (i >= 5 && i <= 6 && j >= 5 && j <= 6));
  };
  const Cloud::Ptr cloud = makeGrid (60, 60, 1.0, in_hole);
  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (cloud, {}, &statistics);
  const auto topology =
      fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (mesh));
  expectManifold (topology);
  EXPECT_EQ (topology.components, 1u);
  EXPECT_EQ (topology.boundary_loops, 2u) << "the border and the wide hole";
  EXPECT_LT (rectangleCoverage (mesh, 22.0f, 37.0f, 22.0f, 37.0f, 0.1), 0.1);
  EXPECT_GT (rectangleCoverage (mesh, 4.0f, 7.0f, 4.0f, 7.0f, 1e-4), 99.9)
      << "the small hole is closed";
  EXPECT_GT (statistics.holes_filled, 0u);
  EXPECT_EQ (statistics.boundary_loops, 2u);
  // With hole filling off, the small hole stays open too.
  const pcl::PolygonMesh open =
      reconstruct (cloud, [] (Reconstruction& r) { r.setMaximumHoleSize (0); });
  EXPECT_EQ (fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (open))
                 .boundary_loops,
             3u);
}

TEST (ManifoldMesh, OpenScanFacesItsSensor)
{
  // One view of a sphere: a cap, open. Its cloud's sensor origin is the scanner's.
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  for (const double side : {1.0, -1.0}) {
    const fan_mesh_tools::ScanView view{Eigen::Vector3d (0.0, 0.0, 4.0 * side),
                                        Eigen::Vector3d::Zero()};
    fan_mesh_tools::ScanSettings settings;
    settings.rows = settings.cols = 150;
    Cloud::Ptr cloud (
        new Cloud (fan_mesh_tools::scan (fan_mesh_tools::targetOf (*sphere),
                                         std::vector<fan_mesh_tools::ScanView>{view},
                                         settings)));
    cloud->sensor_origin_ = Eigen::Vector4f (0.0f, 0.0f, 4.0f * side, 0.0f);
    const pcl::PolygonMesh mesh = reconstruct (cloud);
    const auto topology =
        fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (mesh));
    expectManifold (topology);
    EXPECT_EQ (topology.components, 1u);
    // The sensor sees the sphere's outside: a triangle faces it when it faces out of
    // the sphere (near the cap's rim, seen edge on, a triangle may point a little away
    // from the sensor itself).
    std::size_t outward = 0;
    double toward_sensor = 0.0;
    for (const pcl::Vertices& t : mesh.polygons) {
      const Eigen::Vector3f a = (*cloud)[t.vertices[0]].getVector3fMap();
      const Eigen::Vector3f b = (*cloud)[t.vertices[1]].getVector3fMap();
      const Eigen::Vector3f c = (*cloud)[t.vertices[2]].getVector3fMap();
      const Eigen::Vector3f normal = (b - a).cross (c - a), centre = (a + b + c) / 3.0f;
      outward += normal.dot (centre) > 0.0f;
      toward_sensor += normal.dot (cloud->sensor_origin_.head<3>() - centre);
    }
    EXPECT_EQ (outward, mesh.polygons.size()) << "sensor on side " << side;
    EXPECT_GT (toward_sensor, 0.0);
  }
}

TEST (ManifoldMesh, SameTrianglesForAnyThreadCountWithSmoothingToo)
{
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 6), 60000, 0.002)));
  const auto smoothed = [] (unsigned int threads) {
    return [threads] (Reconstruction& r) {
      r.setNumberOfThreads (threads);
      r.setSmoothing (Reconstruction::SmoothingPtr (new Reconstruction::Smoothing));
      r.getSmoothing()->setIterations (5);
    };
  };
  const pcl::PolygonMesh one = reconstruct (cloud, smoothed (1));
  const pcl::PolygonMesh two = reconstruct (cloud, smoothed (2));
  ASSERT_GT (one.polygons.size(), 100000u);
  ASSERT_EQ (one.polygons.size(), two.polygons.size());
  for (std::size_t t = 0; t < one.polygons.size(); ++t)
    ASSERT_EQ (one.polygons[t].vertices, two.polygons[t].vertices) << "triangle " << t;
  pcl::PointCloud<pcl::PointXYZ> positions;
  pcl::fromPCLPointCloud2 (one.cloud, positions);
  fan_mesh_tools::TriangleSoup soup = fan_mesh_tools::toTriangleSoup (one);
  expectManifold (fan_mesh_tools::measureTopology (soup));
}

TEST (ManifoldMesh, TiledMeshIsManifoldAcrossItsSeams)
{
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 6), 100000)));
  const auto tiled = [&] (unsigned int threads) {
    pcl::FanMeshTiler<pcl::PointXYZ> tiler;
    tiler.setInputCloud (cloud);
    tiler.setTileSize (0.6);
    tiler.setNumberOfThreads (threads);
    pcl::PolygonMesh mesh;
    tiler.reconstruct (mesh);
    EXPECT_GE (tiler.getStatistics().pieces, 16u);
    return (mesh);
  };
  const pcl::PolygonMesh one = tiled (1), two = tiled (2);
  const auto topology =
      fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (two));
  expectManifold (topology);
  EXPECT_EQ (topology.components, 1u);
  ASSERT_EQ (one.polygons.size(), two.polygons.size());
  for (std::size_t t = 0; t < one.polygons.size(); ++t)
    ASSERT_EQ (one.polygons[t].vertices, two.polygons[t].vertices) << "triangle " << t;
}

TEST (ManifoldMesh, StatisticsAddUp)
{
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 6), 30000)));
  pcl::FanMeshStatistics fans, manifold;
  const pcl::PolygonMesh fan_set = reconstruct (cloud, inFansMode(), &fans);
  const pcl::PolygonMesh mesh = reconstruct (cloud, {}, &manifold);
  EXPECT_EQ (manifold.candidates, fan_set.polygons.size())
      << "the candidates are the fan set";
  EXPECT_EQ (fans.candidates, 0u);
  EXPECT_EQ (manifold.triangles, mesh.polygons.size());
  // Each candidate is taken, refused or removed; the holes add their own triangles.
  const std::size_t not_taken = manifold.refused_edge + manifold.refused_overlap +
                                manifold.refused_orientation +
                                manifold.removed_extra_fans + manifold.removed_slivers;
  EXPECT_EQ (manifold.candidates - not_taken + manifold.hole_triangles,
             manifold.triangles);
  EXPECT_GE (manifold.components, 1u);
}

TEST (ManifoldMesh, FixedTrianglesLeadTheMeshAsTheyRun)
{
  // Half of a sphere's mesh given as fixed triangles (as an earlier piece of a cloud
  // meshed in pieces gives its seams): they lead the new mesh as they run, and the rest
  // is built around them into one manifold mesh facing out. Given turned the other way,
  // all of them are turned back with their component.
  const auto sphere = fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0);
  const Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (
      *sphere, fan_mesh_tools::viewsAround (*sphere, 6), 30000)));
  const pcl::PolygonMesh whole = reconstruct (cloud);
  auto fixed = std::make_shared<pcl::fan_mesh::FixedTriangles>();
  for (const pcl::Vertices& t : whole.polygons)
    if ((*cloud)[t.vertices[0]].x < 0.0f && (*cloud)[t.vertices[1]].x < 0.0f &&
        (*cloud)[t.vertices[2]].x < 0.0f)
      fixed->triangles.push_back ({static_cast<pcl::index_t> (t.vertices[0]),
                                   static_cast<pcl::index_t> (t.vertices[1]),
                                   static_cast<pcl::index_t> (t.vertices[2])});
  ASSERT_GT (fixed->triangles.size(), whole.polygons.size() / 3);
  auto turned = std::make_shared<pcl::fan_mesh::FixedTriangles> (*fixed);
  for (auto& t : turned->triangles)
    std::swap (t[1], t[2]);
  for (const bool turn : {false, true}) {
    SCOPED_TRACE (turn ? "given turned" : "given as they run");
    const auto& given = turn ? turned : fixed;
    const pcl::PolygonMesh mesh =
        reconstruct (cloud, [&] (Reconstruction& r) { r.setFixedTriangles (given); });
    ASSERT_GE (mesh.polygons.size(), fixed->triangles.size());
    for (std::size_t t = 0; t < fixed->triangles.size(); ++t)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ (mesh.polygons[t].vertices[c],
                   static_cast<std::uint32_t> (fixed->triangles[t][c]))
            << "triangle " << t;
    const auto topology =
        fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (mesh));
    expectManifold (topology);
    EXPECT_EQ (topology.components, 1u);
    EXPECT_GT (signedVolume (mesh, *cloud), 0.0);
    EXPECT_NEAR (static_cast<double> (mesh.polygons.size()),
                 static_cast<double> (whole.polygons.size()),
                 0.01 * static_cast<double> (whole.polygons.size()));
  }
  // A fixed triangle that is no triangle of the cloud's points is refused.
  auto bad = std::make_shared<pcl::fan_mesh::FixedTriangles> (*fixed);
  bad->triangles.push_back ({0, 1, static_cast<pcl::index_t> (cloud->size())});
  EXPECT_TRUE (reconstruct (cloud, [&] (Reconstruction& r) {
                 r.setFixedTriangles (bad);
               }).polygons.empty());
  bad->triangles.back() = {0, 0, 1};
  EXPECT_TRUE (reconstruct (cloud, [&] (Reconstruction& r) {
                 r.setFixedTriangles (bad);
               }).polygons.empty());
  // So is one over the vertices of another, in any order: it would be in it twice.
  const auto& first = fixed->triangles.front();
  bad->triangles.back() = {first[2], first[1], first[0]};
  EXPECT_TRUE (reconstruct (cloud, [&] (Reconstruction& r) {
                 r.setFixedTriangles (bad);
               }).polygons.empty());
  auto mismatched = std::make_shared<pcl::fan_mesh::FixedTriangles> (*fixed);
  mismatched->components.assign (3, 0);
  EXPECT_TRUE (reconstruct (cloud, [&] (Reconstruction& r) {
                 r.setFixedTriangles (mismatched);
               }).polygons.empty());
}
