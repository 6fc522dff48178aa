/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The Triangle Selection Record and the mesh filter built on it.
 */

#include <pcl/surface/triangle_selection_filter.h>
#include <pcl/surface/triangle_selection_record.h>
#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace {
pcl::Vertices
polygon (std::initializer_list<pcl::index_t> v)
{
  pcl::Vertices p;
  p.vertices.assign (v.begin(), v.end());
  return (p);
}

/** A mesh over an n x n unit grid, two triangles per cell. */
pcl::PolygonMesh::Ptr
gridMesh (int n)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      cloud.push_back (
          pcl::PointXYZ (static_cast<float> (i), static_cast<float> (j), 0.0f));
  pcl::PolygonMesh::Ptr mesh (new pcl::PolygonMesh);
  pcl::toPCLPointCloud2 (cloud, mesh->cloud);
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const pcl::index_t a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      mesh->polygons.push_back (polygon ({a, b, d}));
      mesh->polygons.push_back (polygon ({a, d, c}));
    }
  return (mesh);
}
} // namespace

TEST (TriangleSelectionRecord, AllSixVertexOrdersCollapseToOne)
{
  pcl::TriangleSelectionRecord record;
  std::array<pcl::index_t, 3> t{4, 17, 9};
  std::sort (t.begin(), t.end());
  int inserted = 0;
  do
    inserted += record.insert (t[0], t[1], t[2]);
  while (std::next_permutation (t.begin(), t.end()));
  EXPECT_EQ (inserted, 1);
  EXPECT_EQ (record.size(), 1u);
  EXPECT_TRUE (record.contains (17, 4, 9));
  EXPECT_FALSE (record.contains (4, 9, 18));
  ASSERT_EQ (record.triangles().size(), 1u);
  const std::array<pcl::index_t, 3> sorted{4, 9, 17};
  EXPECT_EQ (record.triangles()[0], sorted);
}

TEST (TriangleSelectionRecord, DegenerateTrianglesAreNeverRecorded)
{
  pcl::TriangleSelectionRecord record;
  const auto never = [] (pcl::index_t, pcl::index_t, pcl::index_t, pcl::index_t) {
    return (false);
  };
  EXPECT_EQ (record.insert (3, 3, 5, never),
             pcl::TriangleSelectionRecord::Outcome::degenerate);
  EXPECT_EQ (record.insert (-1, 3, 5, never),
             pcl::TriangleSelectionRecord::Outcome::degenerate);
  EXPECT_EQ (record.size(), 0u);
}

TEST (TriangleSelectionRecord, ThreeLevelsKeepDistinctTrianglesApart)
{
  // Many triangles sharing first and second vertices: each distinct set is recorded
  // exactly once.
  pcl::TriangleSelectionRecord record (4);
  std::mt19937 rng (5);
  std::uniform_int_distribution<pcl::index_t> vertex (0, 30);
  std::set<std::array<pcl::index_t, 3>> truth;
  for (int i = 0; i < 5000; ++i) {
    std::array<pcl::index_t, 3> t{vertex (rng), vertex (rng), vertex (rng)};
    const bool inserted = record.insert (t[0], t[1], t[2]);
    std::sort (t.begin(), t.end());
    const bool valid = t[0] != t[1] && t[1] != t[2];
    EXPECT_EQ (inserted, valid && truth.insert (t).second);
  }
  EXPECT_EQ (record.size(), truth.size());
  const auto listed = record.triangles();
  const std::set<std::array<pcl::index_t, 3>> listed_set (listed.begin(), listed.end());
  EXPECT_EQ (listed_set, truth);
}

TEST (TriangleSelectionRecord, OverlapRuleSkipsSameSideOfSharedEdge)
{
  // Edge (0, 1) along x. Vertex 2 above it, 3 above it too (same side), 4 below it
  // (other side).
  const std::vector<Eigen::Vector3f> p = {
      {0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.3f, 0.8f, 0.1f}, {0.5f, -1, 0}};
  const auto same_side = [&] (pcl::index_t x,
                              pcl::index_t y,
                              pcl::index_t z_recorded,
                              pcl::index_t z_new) {
    return (
        pcl::TriangleSelectionRecord::sameSide (p[x], p[y], p[z_recorded], p[z_new]));
  };
  pcl::TriangleSelectionRecord record;
  using Outcome = pcl::TriangleSelectionRecord::Outcome;
  EXPECT_EQ (record.insert (0, 1, 2, same_side), Outcome::inserted);
  EXPECT_EQ (record.insert (1, 0, 3, same_side), Outcome::overlap);
  EXPECT_EQ (record.insert (0, 4, 1, same_side), Outcome::inserted)
      << "the neighbour across the edge is kept";
  EXPECT_EQ (record.insert (2, 1, 0, same_side), Outcome::duplicate);
  // Triangles sharing only the second and third vertices are not compared (the paper's
  // partial step).
  EXPECT_EQ (record.insert (3, 1, 2, same_side), Outcome::inserted);
  EXPECT_EQ (record.size(), 3u);
  // A degenerate edge never reports an overlap.
  EXPECT_FALSE (pcl::TriangleSelectionRecord::sameSide (p[0], p[0], p[2], p[3]));
}

