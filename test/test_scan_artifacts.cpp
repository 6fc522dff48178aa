// The faults of scanned meshes (eval/scan_artifacts.h) and the local spacing they use
// (eval/point_spacing.h) on hand-made meshes whose figures are known: veil shares of
// planes seen head on, edge-on and at given angles, spike ratios of a grid with one
// triangle to a far point, spacings of copied points.
#include <gtest/gtest.h>

#include "eval/mesh_metrics.h"
#include "eval/mesh_topology.h"
#include "eval/point_spacing.h"
#include "eval/scan_artifacts.h"

#include <cmath>
#include <vector>

using namespace fan_mesh_tools;

namespace {

constexpr double kPi = 3.14159265358979323846;

/** An n x n grid of unit squares in the z = 0 plane, each cut along one diagonal. */
TriangleSoup
makeUnitGrid (int n)
{
  TriangleSoup m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices.emplace_back (static_cast<float> (i), static_cast<float> (j), 0.0f);
  const auto id = [n] (int i, int j) {
    return (static_cast<std::uint32_t> (j * (n + 1) + i));
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back ({id (i, j), id (i + 1, j), id (i + 1, j + 1)});
      m.triangles.push_back ({id (i, j), id (i + 1, j + 1), id (i, j + 1)});
    }
  return (m);
}

/** Appends to \a m a triangle of area 1.5 with its centroid on the z axis at z = 10,
 * whose normal leans \a tilt_deg from the z axis: seen from the origin at \a tilt_deg.
 */
void
appendTiltedTriangle (TriangleSoup& m, double tilt_deg)
{
  const double t = tilt_deg * kPi / 180.0;
  const Eigen::Vector3d c (0.0, 0.0, 10.0), e1 (std::cos (t), 0.0, -std::sin (t)),
      e2 (0.0, 1.0, 0.0); // e1, e2 span the plane of normal (sin t, 0, cos t)
  const auto first = static_cast<std::uint32_t> (m.vertices.size());
  for (const Eigen::Vector3d& p : {Eigen::Vector3d (c + e1),
                                   Eigen::Vector3d (c - 0.5 * e1 + e2),
                                   Eigen::Vector3d (c - 0.5 * e1 - e2)})
    m.vertices.emplace_back (p.cast<float>());
  m.triangles.push_back ({first, first + 1, first + 2});
}

} // namespace

TEST (ScanArtifacts, FlatGridSeenHeadOnHasNoVeil)
{
  // From (5, 5, 10) the farthest corner of the 10 x 10 grid is seen at atan (50^0.5 /
  // 10) = 35 degrees.
  const TriangleSoup grid = makeUnitGrid (10);
  EXPECT_EQ (veilShare (grid, Eigen::Vector3d (5.0, 5.0, 10.0)), 0.0);
  EXPECT_NEAR (surfaceArea (grid), 100.0, 1e-9);
  // Either side: seen from below it is head on as well.
  EXPECT_EQ (veilShare (grid, Eigen::Vector3d (5.0, 5.0, -10.0)), 0.0);
}

TEST (ScanArtifacts, GridSeenEdgeOnIsAllVeil)
{
  // A sensor in the grid's plane sees every triangle at 90 degrees.
  EXPECT_DOUBLE_EQ (veilShare (makeUnitGrid (10), Eigen::Vector3d (-3.0, 4.0, 0.0)),
                    1.0);
  TriangleSoup edge_on;
  appendTiltedTriangle (edge_on, 90.0);
  EXPECT_DOUBLE_EQ (veilShare (edge_on, Eigen::Vector3d::Zero()), 1.0);
}

TEST (ScanArtifacts, VeilIsTheAreaSeenBeyondEightyDegrees)
{
  for (const double tilt : {0.0, 45.0, 75.0, 79.0, 120.0}) { // 120: 60 from the back
    TriangleSoup m;
    appendTiltedTriangle (m, tilt);
    EXPECT_EQ (veilShare (m, Eigen::Vector3d::Zero()), 0.0) << tilt << " deg";
  }
  for (const double tilt : {81.0, 85.0, 95.0, 99.0}) { // 95, 99: from the back
    TriangleSoup m;
    appendTiltedTriangle (m, tilt);
    EXPECT_DOUBLE_EQ (veilShare (m, Eigen::Vector3d::Zero()), 1.0) << tilt << " deg";
  }
  // Two triangles of equal area, one head on, one at 85 degrees: half the area.
  TriangleSoup half;
  appendTiltedTriangle (half, 0.0);
  appendTiltedTriangle (half, 85.0);
  EXPECT_NEAR (surfaceArea (half), 3.0, 1e-5);
  EXPECT_NEAR (veilShare (half, Eigen::Vector3d::Zero()), 0.5, 1e-6); // float corners
  // The angle is a parameter: beyond 0 degrees the head-on one still does not count,
  // beyond 90 none does.
  EXPECT_NEAR (veilShare (half, Eigen::Vector3d::Zero(), 0.0), 0.5, 1e-6);
  EXPECT_EQ (veilShare (half, Eigen::Vector3d::Zero(), 90.0), 0.0);
}

