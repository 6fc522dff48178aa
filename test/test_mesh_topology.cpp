// Mesh-ness figures (eval/mesh_topology.h) on hand-made meshes, each figure against the
// count by hand; every expectation here is also what ../shared/tools/eval_mesh.py's
// main () and topology () give for the same triangles.
#include <gtest/gtest.h>

#include "eval/mesh_topology.h"

#include <cmath>
#include <initializer_list>

using namespace fan_mesh_tools;

namespace {

/** \a triangles over vertices 0 .. n - 1 placed on a unit circle in the z = 0 plane
 * (the figures but the area do not depend on the positions). */
TriangleSoup
makeMesh (int n, std::initializer_list<Triangle> triangles)
{
  TriangleSoup m;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * i / n;
    m.vertices.emplace_back (
        static_cast<float> (std::cos (a)), static_cast<float> (std::sin (a)), 0.0f);
  }
  m.triangles = triangles;
  return (m);
}

/** The unit tetrahedron (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), every face seen
 * counter-clockwise from outside. */
TriangleSoup
makeTetrahedron ()
{
  TriangleSoup m;
  m.vertices = {
      {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return (m);
}

/** An n x n grid of unit squares in the z = 0 plane, two triangles each, all counter-
 * clockwise seen from +z, without the square (hole, hole) when hole >= 0. */
TriangleSoup
makeGrid (int n, int hole = -1)
{
  TriangleSoup m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices.emplace_back (static_cast<float> (i), static_cast<float> (j), 0.0f);
  const auto id = [n] (int i, int j) {
    return static_cast<std::uint32_t> (j * (n + 1) + i);
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (i != hole || j != hole) {
        m.triangles.push_back ({id (i, j), id (i + 1, j), id (i + 1, j + 1)});
        m.triangles.push_back ({id (i, j), id (i + 1, j + 1), id (i, j + 1)});
      }
  return (m);
}

} // namespace

TEST (MeshTopology, TetrahedronIsClosedConsistentAndOneComponent)
{
  const MeshTopology t = measureTopology (makeTetrahedron());
  EXPECT_EQ (t.edges, 6u);
  EXPECT_EQ (t.boundary_edge_pct, 0.0);
  EXPECT_EQ (t.nonmanifold_edge_pct, 0.0);
  EXPECT_EQ (t.used_vertices, 4u);
  EXPECT_EQ (t.nonmanifold_vertex_pct, 0.0);
  EXPECT_EQ (t.inconsistent_edge_pct, 0.0);
  EXPECT_EQ (t.components, 1u);
  EXPECT_EQ (t.boundary_loops, 0u);
  // three right triangles of legs 1, and an equilateral one of side sqrt (2)
  EXPECT_NEAR (t.area, 1.5 + std::sqrt (3.0) / 2.0, 1e-12);
  EXPECT_EQ (t.area_ratio, 0.0);
}

TEST (MeshTopology, OneFlippedFaceOfTheTetrahedronMakesItsThreeEdgesInconsistent)
{
  TriangleSoup m = makeTetrahedron();
  m.triangles[0] = {0, 1, 2};
  const MeshTopology t = measureTopology (m);
  EXPECT_NEAR (t.inconsistent_edge_pct, 100.0 * 3 / 6, 1e-12);
  EXPECT_EQ (t.nonmanifold_vertex_pct, 0.0);
  EXPECT_EQ (t.components, 1u);
}

TEST (MeshTopology, TwoTrianglesRunningTheSameWayAlongTheirEdgeAreInconsistent)
{
  const MeshTopology same = measureTopology (makeMesh (4, {{0, 1, 2}, {0, 1, 3}}));
  EXPECT_EQ (same.edges, 5u);
  EXPECT_NEAR (same.boundary_edge_pct, 100.0 * 4 / 5, 1e-12);
  EXPECT_EQ (same.inconsistent_edge_pct, 100.0);
  EXPECT_EQ (same.nonmanifold_vertex_pct, 0.0);
  EXPECT_EQ (same.components, 1u);
  EXPECT_EQ (same.boundary_loops, 1u);
  const MeshTopology opposite = measureTopology (makeMesh (4, {{0, 1, 2}, {1, 0, 3}}));
  EXPECT_EQ (opposite.inconsistent_edge_pct, 0.0);
}

TEST (MeshTopology, ThreeTrianglesOnOneEdgeMakeItAndItsVerticesNonManifold)
{
  const MeshTopology t =
      measureTopology (makeMesh (5, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}));
  EXPECT_EQ (t.edges, 7u);
  EXPECT_NEAR (t.nonmanifold_edge_pct, 100.0 / 7, 1e-12);
  EXPECT_NEAR (t.boundary_edge_pct, 100.0 * 6 / 7, 1e-12);
  EXPECT_EQ (t.used_vertices, 5u);
  EXPECT_NEAR (t.nonmanifold_vertex_pct, 100.0 * 2 / 5, 1e-12); // vertices 0 and 1
  EXPECT_EQ (t.inconsistent_edge_pct, 0.0); // no edge of exactly two triangles
  EXPECT_EQ (t.components, 3u); // triangles join through edges of two triangles only
  EXPECT_EQ (t.boundary_loops, 1u); // the six border edges meet at 0 and 1
}

TEST (MeshTopology, BowtieVertexOfTwoFansIsNonManifold)
{
  // two fans of two triangles each, sharing vertex 0 alone
  const MeshTopology t =
      measureTopology (makeMesh (7, {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 5, 6}}));
  EXPECT_EQ (t.nonmanifold_edge_pct, 0.0);
  EXPECT_EQ (t.used_vertices, 7u);
  EXPECT_NEAR (t.nonmanifold_vertex_pct, 100.0 / 7, 1e-12);
  EXPECT_EQ (t.inconsistent_edge_pct, 0.0);
  EXPECT_EQ (t.components, 2u);
  EXPECT_EQ (t.boundary_loops, 1u); // the two borders touch at vertex 0
}