TEST (TriangleSelectionFilter, RemovesPlantedDuplicatesAndKeepsTheRest)
{
  const pcl::PolygonMesh::Ptr clean = gridMesh (20);
  pcl::PolygonMesh::Ptr planted (new pcl::PolygonMesh (*clean));
  std::mt19937 rng (9);
  std::size_t added = 0;
  for (std::size_t i = 0; i < clean->polygons.size(); i += 5) {
    pcl::Vertices copy = clean->polygons[i];
    std::shuffle (copy.vertices.begin(), copy.vertices.end(), rng);
    planted->polygons.push_back (copy);
    ++added;
  }
  planted->polygons.push_back (polygon ({0, 1, 2, 3})); // a quad passes through
  planted->polygons.push_back (polygon ({0, 0, 5}));    // degenerate: removed
  planted->polygons.push_back (
      polygon ({0, 1, 9999})); // index outside the cloud: removed
  std::shuffle (planted->polygons.begin() + static_cast<long> (clean->polygons.size()),
                planted->polygons.end(),
                rng);

  pcl::TriangleSelectionFilter filter;
  filter.setInputMesh (planted);
  pcl::PolygonMesh out;
  filter.process (out);
  EXPECT_EQ (filter.getDuplicatesRemoved(), added);
  EXPECT_EQ (filter.getInvalidRemoved(), 2u);
  EXPECT_EQ (out.polygons.size(), clean->polygons.size() + 1);
  for (std::size_t i = 0; i < clean->polygons.size(); ++i)
    EXPECT_EQ (out.polygons[i].vertices, clean->polygons[i].vertices)
        << "first occurrences keep their order";
  EXPECT_EQ (out.cloud.data, clean->cloud.data);
}

TEST (TriangleSelectionFilter, OverlapSkippingRemovesFoldedTriangles)
{
  // A clean grid mesh has no overlap; adding for every cell the other diagonal's
  // triangles adds triangles that fold over kept ones.
  const pcl::PolygonMesh::Ptr clean = gridMesh (10);
  pcl::TriangleSelectionFilter filter;
  filter.setSkipOverlaps (true);
  filter.setInputMesh (clean);
  pcl::PolygonMesh out;
  filter.process (out);
  EXPECT_EQ (out.polygons.size(), clean->polygons.size())
      << "a manifold mesh loses nothing";
  EXPECT_EQ (filter.getOverlapsSkipped(), 0u);

  pcl::PolygonMesh::Ptr folded (new pcl::PolygonMesh (*clean));
  const int n = 10;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const pcl::index_t a = j * n + i, b = a + 1, c = a + n;
      folded->polygons.push_back (
          polygon ({a, b, c})); // shares edge (a, b) with (a, b, d) on the same side
    }
  filter.setInputMesh (folded);
  filter.process (out);
  EXPECT_EQ (filter.getOverlapsSkipped(), static_cast<std::size_t> ((n - 1) * (n - 1)));
  EXPECT_EQ (out.polygons.size(), clean->polygons.size());
}

TEST (TriangleSelectionFilter, OverlapsAreFoundOnDoubleCoordinates)
{
  // The folded grid of OverlapSkippingRemovesFoldedTriangles, its cloud stored as
  // doubles (as meshes written by other tools are): the side test must read them.
  const int n = 10;
  pcl::PolygonMesh::Ptr folded (new pcl::PolygonMesh (*gridMesh (n)));
  const std::size_t clean_size = folded->polygons.size();
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const pcl::index_t a = j * n + i, b = a + 1, c = a + n;
      folded->polygons.push_back (polygon ({a, b, c}));
    }
  pcl::PCLPointCloud2& cloud = folded->cloud;
  pcl::PCLPointCloud2 doubles;
  doubles.width = cloud.width;
  doubles.height = cloud.height;
  doubles.point_step = 24;
  doubles.row_step = doubles.point_step * doubles.width;
  for (int a = 0; a < 3; ++a) {
    pcl::PCLPointField field;
    field.name = std::string (1, static_cast<char> ('x' + a));
    field.offset = 8 * a;
    field.datatype = pcl::PCLPointField::FLOAT64;
    field.count = 1;
    doubles.fields.push_back (field);
  }
  pcl::PointCloud<pcl::PointXYZ> points;
  pcl::fromPCLPointCloud2 (cloud, points);
  for (const auto& p : points)
    for (const double value : {static_cast<double> (p.x),
                               static_cast<double> (p.y),
                               static_cast<double> (p.z)}) {
      const auto* bytes = reinterpret_cast<const std::uint8_t*> (&value);
      doubles.data.insert (doubles.data.end(), bytes, bytes + sizeof (value));
    }
  cloud = doubles;

  pcl::TriangleSelectionFilter filter;
  filter.setSkipOverlaps (true);
  filter.setInputMesh (folded);
  pcl::PolygonMesh out;
  filter.process (out);
  EXPECT_EQ (filter.getOverlapsSkipped(), static_cast<std::size_t> ((n - 1) * (n - 1)));
  EXPECT_EQ (out.polygons.size(), clean_size);
}
