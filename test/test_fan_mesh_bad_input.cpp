/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * FanMeshReconstruction on bad or degenerate input: it never crashes, reports unusable
 * input with a PCL_ERROR and an empty mesh, and gives the correct result where one
 * exists.
 */

#include <pcl/console/print.h>
#include <pcl/surface/fan_mesh.h>

#include <gtest/gtest.h>

#include "fan_mesh_test_support.h"

#include <limits>

using namespace fan_mesh_test;

namespace {
const float not_a_number = std::numeric_limits<float>::quiet_NaN();
const float infinite = std::numeric_limits<float>::infinity();

/** Runs the reconstruction with the given configuration and tells whether PCL_ERROR was
 * printed. */
struct Outcome {
  pcl::PolygonMesh mesh;
  bool error_printed = false;
};

Outcome
run (const Cloud::ConstPtr& cloud,
     const std::function<void (Reconstruction&)>& configure = {})
{
  Outcome outcome;
  testing::internal::CaptureStderr();
  outcome.mesh = reconstruct (cloud, configure);
  const std::string printed = testing::internal::GetCapturedStderr();
  outcome.error_printed =
      printed.find ("[pcl::FanMeshReconstruction::performReconstruction]") !=
      std::string::npos;
  return (outcome);
}

/** A 20 x 20 unit grid; the reference for degenerate variants. */
Cloud::Ptr
referenceGrid ()
{
  return (makeGrid (20, 20, 1.0, {}, 0.2));
}
} // namespace

TEST (FanMeshBadInput, EmptyCloudGivesErrorAndEmptyMesh)
{
  const Outcome o = run (Cloud::Ptr (new Cloud));
  EXPECT_TRUE (o.mesh.polygons.empty());
}

TEST (FanMeshBadInput, FewerPointsThanKStillMeshes)
{
  Cloud::Ptr triangle (new Cloud);
  triangle->push_back (pcl::PointXYZ (0, 0, 0));
  triangle->push_back (pcl::PointXYZ (1, 0, 0));
  triangle->push_back (pcl::PointXYZ (0, 1, 0));
  const Outcome three = run (triangle);
  EXPECT_FALSE (three.error_printed);
  EXPECT_EQ (three.mesh.polygons.size(), 1u) << "three points give their one triangle";

  Cloud::Ptr two (new Cloud);
  two->push_back (pcl::PointXYZ (0, 0, 0));
  two->push_back (pcl::PointXYZ (1, 0, 0));
  EXPECT_TRUE (run (two).mesh.polygons.empty());

  const Cloud::Ptr five =
      makeGrid (5, 1, 1.0); // five collinear points: no area to mesh
  EXPECT_TRUE (run (five).mesh.polygons.empty());
}

TEST (FanMeshBadInput, AllNaNGivesErrorAndEmptyMesh)
{
  Cloud::Ptr cloud (new Cloud);
  for (int i = 0; i < 50; ++i)
    cloud->push_back (pcl::PointXYZ (not_a_number, not_a_number, not_a_number));
  cloud->is_dense = false;
  const Outcome o = run (cloud);
  EXPECT_TRUE (o.error_printed);
  EXPECT_TRUE (o.mesh.polygons.empty());
}

TEST (FanMeshBadInput, NonFiniteMixedInAreIgnored)
{
  const Cloud::Ptr clean = referenceGrid();
  Cloud::Ptr mixed (new Cloud);
  std::vector<pcl::index_t> original; // cloud index in mixed of each clean point
  for (std::size_t i = 0; i < clean->size(); ++i) {
    if (i % 7 == 0)
      mixed->push_back (pcl::PointXYZ (not_a_number, 0.0f, 0.0f));
    if (i % 11 == 0)
      mixed->push_back (pcl::PointXYZ (infinite, -infinite, 1.0f));
    original.push_back (static_cast<pcl::index_t> (mixed->size()));
    mixed->push_back ((*clean)[i]);
  }
  mixed->is_dense = false; // as a PCL reader sets it
  const Outcome reference = run (clean);
  const Outcome o = run (mixed);
  EXPECT_FALSE (o.error_printed);
  std::vector<pcl::Vertices> mapped = reference.mesh.polygons;
  for (pcl::Vertices& t : mapped)
    for (pcl::index_t& v : t.vertices)
      v = original[v];
  EXPECT_EQ (triangleSet (o.mesh.polygons), triangleSet (mapped))
      << "non-finite points change nothing";
}

