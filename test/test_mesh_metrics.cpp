// Mesh metrics (the C++ twin of tools/eval_mesh.py): exact figures on hand-made meshes,
// exactness of TriangleDistance against brute force, coverage of meshes with known
// holes, the horse's spacing.
#include <pcl/io/ply_io.h>
#include <pcl/conversions.h>

#include <gtest/gtest.h>

#include "eval/mesh_metrics.h"
#include "fan_mesh_test_support.h"
#include "io/mesh_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

using namespace fan_mesh_tools;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Grid of nx unit-wide columns and rows of the given heights in the z = 0 plane; each
// cell is split along its diagonal, so unit rows give right-isosceles triangles (45,
// 45, 90 degrees: regular) and half-height rows give (26.6, 63.4, 90) triangles
// (irregular). skip(i, j) drops cell (i, j).
template <typename Skip>
TriangleSoup
makeGrid (int nx, const std::vector<double>& row_heights, Skip skip)
{
  TriangleSoup m;
  const int ny = static_cast<int> (row_heights.size());
  double y = 0.0;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i)
      m.vertices.emplace_back (static_cast<float> (i), static_cast<float> (y), 0.0f);
    if (j < ny)
      y += row_heights[j];
  }
  const auto id = [nx] (int i, int j) {
    return static_cast<std::uint32_t> (j * (nx + 1) + i);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (!skip (i, j)) {
        m.triangles.push_back ({id (i, j), id (i + 1, j), id (i + 1, j + 1)});
        m.triangles.push_back ({id (i, j), id (i + 1, j + 1), id (i, j + 1)});
      }
  return m;
}

const auto kKeepAll = [] (int, int) { return false; };

TriangleSoup
makeUnitGrid (int nx, int ny)
{
  return makeGrid (nx, std::vector<double> (ny, 1.0), kKeepAll);
}

// Latitude-longitude sphere mesh.
TriangleSoup
makeUvSphere (const Eigen::Vector3d& center, double radius, int rings, int segments)
{
  TriangleSoup m;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = kPi * r / rings, phi = 2.0 * kPi * s / segments;
      const Eigen::Vector3d d (std::sin (theta) * std::cos (phi),
                               std::sin (theta) * std::sin (phi),
                               std::cos (theta));
      m.vertices.emplace_back ((center + radius * d).cast<float>());
    }
  const auto id = [segments] (int r, int s) {
    return static_cast<std::uint32_t> (r * segments + (s % segments));
  };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      if (r > 0)
        m.triangles.push_back ({id (r, s), id (r + 1, s), id (r, s + 1)});
      if (r + 1 < rings)
        m.triangles.push_back ({id (r, s + 1), id (r + 1, s), id (r + 1, s + 1)});
    }
  return m; // the pole rows hold repeated vertices; only non-degenerate triangles are
            // emitted
}

// Independent brute-force distance: plane distance when the projection falls inside the
// triangle (barycentric test), otherwise the nearest of the three edges.
double
bruteDistance (const TriangleSoup& m, const Eigen::Vector3f& pf)
{
  const Eigen::Vector3d p = pf.cast<double>();
  const auto segment = [&p] (const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double len2 = (b - a).squaredNorm();
    const double t = len2 > 0 ? std::clamp ((p - a).dot (b - a) / len2, 0.0, 1.0) : 0.0;
    return (p - a - t * (b - a)).norm();
  };
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(),
                          b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    best = std::min ({best, segment (a, b), segment (b, c), segment (c, a)});
    const Eigen::Vector3d n = (b - a).cross (c - a);
    if (n.squaredNorm() == 0.0)
      continue;
    const Eigen::Vector3d q = p - n * (n.dot (p - a) / n.squaredNorm());
    const double u = (b - q).cross (c - q).dot (n), v = (c - q).cross (a - q).dot (n),
                 w = (a - q).cross (b - q).dot (n);
    if (u >= 0 && v >= 0 && w >= 0)
      best = std::min (best, (p - q).norm());
  }
  return best;
}

} // namespace

TEST (MeshMetrics, GridWithHalfHeightRowsGivesExactTopologyFigures)
{
  // 10 columns, 6 rows of which 2 are half height: 120 triangles, 80 of them regular.
  const TriangleSoup m = makeGrid (10, {1, 1, 0.5, 1, 0.5, 1}, kKeepAll);
  const MeshQuality q = evaluateTopology (m);
  EXPECT_EQ (q.vertices, 77u);
  EXPECT_EQ (q.triangles, 120u);
  EXPECT_EQ (q.duplicate_triangles, 0u);
  EXPECT_EQ (q.degenerate_triangles, 0u);
  EXPECT_NEAR (q.regular_pct, 100.0 * 80 / 120, 1e-9);
  EXPECT_NEAR (q.min_angle_median_deg, 45.0, 1e-6);
  // edges: horizontal 10 * 7 + vertical 11 * 6 + diagonals 60; boundary 2 * (10 + 6)
  EXPECT_EQ (q.topology.edges, 196u);
  EXPECT_NEAR (q.topology.boundary_edge_pct, 100.0 * 32 / 196, 1e-9);
  EXPECT_EQ (q.topology.nonmanifold_edge_pct, 0.0);
  EXPECT_NEAR (q.topology.area, 50.0, 1e-9);
  EXPECT_NEAR (q.tri_per_point, 120.0 / 77.0, 1e-12);
}

