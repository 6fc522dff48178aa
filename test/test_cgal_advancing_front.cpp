// The advancing front peer (eval_cgal/advancing_front.h) gives a mesh: on a sampled
// sphere a closed, consistently oriented one of one component over every finite point,
// of the sphere's area; built where CGAL is found.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "eval/mesh_topology.h"
#include "eval/triangle_soup.h"
#include "eval_cgal/advancing_front.h"
#include "eval_cgal/intersecting_triangle_pairs.h"

#include <cmath>
#include <limits>

using namespace fan_mesh_tools;

namespace {
constexpr double kPi = 3.14159265358979323846;

/** n points on the unit sphere (a Fibonacci lattice), after one non-finite point. */
pcl::PointCloud<pcl::PointXYZ>::Ptr
makeSphereCloud (int n)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud->push_back (pcl::PointXYZ (nan, nan, nan));
  const double golden = kPi * (3.0 - std::sqrt (5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt (1.0 - z * z);
    cloud->push_back (pcl::PointXYZ (static_cast<float> (r * std::cos (golden * i)),
                                     static_cast<float> (r * std::sin (golden * i)),
                                     static_cast<float> (z)));
  }
  return (cloud);
}
} // namespace

TEST (AdvancingFront, SphereGivesOneClosedConsistentComponentOfItsArea)
{
  const auto cloud = makeSphereCloud (3000);
  pcl::PolygonMesh mesh;
  advancingFront (cloud, AdvancingFrontParameters(), mesh);
  ASSERT_EQ (mesh.cloud.width * mesh.cloud.height, cloud->size());
  const TriangleSoup soup = toTriangleSoup (mesh);
  ASSERT_EQ (soup.triangles.size(), mesh.polygons.size());
  // a closed mesh of V vertices and genus 0 has 2 V - 4 triangles
  EXPECT_EQ (soup.triangles.size(), 2u * 3000u - 4u);
  for (const Triangle& t : soup.triangles)
    for (const std::uint32_t v : t)
      ASSERT_NE (v, 0u) << "a triangle uses the non-finite point";
  const MeshTopology topology = measureTopology (soup);
  EXPECT_EQ (topology.used_vertices, 3000u);
  EXPECT_EQ (topology.boundary_edge_pct, 0.0);
  EXPECT_EQ (topology.nonmanifold_edge_pct, 0.0);
  EXPECT_EQ (topology.nonmanifold_vertex_pct, 0.0);
  EXPECT_EQ (topology.inconsistent_edge_pct, 0.0);
  EXPECT_EQ (topology.components, 1u);
  EXPECT_EQ (topology.boundary_loops, 0u);
  // inscribed in the sphere: a little less than 4 pi
  EXPECT_LT (topology.area, 4.0 * kPi);
  EXPECT_GT (topology.area, 0.995 * 4.0 * kPi);
  EXPECT_EQ (countIntersectingTrianglePairs (soup).pairs, 0u);
}

TEST (AdvancingFront, PointsOnALineGiveNoTriangleAndThreeOffItOne)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 10; ++i)
    cloud->push_back (pcl::PointXYZ (0.1f * i, 0.2f * i, 0.0f));
  pcl::PolygonMesh mesh;
  advancingFront (cloud, AdvancingFrontParameters(), mesh);
  EXPECT_TRUE (mesh.polygons.empty());
  cloud->resize (2);
  cloud->push_back (pcl::PointXYZ (1.0f, 0.0f, 0.0f));
  advancingFront (cloud, AdvancingFrontParameters(), mesh);
  ASSERT_EQ (mesh.polygons.size(), 1u);
  EXPECT_EQ (measureTopology (toTriangleSoup (mesh)).boundary_loops, 1u);
}