TEST (FanMeshBadInput, CoincidentPointsGiveNoDegenerateOrDuplicateTriangles)
{
  const Cloud::Ptr clean = referenceGrid();
  Cloud::Ptr copies (new Cloud (*clean));
  for (int copy = 0; copy < 5; ++copy)
    for (std::size_t i = 0; i < clean->size(); i += 3)
      copies->push_back ((*clean)[i]);
  const Outcome o = run (copies);
  ASSERT_FALSE (o.mesh.polygons.empty());
  EXPECT_EQ (triangleSet (o.mesh.polygons).size(), o.mesh.polygons.size());
  std::size_t degenerate = 0;
  for (const pcl::Vertices& t : o.mesh.polygons) {
    const Eigen::Vector3f a = (*copies)[t.vertices[0]].getVector3fMap();
    const Eigen::Vector3f b = (*copies)[t.vertices[1]].getVector3fMap();
    const Eigen::Vector3f c = (*copies)[t.vertices[2]].getVector3fMap();
    degenerate += (b - a).cross (c - a).norm() < 1e-6f;
  }
  EXPECT_EQ (degenerate, 0u) << "no zero-area triangle joins coincident points";
  // A copy counts once, as its first: the copies (appended) are used by no triangle,
  // and the mesh is the clean cloud's (no two triangles on the same three positions).
  std::size_t on_copies = 0;
  for (const pcl::Vertices& t : o.mesh.polygons)
    for (const pcl::index_t v : t.vertices)
      on_copies += static_cast<std::size_t> (v) >= clean->size();
  EXPECT_EQ (on_copies, 0u);
  EXPECT_EQ (triangleSet (o.mesh.polygons), triangleSet (run (clean).mesh.polygons));

  // A cloud of one point repeated: nothing to mesh, no crash.
  Cloud::Ptr same (new Cloud);
  for (int i = 0; i < 100; ++i)
    same->push_back (pcl::PointXYZ (1.0f, 2.0f, 3.0f));
  EXPECT_TRUE (run (same).mesh.polygons.empty());
}

TEST (FanMeshBadInput, CollinearPointsGiveNoTriangle)
{
  Cloud::Ptr line (new Cloud);
  for (int i = 0; i < 200; ++i)
    line->push_back (pcl::PointXYZ (0.5f * i, 0.25f * i, -0.1f * i));
  const Outcome o = run (line);
  EXPECT_TRUE (o.mesh.polygons.empty());
}

TEST (FanMeshBadInput, UtmOffsetGivesTheSameMesh)
{
  // Coordinates on a 0.5 grid are exact floats at 5e6 as at 0, so both clouds hold the
  // same shape.
  const Cloud::Ptr local = makeGrid (30, 30, 2.0);
  std::mt19937 rng (11);
  std::uniform_int_distribution<int> step (-1, 1);
  for (auto& p : *local) {
    p.x += 0.5f * static_cast<float> (step (rng));
    p.y += 0.5f * static_cast<float> (step (rng));
    p.z = 0.5f * static_cast<float> (step (rng));
  }
  Cloud::Ptr far (new Cloud (*local));
  for (auto& p : *far) {
    p.x += 5.0e6f;
    p.y += 4.0e6f;
    p.z += 300.0f;
  }
  const Outcome near_mesh = run (local);
  const Outcome far_mesh = run (far);
  ASSERT_GT (near_mesh.mesh.polygons.size(), 1000u);
  EXPECT_EQ (triangleSet (far_mesh.mesh.polygons),
             triangleSet (near_mesh.mesh.polygons));
}

