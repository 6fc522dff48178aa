/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The paper's horse (../shared/data/horse.ply, 48,485 points) against its ground-truth
 * mesh. Skipped with a message where the shared data is absent (a user's checkout).
 */

#include <gtest/gtest.h>

#include "fan_mesh_test_support.h"

using namespace fan_mesh_test;

TEST (FanMeshHorse, FansCoverTheHorseWithRegularTrianglesAndNoDuplicate)
{
  const std::string path = sharedDataFile ("horse.ply");
  if (path.empty())
    GTEST_SKIP() << "horse.ply not found in " << FAN_MESH_SHARED_DATA_DIR
                 << " (the shared data sits beside the checkout in CI)";
  Cloud::Ptr cloud (new Cloud);
  ASSERT_EQ (pcl::io::loadPLYFile (path, *cloud), 0);
  fan_mesh_tools::TriangleSoup ground_truth;
  ASSERT_TRUE (readPlyMesh (path, ground_truth));
  ASSERT_EQ (cloud->size(), 48485u);

  pcl::FanMeshStatistics statistics;
  const pcl::PolygonMesh mesh = reconstruct (cloud, inFansMode(), &statistics);
  const auto quality = fan_mesh_tools::evaluateAgainstMesh (
      fan_mesh_tools::toTriangleSoup (mesh), ground_truth);
  RecordProperty ("coverage_0.1h_pct", std::to_string (quality.coverage_01h_pct));
  RecordProperty ("regular_pct", std::to_string (quality.regular_pct));
  RecordProperty ("centers_pct", std::to_string (100.0 * statistics.centerFraction()));
  EXPECT_GE (quality.coverage_01h_pct, 99.0);
  EXPECT_GE (quality.regular_pct, 90.0);
  EXPECT_EQ (quality.duplicate_triangles, 0u);
  EXPECT_EQ (quality.degenerate_triangles, 0u);
  EXPECT_LT (statistics.centerFraction(), 0.70);
  EXPECT_LT (quality.accuracy_mean_h, 0.1);
}