TEST (MeshMetrics, PlantedDuplicateAndDegenerateTrianglesAreCounted)
{
  TriangleSoup m = makeUnitGrid (4, 4);
  const Triangle t = m.triangles[7];
  m.triangles.push_back ({t[2], t[0], t[1]}); // same vertex set, other order
  EXPECT_EQ (evaluateTopology (m).duplicate_triangles, 1u);
  EXPECT_EQ (evaluateTopology (m).degenerate_triangles, 0u);
  m.triangles.push_back ({3, 9, 3});
  EXPECT_EQ (evaluateTopology (m).degenerate_triangles, 1u);
}

TEST (MeshMetrics, FinOnAnInteriorEdgeIsOneNonManifoldEdge)
{
  TriangleSoup m = makeUnitGrid (4, 4); // 56 edges, 16 on the boundary
  ASSERT_EQ (evaluateTopology (m).topology.edges, 56u);
  m.vertices.emplace_back (1.0f, 1.0f, 1.0f);
  m.triangles.push_back (
      {6, 7, static_cast<std::uint32_t> (m.vertices.size() - 1)}); // on edge 6-7
  const MeshQuality q = evaluateTopology (m);
  EXPECT_EQ (q.topology.edges, 58u);
  EXPECT_NEAR (q.topology.nonmanifold_edge_pct, 100.0 / 58, 1e-9);
  EXPECT_NEAR (q.topology.boundary_edge_pct, 100.0 * 18 / 58, 1e-9);
}

TEST (MeshMetrics, TriangleDistanceEqualsBruteForceForMixedTriangleSizes)
{
  std::mt19937 rng (5);
  std::uniform_real_distribution<float> unit (0.0f, 1.0f), small (-0.03f, 0.03f),
      wide (-1.0f, 3.0f);
  TriangleSoup m;
  const auto add = [&m] (const Eigen::Vector3f& a,
                         const Eigen::Vector3f& b,
                         const Eigen::Vector3f& c) {
    const auto i = static_cast<std::uint32_t> (m.vertices.size());
    m.vertices.insert (m.vertices.end(), {a, b, c});
    m.triangles.push_back ({i, i + 1, i + 2});
  };
  for (int i = 0; i < 400; ++i) { // small triangles in the unit cube
    const Eigen::Vector3f a (unit (rng), unit (rng), unit (rng));
    add (a,
         a + Eigen::Vector3f (small (rng), small (rng), small (rng)),
         a + Eigen::Vector3f (small (rng), small (rng), small (rng)));
  }
  for (int i = 0; i < 4; ++i) // large triangles spanning many cells
    add (Eigen::Vector3f (wide (rng), wide (rng), wide (rng)),
         Eigen::Vector3f (wide (rng), wide (rng), wide (rng)),
         Eigen::Vector3f (wide (rng), wide (rng), wide (rng)));
  add ({0.5f, 0.5f, 0.5f}, {0.6f, 0.6f, 0.6f}, {0.7f, 0.7f, 0.7f}); // collinear
  add ({0.2f, 0.8f, 0.3f}, {0.2f, 0.8f, 0.3f}, {0.2f, 0.8f, 0.3f}); // a point
  const TriangleDistance distance (m);
  std::uniform_real_distribution<float> around (-0.5f, 1.5f), far (-20.0f, 20.0f);
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3f p =
        i % 10 == 0 ? Eigen::Vector3f (far (rng), far (rng), far (rng))
                    : Eigen::Vector3f (around (rng), around (rng), around (rng));
    const double expected = bruteDistance (m, p);
    ASSERT_NEAR (distance.distance (p), expected, 1e-9 * (1.0 + expected))
        << "query " << i;
    EXPECT_TRUE (distance.within (p, expected * (1.0 + 1e-6) + 1e-9));
    EXPECT_FALSE (distance.within (p, expected * (1.0 - 1e-6) - 1e-9));
  }
}