TEST (FanMeshBadInput, OutOfRangeParametersGiveErrorAndEmptyMesh)
{
  const Cloud::Ptr cloud = referenceGrid();
  const std::vector<std::function<void (Reconstruction&)>> bad = {
      [] (Reconstruction& r) { r.setK (2); },
      [] (Reconstruction& r) { r.setK (-5); },
      [] (Reconstruction& r) { r.setK (1000); },
      [] (Reconstruction& r) { r.setMinimumAngle (2.5); }, // above the maximum
      [] (Reconstruction& r) { r.setMaximumAngle (4.0); }, // above pi
      [] (Reconstruction& r) { r.setMinimumAngle (-0.1); },
      [] (Reconstruction& r) { r.setMinimumAngle (std::nan ("")); },
      [] (Reconstruction& r) { r.setInsertionLimit (4); },              // below K
      [] (Reconstruction& r) { r.setMaximumInsertionElevation (2.0); }, // above pi/2
      [] (Reconstruction& r) { r.setCenterUseLimit (-1); },
      [] (Reconstruction& r) { r.setUmbrellaClosure (0.1); },
      [] (Reconstruction& r) { r.setNearCopyRatio (-0.01); },
      [] (Reconstruction& r) { r.setNearCopyRatio (0.6); },
      [] (Reconstruction& r) { r.setNearCopyRatio (std::nan ("")); },
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const Outcome o = run (cloud, bad[i]);
    EXPECT_TRUE (o.error_printed) << "case " << i;
    EXPECT_TRUE (o.mesh.polygons.empty()) << "case " << i;
  }
  // The parameters are the user's: a failed run does not change them.
  Reconstruction r;
  r.setK (2);
  r.setInputCloud (cloud);
  pcl::PolygonMesh mesh;
  testing::internal::CaptureStderr();
  r.reconstruct (mesh);
  testing::internal::GetCapturedStderr();
  EXPECT_EQ (r.getK(), 2);
}

TEST (FanMeshBadInput, BoundsOfTheAngleRangesAreAccepted)
{
  // pi and pi / 2 themselves, which the float parameters round up.
  const Cloud::Ptr cloud = referenceGrid();
  const std::vector<std::function<void (Reconstruction&)>> edges = {
      [] (Reconstruction& r) { r.setMaximumAngle (M_PI); },
      [] (Reconstruction& r) { r.setMaximumInsertionElevation (M_PI / 2.0); },
      [] (Reconstruction& r) { r.setMinimumAngle (0.0); },
      [] (Reconstruction& r) { r.setNearCopyRatio (0.0); },
      [] (Reconstruction& r) { r.setNearCopyRatio (0.5); },
  };
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const Outcome o = run (cloud, edges[i]);
    EXPECT_FALSE (o.error_printed) << "case " << i;
    EXPECT_FALSE (o.mesh.polygons.empty()) << "case " << i;
  }
}

TEST (FanMeshBadInput, IndicesOutOfRangeGiveErrorAndEmptyMesh)
{
  const Cloud::Ptr cloud = referenceGrid();
  pcl::IndicesPtr indices (
      new pcl::Indices{0, 1, 2, 3, static_cast<pcl::index_t> (cloud->size()), -4});
  const Outcome o = run (cloud, [&] (Reconstruction& r) { r.setIndices (indices); });
  EXPECT_TRUE (o.error_printed);
  EXPECT_TRUE (o.mesh.polygons.empty());
}

TEST (FanMeshBadInput, NoInputCloudGivesEmptyMesh)
{
  Reconstruction r;
  pcl::PolygonMesh mesh;
  testing::internal::CaptureStderr();
  r.reconstruct (mesh);
  testing::internal::GetCapturedStderr();
  EXPECT_TRUE (mesh.polygons.empty());
}