TEST (MeshTopology, OpenSquareOfTwoTrianglesHasOneBoundaryLoop)
{
  TriangleSoup square;
  square.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  const MeshTopology t = measureTopology (square, makeGrid (2)); // a 2 x 2 truth
  EXPECT_EQ (t.edges, 5u);
  EXPECT_NEAR (t.boundary_edge_pct, 100.0 * 4 / 5, 1e-12);
  EXPECT_EQ (t.nonmanifold_vertex_pct, 0.0);
  EXPECT_EQ (t.inconsistent_edge_pct, 0.0);
  EXPECT_EQ (t.components, 1u);
  EXPECT_EQ (t.boundary_loops, 1u);
  EXPECT_NEAR (t.area, 1.0, 1e-12);
  EXPECT_NEAR (t.area_ratio, 0.25, 1e-12);
}

TEST (MeshTopology, GridWithAHoleHasTwoBoundaryLoopsAndSeparateSquaresTwoComponents)
{
  const MeshTopology annulus = measureTopology (makeGrid (3, 1));
  EXPECT_EQ (annulus.edges, 32u);
  EXPECT_NEAR (annulus.boundary_edge_pct, 50.0, 1e-12);
  EXPECT_EQ (annulus.components, 1u);
  EXPECT_EQ (annulus.boundary_loops, 2u);
  EXPECT_EQ (annulus.nonmanifold_vertex_pct, 0.0);
  const MeshTopology apart =
      measureTopology (makeMesh (8, {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}}));
  EXPECT_EQ (apart.components, 2u);
  EXPECT_EQ (apart.boundary_loops, 2u);
}

TEST (MeshTopology, RepeatedIndexGivesAnEdgeToItselfAndASecondFan)
{
  // {0, 0, 1}: edges (0, 0) once and (0, 1) twice, run both ways; the second corner at
  // vertex 0 joins no other corner, as in eval_mesh.py
  const MeshTopology t = measureTopology (makeMesh (2, {{0, 0, 1}}));
  EXPECT_EQ (t.edges, 2u);
  EXPECT_EQ (t.boundary_edge_pct, 50.0);
  EXPECT_EQ (t.inconsistent_edge_pct, 0.0);
  EXPECT_EQ (t.nonmanifold_vertex_pct, 50.0);
  EXPECT_EQ (t.components, 1u);
  EXPECT_EQ (t.boundary_loops, 1u);
}

TEST (MeshTopology, EmptyMeshIsAllBoundaryAndNothingElse)
{
  const MeshTopology t = measureTopology (TriangleSoup(), makeGrid (1));
  EXPECT_EQ (t.edges, 0u);
  EXPECT_EQ (t.boundary_edge_pct, 100.0);
  EXPECT_EQ (t.components, 0u);
  EXPECT_EQ (t.boundary_loops, 0u);
  EXPECT_EQ (t.area, 0.0);
  EXPECT_EQ (t.area_ratio, 0.0);
}