TEST (MeshMetrics, MeanSpacingEqualsBruteForceOnVolumesLinesAndDuplicates)
{
  std::mt19937 rng (9);
  std::uniform_real_distribution<float> unit (0.0f, 1.0f);
  const auto brute = [] (const std::vector<Eigen::Vector3f>& pts) {
    double sum = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < pts.size(); ++j)
        if (j != i)
          best = std::min (
              best, (pts[i].cast<double>() - pts[j].cast<double>()).squaredNorm());
      sum += std::sqrt (best);
    }
    return sum / pts.size();
  };
  std::vector<Eigen::Vector3f> volume, line, clustered;
  for (int i = 0; i < 3000; ++i)
    volume.emplace_back (unit (rng), unit (rng), unit (rng));
  for (int i = 0; i < 3000; ++i)
    line.emplace_back (unit (rng), 0.5f * unit (rng) * 1e-3f, 2.0f);
  for (int i = 0; i < 1000; ++i) { // pairs of exact duplicates plus a far outlier
    clustered.emplace_back (unit (rng), unit (rng), 0.0f);
    clustered.push_back (clustered.back());
  }
  clustered.emplace_back (100.0f, 100.0f, 100.0f);
  for (const auto* pts : {&volume, &line, &clustered}) {
    const double expected = brute (*pts);
    EXPECT_NEAR (meanSpacing (*pts), expected, 1e-12 * expected);
  }
  EXPECT_GT (meanSpacing (clustered), 0.0); // only the outlier's distance counts
  EXPECT_EQ (meanSpacing ({Eigen::Vector3f::Zero()}), 0.0);
}

TEST (MeshMetrics, EmptyMeshHasInfiniteDistanceAndWorstFigures)
{
  const TriangleSoup empty;
  EXPECT_TRUE (
      std::isinf (TriangleDistance (empty).distance (Eigen::Vector3f::Zero())));
  EXPECT_FALSE (TriangleDistance (empty).within (Eigen::Vector3f::Zero(), 1e9));
  const MeshQuality q = evaluateAgainstMesh (empty, makeUnitGrid (5, 5), 1000);
  EXPECT_EQ (q.coverage_01h_pct, 0.0);
  EXPECT_TRUE (std::isinf (q.accuracy_mean_h));
  EXPECT_EQ (q.topology.boundary_edge_pct, 100.0);
  EXPECT_NEAR (q.spacing_h, 1.0, 1e-12);
}

TEST (MeshMetrics, MeshAgainstItselfIsFullyCoveredWithZeroError)
{
  const TriangleSoup m = makeUvSphere ({0.1, 0.2, -0.3}, 1.0, 60, 120);
  const MeshQuality q = evaluateAgainstMesh (m, m, 100000);
  EXPECT_EQ (q.coverage_005h_pct, 100.0);
  EXPECT_EQ (q.coverage_025h_pct, 100.0);
  EXPECT_LT (q.accuracy_max_h, 1e-4); // float rounding of the samples only
  EXPECT_LT (q.completeness_p99_h, 1e-4);
  EXPECT_NEAR (q.topology.area_ratio, 1.0, 1e-12);
}

TEST (MeshMetrics, HoleOfFourPercentOfTheAreaLowersCoverageByFourPoints)
{
  const std::vector<double> rows (100, 1.0);
  const TriangleSoup truth = makeGrid (100, rows, kKeepAll);
  const TriangleSoup holed = makeGrid (
      100, rows, [] (int i, int j) { return i >= 40 && i < 60 && j >= 40 && j < 60; });
  const MeshQuality q = evaluateAgainstMesh (holed, truth);
  EXPECT_NEAR (q.spacing_h, 1.0, 1e-12);
  EXPECT_NEAR (q.topology.area_ratio, 0.96, 1e-12);
  // Only a band t*h wide around the 80 h long rim adds to 96 %: <= 0.2 % at 0.25 h.
  EXPECT_NEAR (q.coverage_005h_pct, 96.0, 0.5);
  EXPECT_NEAR (q.coverage_01h_pct, 96.0, 0.5);
  EXPECT_NEAR (q.coverage_025h_pct, 96.0, 0.5);
  EXPECT_GT (q.completeness_p99_h, 1.0); // the farthest 1 % lie deep in the hole
  EXPECT_LT (q.accuracy_max_h, 1e-5);
}

TEST (MeshMetrics, AnalyticSphereFitsItsFineMesh)
{
  const Shape::ConstPtr sphere = makeSphere ({0.1, 0.2, -0.3}, 1.0);
  const TriangleSoup m = makeUvSphere ({0.1, 0.2, -0.3}, 1.0, 150, 300);
  const double h = meanSpacing (m.vertices);
  const MeshQuality q = evaluateAgainstShape (m, *sphere, h, 100000);
  EXPECT_EQ (q.coverage_025h_pct, 100.0);
  EXPECT_GT (q.coverage_005h_pct, 99.0);
  // The chord error is r (1 - cos (pi / 300)) = 5.5e-5 = 0.007 h here.
  EXPECT_LT (q.accuracy_max_h, 0.05);
  EXPECT_NEAR (q.topology.area_ratio, 1.0, 1e-3);
}

