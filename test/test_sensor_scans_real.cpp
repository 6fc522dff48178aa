/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The real Kinect frames of ../shared/data/real/ against PCL's OrganizedFastMesh on the
 * same pixels: a manifold mesh facing the sensor, no more veils, the area within 5 %,
 * and the pixels OFM covers covered. Skipped when the data is absent.
 */

#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include "eval/mesh_topology.h"
#include "eval/organized_fast_mesh.h"
#include "eval/scan_artifacts.h"
#include "fan_mesh_test_support.h"

#include <set>
#include <string>

using namespace fan_mesh_test;

namespace {
/** The cloud indices the triangles of \a mesh use. */
std::set<pcl::index_t>
usedPixels (const pcl::PolygonMesh& mesh)
{
  std::set<pcl::index_t> used;
  for (const pcl::Vertices& t : mesh.polygons)
    used.insert (t.vertices.begin(), t.vertices.end());
  return (used);
}

class RealKinectFrame : public ::testing::TestWithParam<std::string> {};
} // namespace

TEST_P (RealKinectFrame, ManifoldFacingTheSensorAndAsFullAsOrganizedFastMesh)
{
  const std::string path = sharedDataFile ("real/" + GetParam() + ".pcd");
  if (path.empty())
    GTEST_SKIP() << "../shared/data/real/" << GetParam() << ".pcd is absent";
  Cloud::Ptr frame (new Cloud);
  ASSERT_EQ (pcl::io::loadPCDFile (path, *frame), 0);
  ASSERT_TRUE (frame->isOrganized());
  const pcl::PolygonMesh ours = reconstruct (frame);
  pcl::PolygonMesh ofm;
  fan_mesh_tools::organizedFastMesh (
      frame, fan_mesh_tools::OrganizedFastMeshParameters(), ofm);
  ASSERT_FALSE (ofm.polygons.empty());

  const fan_mesh_tools::TriangleSoup soup = fan_mesh_tools::toTriangleSoup (ours);
  const fan_mesh_tools::TriangleSoup peer = fan_mesh_tools::toTriangleSoup (ofm);
  const auto topology = fan_mesh_tools::measureTopology (soup);
  EXPECT_EQ (topology.nonmanifold_edge_pct, 0.0);
  EXPECT_EQ (topology.nonmanifold_vertex_pct, 0.0);
  EXPECT_EQ (topology.inconsistent_edge_pct, 0.0);

  const Eigen::Vector3d sensor = frame->sensor_origin_.head<3>().cast<double>();
  const double veils = fan_mesh_tools::veilShare (soup, sensor);
  const double peer_veils = fan_mesh_tools::veilShare (peer, sensor);
  EXPECT_LE (veils, peer_veils);
  const double area = fan_mesh_tools::surfaceArea (soup);
  const double peer_area = fan_mesh_tools::surfaceArea (peer);
  EXPECT_NEAR (area / peer_area, 1.0, 0.05);

  // The pixels OFM covers: at most one left in no triangle (1 of 271,394 on
  // kinect_frame, where no triangle, alone or with a bridge, joins the mesh as a
  // manifold; none on kinect_objects).
  const std::set<pcl::index_t> used = usedPixels (ours), peer_used = usedPixels (ofm);
  std::size_t missed = 0;
  for (const pcl::index_t v : peer_used)
    missed += used.count (v) == 0;
  EXPECT_LE (missed, 1u);

  std::size_t facing = 0;
  for (const pcl::Vertices& t : ours.polygons) {
    const Eigen::Vector3f a = (*frame)[t.vertices[0]].getVector3fMap();
    const Eigen::Vector3f b = (*frame)[t.vertices[1]].getVector3fMap();
    const Eigen::Vector3f c = (*frame)[t.vertices[2]].getVector3fMap();
    facing += (b - a).cross (c - a).dot (frame->sensor_origin_.head<3>() - a) > 0.0f;
  }
  EXPECT_GT (static_cast<double> (facing), 0.99 * ours.polygons.size());
}

INSTANTIATE_TEST_SUITE_P (SensorScans,
                          RealKinectFrame,
                          ::testing::Values ("kinect_frame", "kinect_objects"));