TEST (ScanArtifacts, VeilOfNoAreaIsNotANumberAndBadIndicesAreSkipped)
{
  EXPECT_TRUE (std::isnan (veilShare (TriangleSoup(), Eigen::Vector3d::Zero())));
  TriangleSoup degenerate;
  degenerate.vertices = {{0.0f, 0.0f, 1.0f}, {1.0f, 0.0f, 1.0f}};
  degenerate.triangles = {{0, 1, 1}, {0, 1, 7}}; // no area; a vertex out of range
  EXPECT_TRUE (std::isnan (veilShare (degenerate, Eigen::Vector3d::Zero())));
  const SpikeRatios spikes =
      spikeRatios (degenerate, PointSpacing (degenerate.vertices));
  EXPECT_EQ (spikes.triangles, 1u);   // the degenerate one: its edge over the spacing
  EXPECT_DOUBLE_EQ (spikes.max, 1.0); // 1 / 1
}

TEST (ScanArtifacts, SpikeToAFarPointHasItsKnownRatio)
{
  // A 4 x 4 grid of unit spacing (32 triangles, longest edge sqrt 2) and one triangle
  // from its corner edge to the point (0, 0, 10): longest edge sqrt 101 over the
  // smaller spacing of its vertices, 1 (the far point's own is 10).
  TriangleSoup m = makeUnitGrid (4);
  m.vertices.emplace_back (0.0f, 0.0f, 10.0f);
  const PointSpacing spacing (m.vertices);
  EXPECT_DOUBLE_EQ (spacing.at (m.vertices.back()), 10.0);
  const SpikeRatios grid = spikeRatios (makeUnitGrid (4), spacing);
  EXPECT_EQ (grid.triangles, 32u);
  EXPECT_NEAR (grid.p99, std::sqrt (2.0), 1e-12);
  EXPECT_NEAR (grid.max, std::sqrt (2.0), 1e-12);
  m.triangles.push_back ({0, 1, static_cast<std::uint32_t> (m.vertices.size() - 1)});
  const SpikeRatios spiked = spikeRatios (m, spacing);
  EXPECT_EQ (spiked.triangles, 33u);
  EXPECT_NEAR (spiked.max, std::sqrt (101.0), 1e-12);
  // numpy.percentile of 32 times sqrt 2 and one sqrt 101: at 0.99 * 32 = 31.68.
  EXPECT_NEAR (
      spiked.p99, std::sqrt (2.0) + 0.68 * (std::sqrt (101.0) - std::sqrt (2.0)), 1e-9);
}

TEST (ScanArtifacts, CopiesTakeTheSpacingOfTheNearestOtherPoint)
{
  // Every grid point twice, one three times: spacing 1 everywhere, not 0.
  const TriangleSoup grid = makeUnitGrid (3);
  std::vector<Eigen::Vector3f> copied = grid.vertices;
  copied.insert (copied.end(), grid.vertices.begin(), grid.vertices.end());
  copied.push_back (grid.vertices[5]);
  copied.emplace_back (std::nanf (""), 0.0f, 0.0f); // not finite: left out
  const PointSpacing spacing (copied);
  EXPECT_EQ (spacing.distinctPoints().size(), grid.vertices.size());
  for (const Eigen::Vector3f& p : grid.vertices)
    EXPECT_DOUBLE_EQ (spacing.at (p), 1.0);
  EXPECT_DOUBLE_EQ (spacing.meanSpacing(), 1.0);
  EXPECT_DOUBLE_EQ (spacing.meanSpacing(), meanSpacing (spacing.distinctPoints()));
  EXPECT_TRUE (std::isnan (spacing.at (Eigen::Vector3f (0.5f, 0.5f, 0.0f))));
  EXPECT_TRUE (std::isnan (spacing.at (copied.back())));
  const SpikeRatios spikes = spikeRatios (grid, spacing);
  EXPECT_NEAR (spikes.max, std::sqrt (2.0), 1e-12);
}

TEST (ScanArtifacts, VerticesOffTheCloudAreLeftOutOfTheSpacing)
{
  // The triangle's vertex (9, 9, 9) is none of the cloud's points: the smallest spacing
  // is that of the two others (1), the longest edge the one from (0, 0, 0) to it.
  TriangleSoup m = makeUnitGrid (2);
  const PointSpacing spacing (m.vertices);
  m.vertices.emplace_back (9.0f, 9.0f, 9.0f);
  m.triangles = {{0, 1, 9}};
  const SpikeRatios spikes = spikeRatios (m, spacing);
  EXPECT_EQ (spikes.triangles, 1u);
  EXPECT_NEAR (spikes.max, std::sqrt (3.0 * 9.0 * 9.0), 1e-9);
  // A triangle of foreign vertices alone: no figure.
  TriangleSoup foreign;
  foreign.vertices = {{7.0f, 7.0f, 7.0f}, {8.0f, 7.0f, 7.0f}, {7.0f, 8.0f, 7.0f}};
  foreign.triangles = {{0, 1, 2}};
  const SpikeRatios none = spikeRatios (foreign, spacing);
  EXPECT_EQ (none.triangles, 0u);
  EXPECT_TRUE (std::isnan (none.p99));
  EXPECT_TRUE (std::isnan (none.max));
}