TEST (MeshMetrics, UtmMeshLoadsRelativeToAnOriginInDouble)
{
  // Double vertices 0.01 apart at 5e6, where float is 0.5 apart: relative to the
  // origin, exact to float.
  const std::string path =
      (std::filesystem::temp_directory_path() / "fan_mesh_metrics_utm.ply").string();
  std::ofstream (path)
      << "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double "
         "y\nproperty double z\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
         "5000000.01 4000000.02 10\n5000000.03 4000000.02 10\n5000000.01 4000000.05 "
         "10.5\n3 0 1 2\n";
  TriangleSoup loaded;
  ASSERT_TRUE (fan_mesh_test::readPlyMesh (
      path, loaded, Eigen::Vector3d (5000000.0, 4000000.0, 0.0)));
  ASSERT_EQ (loaded.vertices.size(), 3u);
  EXPECT_EQ (loaded.vertices[0],
             Eigen::Vector3f (static_cast<float> (5000000.01 - 5000000.0),
                              static_cast<float> (4000000.02 - 4000000.0),
                              10.0f));
  EXPECT_EQ (loaded.vertices[2],
             Eigen::Vector3f (static_cast<float> (5000000.01 - 5000000.0),
                              static_cast<float> (4000000.05 - 4000000.0),
                              10.5f));
  EXPECT_EQ (loaded.triangles.size(), 1u);
  std::filesystem::remove (path);
}

TEST (MeshMetrics, PlyRoundTripKeepsVerticesAndTriangles)
{
  const TriangleSoup m = makeGrid (3, {1, 0.5}, kKeepAll);
  pcl::PolygonMesh mesh;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const auto& v : m.vertices)
    cloud.push_back (pcl::PointXYZ (v.x(), v.y(), v.z()));
  pcl::toPCLPointCloud2 (cloud, mesh.cloud);
  for (const auto& t : m.triangles) {
    pcl::Vertices poly;
    poly.vertices.assign (t.begin(), t.end());
    mesh.polygons.push_back (poly);
  }
  const std::string dir = std::filesystem::temp_directory_path().string();
  ASSERT_EQ (pcl::io::savePLYFileBinary (dir + "/fan_mesh_metrics_b.ply", mesh), 0);
  ASSERT_EQ (pcl::io::savePLYFile (dir + "/fan_mesh_metrics_a.ply", mesh), 0);
  for (const std::string name :
       {"/fan_mesh_metrics_b.ply", "/fan_mesh_metrics_a.ply"}) {
    TriangleSoup loaded;
    ASSERT_TRUE (fan_mesh_test::readPlyMesh (dir + name, loaded)) << name;
    EXPECT_EQ (loaded.vertices, m.vertices) << name;
    EXPECT_EQ (loaded.triangles, m.triangles) << name;
    std::filesystem::remove (dir + name);
  }
  pcl::PolygonMesh none;
  std::string error;
  EXPECT_FALSE (loadMesh (dir + "/fan_mesh_metrics_missing.ply", none, error));
  {
    std::ofstream (dir + "/fan_mesh_metrics_zero.ply");
  } // zero bytes
  EXPECT_FALSE (loadMesh (dir + "/fan_mesh_metrics_zero.ply", none, error));
  std::filesystem::remove (dir + "/fan_mesh_metrics_zero.ply");
}

TEST (MeshMetrics, HorseSpacingAndTopologyMatchEvalMesh)
{
  const std::string path = std::string (FAN_MESH_SHARED_DATA_DIR) + "/horse.ply";
  if (!std::filesystem::exists (path))
    GTEST_SKIP() << path << " not found (shared data is not part of a checkout)";
  TriangleSoup horse;
  ASSERT_TRUE (fan_mesh_test::readPlyMesh (path, horse));
  ASSERT_EQ (horse.vertices.size(), 48485u);
  // Reference figures printed by
  //   /usr/bin/python3 /work/shared/tools/eval_mesh.py horse.ply horse.ply --json
  // (Open3D 0.16 on Debian 12): spacing_h, regular_pct, min_angle_median_deg, edges.
  EXPECT_NEAR (meanSpacing (horse.vertices),
               0.0006695228040804556,
               0.01 * 0.0006695228040804556);
  const MeshQuality q = evaluateTopology (horse);
  EXPECT_NEAR (q.regular_pct, 91.47845636614896, 1e-6);
  EXPECT_NEAR (q.min_angle_median_deg, 36.24811748019101, 1e-6);
  EXPECT_EQ (q.topology.edges, 145449u);
  EXPECT_EQ (q.topology.boundary_edge_pct, 0.0);
}
