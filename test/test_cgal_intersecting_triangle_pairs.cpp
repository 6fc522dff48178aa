// Vertex-disjoint intersecting triangle pairs (eval_cgal/intersecting_triangle_pairs.h)
// on hand-made triangles whose intersections are known; built where CGAL is found.
#include <gtest/gtest.h>

#include "eval_cgal/intersecting_triangle_pairs.h"

#include <cmath>

using namespace fan_mesh_tools;

namespace {

constexpr double kPi = 3.14159265358979323846;

/** One triangle per three positions, each with its own three vertices. */
TriangleSoup
makeSoup (const std::vector<Eigen::Vector3f>& corners)
{
  TriangleSoup m;
  m.vertices = corners;
  for (std::uint32_t i = 0; i + 2 < corners.size(); i += 3)
    m.triangles.push_back ({i, i + 1, i + 2});
  return (m);
}

/** Latitude-longitude sphere: a closed mesh whose triangles meet only along shared
 * edges and vertices. */
TriangleSoup
makeUvSphere (int rings, int segments)
{
  TriangleSoup m;
  m.vertices.emplace_back (0.0f, 0.0f, 1.0f);
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = kPi * r / rings, phi = 2.0 * kPi * s / segments;
      m.vertices.emplace_back (static_cast<float> (std::sin (theta) * std::cos (phi)),
                               static_cast<float> (std::sin (theta) * std::sin (phi)),
                               static_cast<float> (std::cos (theta)));
    }
  m.vertices.emplace_back (0.0f, 0.0f, -1.0f);
  const auto id = [segments] (int r, int s) {
    return static_cast<std::uint32_t> (1 + (r - 1) * segments + s % segments);
  };
  const std::uint32_t south = static_cast<std::uint32_t> (m.vertices.size() - 1);
  for (int s = 0; s < segments; ++s) {
    m.triangles.push_back ({0, id (1, s), id (1, s + 1)});
    m.triangles.push_back ({south, id (rings - 1, s + 1), id (rings - 1, s)});
    for (int r = 1; r + 1 < rings; ++r) {
      m.triangles.push_back ({id (r, s), id (r + 1, s), id (r + 1, s + 1)});
      m.triangles.push_back ({id (r, s), id (r + 1, s + 1), id (r, s + 1)});
    }
  }
  return (m);
}

const std::vector<Eigen::Vector3f> kFlat = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};

} // namespace

TEST (IntersectingTrianglePairs, CrossingTrianglesAreOnePairAndApartOnesNone)
{
  std::vector<Eigen::Vector3f> corners = kFlat;
  corners.insert (corners.end(), {{0.5f, 0.5f, -1}, {0.5f, 0.5f, 1}, {1.5f, -1, 0}});
  EXPECT_EQ (countIntersectingTrianglePairs (makeSoup (corners)).pairs, 1u);
  std::vector<Eigen::Vector3f> parallel = kFlat;
  parallel.insert (parallel.end(), {{0, 0, 0.1f}, {2, 0, 0.1f}, {0, 2, 0.1f}});
  EXPECT_EQ (countIntersectingTrianglePairs (makeSoup (parallel)).pairs, 0u);
}

TEST (IntersectingTrianglePairs, TouchingAndCoplanarOverlapCount)
{
  std::vector<Eigen::Vector3f> touching = kFlat; // a corner on the other's face
  touching.insert (touching.end(), {{0.5f, 0.5f, 0}, {0.5f, 0.5f, 1}, {1, 1, 1}});
  EXPECT_EQ (countIntersectingTrianglePairs (makeSoup (touching)).pairs, 1u);
  std::vector<Eigen::Vector3f> overlap = kFlat; // the same plane, shifted
  overlap.insert (overlap.end(), {{0.5f, 0.5f, 0}, {2.5f, 0.5f, 0}, {0.5f, 2.5f, 0}});
  EXPECT_EQ (countIntersectingTrianglePairs (makeSoup (overlap)).pairs, 1u);
}

TEST (IntersectingTrianglePairs, PairsSharingAVertexIndexAreNeverCounted)
{
  // Two overlapping triangles of one plane with a corner in common: sharing vertex 0
  // they are not counted, with that corner as two vertices at one position they are.
  TriangleSoup shared;
  shared.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 1, 0}, {1, 2, 0}};
  shared.triangles = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_EQ (countIntersectingTrianglePairs (shared).pairs, 0u);
  TriangleSoup apart = shared;
  apart.vertices.emplace_back (0.0f, 0.0f, 0.0f);
  apart.triangles[1] = {5, 3, 4};
  EXPECT_EQ (countIntersectingTrianglePairs (apart).pairs, 1u);
}

TEST (IntersectingTrianglePairs, ClosedSphereMeshHasNoneAndItsShiftedCopyMany)
{
  const TriangleSoup sphere = makeUvSphere (20, 40);
  const IntersectingTrianglePairs alone = countIntersectingTrianglePairs (sphere);
  EXPECT_EQ (alone.pairs, 0u);
  EXPECT_EQ (alone.degenerate, 0u);
  // A copy moved by a tenth of the radius crosses the sphere along a closed curve.
  TriangleSoup both = sphere;
  const std::uint32_t n = static_cast<std::uint32_t> (sphere.vertices.size());
  for (const Eigen::Vector3f& v : sphere.vertices)
    both.vertices.push_back (v + Eigen::Vector3f (0.1f, 0.0f, 0.0f));
  for (const Triangle& t : sphere.triangles)
    both.triangles.push_back ({t[0] + n, t[1] + n, t[2] + n});
  EXPECT_GT (countIntersectingTrianglePairs (both).pairs, 40u);
}

TEST (IntersectingTrianglePairs, DegenerateTrianglesAreLeftOutAndCounted)
{
  std::vector<Eigen::Vector3f> corners = kFlat;
  corners.insert (corners.end(), {{0.5f, 0.5f, -1}, {0.5f, 0.5f, 0}, {0.5f, 0.5f, 1}});
  const IntersectingTrianglePairs found =
      countIntersectingTrianglePairs (makeSoup (corners));
  EXPECT_EQ (found.pairs, 0u);
  EXPECT_EQ (found.degenerate, 1u);
}
