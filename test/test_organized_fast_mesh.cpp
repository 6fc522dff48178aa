// The OrganizedFastMesh peer (eval/organized_fast_mesh.h) on small synthetic depth
// images with known triangulations: a planar 20 x 20 image with a hole of NaN pixels, a
// depth step, and clouds that are not images. Its meshes index the image's pixels, NaN
// ones included: the metrics see the finite pixels the triangles use only.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "eval/mesh_metrics.h"
#include "eval/organized_fast_mesh.h"
#include "eval/point_spacing.h"
#include "eval/scan_artifacts.h"
#include "eval/triangle_soup.h"

#include <cmath>
#include <functional>
#include <limits>

using namespace fan_mesh_tools;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

constexpr int kSide = 20;           ///< pixels of the images' width and height
constexpr float kPixelStep = 0.01f; ///< between neighbouring rays at depth 1

/** A kSide x kSide depth image as a pinhole sensor at the origin, looking along +z,
 * takes it: pixel (u, v) at depth(u, v) times (step (u - 10), step (v - 10), 1); NaN
 * where the depth is not finite. */
Cloud::Ptr
makeDepthImage (const std::function<float (int, int)>& depth)
{
  Cloud::Ptr cloud (new Cloud (kSide, kSide));
  for (int v = 0; v < kSide; ++v)
    for (int u = 0; u < kSide; ++u) {
      const float z = depth (u, v);
      (*cloud) (u, v) =
          std::isfinite (z)
              ? pcl::PointXYZ (z * kPixelStep * (u - 10), z * kPixelStep * (v - 10), z)
              : pcl::PointXYZ (std::numeric_limits<float>::quiet_NaN(),
                               std::numeric_limits<float>::quiet_NaN(),
                               std::numeric_limits<float>::quiet_NaN());
    }
  cloud->is_dense = false;
  return (cloud);
}

/** The finite points of \a cloud. */
std::vector<Eigen::Vector3f>
finitePositions (const Cloud& cloud)
{
  std::vector<Eigen::Vector3f> positions;
  for (const auto& p : cloud)
    if (std::isfinite (p.z))
      positions.push_back (p.getVector3fMap());
  return (positions);
}

} // namespace

TEST (OrganizedFastMesh, PlanarImageWithANaNHoleGivesTwoTrianglesPerFullQuad)
{
  // 19 x 19 quads, 2 triangles each, less the 2 x 2 NaN pixels at (8..9, 8..9): the 5
  // quads with two or four NaN corners lose both triangles, the 4 with one NaN corner
  // keep the one triangle without it. 722 - 18 + 4 = 708 triangles.
  const Cloud::Ptr cloud = makeDepthImage ([] (int u, int v) {
    return ((u == 8 || u == 9) && (v == 8 || v == 9)
                ? std::numeric_limits<float>::quiet_NaN()
                : 1.0f);
  });
  pcl::PolygonMesh mesh;
  organizedFastMesh (cloud, OrganizedFastMeshParameters(), mesh);
  EXPECT_EQ (mesh.polygons.size(), 708u);
  // The mesh's vertices are the image's pixels, in their order.
  ASSERT_EQ (static_cast<std::size_t> (mesh.cloud.width) * mesh.cloud.height,
             cloud->size());
  const TriangleSoup soup = toTriangleSoup (mesh);
  ASSERT_EQ (soup.triangles.size(), 708u);
  for (const Triangle& t : soup.triangles)
    for (const std::uint32_t v : t) {
      ASSERT_TRUE (pcl::isFinite ((*cloud)[v])) << "pixel " << v;
      EXPECT_EQ (soup.vertices[v], (*cloud)[v].getVector3fMap());
    }
  // The metrics see the 396 finite pixels alone: one piece with an outer boundary and
  // the hole's, consistently turned, its area 708 half pixels.
  const MeshQuality q = evaluateTopology (soup);
  EXPECT_EQ (q.topology.used_vertices, 396u);
  EXPECT_EQ (q.topology.nonmanifold_edge_pct, 0.0);
  EXPECT_EQ (q.topology.inconsistent_edge_pct, 0.0);
  EXPECT_EQ (q.topology.components, 1u);
  EXPECT_EQ (q.topology.boundary_loops, 2u);
  EXPECT_NEAR (q.topology.area, 708 * 0.5 * kPixelStep * kPixelStep, 1e-8);
  // Head on from the sensor, and no triangle longer than a pixel's diagonal.
  EXPECT_EQ (veilShare (soup, Eigen::Vector3d::Zero()), 0.0);
  const SpikeRatios spikes =
      spikeRatios (soup, PointSpacing (finitePositions (*cloud)));
  EXPECT_EQ (spikes.triangles, 708u);
  EXPECT_NEAR (spikes.max, std::sqrt (2.0), 1e-4);
}

TEST (OrganizedFastMesh, EachTriangulationCutsEveryFullQuadInTwo)
{
  const Cloud::Ptr cloud = makeDepthImage ([] (int u, int v) {
    // a rough plane: depth steps of at most 0.006 between pixels 0.01 apart, far from
    // the sensor's rays
    return (1.0f + 0.001f * static_cast<float> (u * v % 7));
  });
  using Type = OrganizedFastMeshParameters::Type;
  for (const Type type : {Type::TRIANGLE_ADAPTIVE_CUT,
                          Type::TRIANGLE_RIGHT_CUT,
                          Type::TRIANGLE_LEFT_CUT}) {
    OrganizedFastMeshParameters parameters;
    parameters.triangulation = type;
    pcl::PolygonMesh mesh;
    organizedFastMesh (cloud, parameters, mesh);
    EXPECT_EQ (mesh.polygons.size(), 722u) << parameters.describe();
    EXPECT_EQ (evaluateTopology (toTriangleSoup (mesh)).topology.nonmanifold_edge_pct,
               0.0);
  }
}

TEST (OrganizedFastMesh, DepthStepIsNotBridged)
{
  // Columns 0 to 9 at depth 1, 10 to 19 at depth 2: the edges across the step lie
  // within 12.5 degrees of the sensor's rays, so the 19 quads across it are dropped
  // (722 - 38 triangles) and no veil is left.
  const Cloud::Ptr cloud =
      makeDepthImage ([] (int u, int) { return (u < 10 ? 1.0f : 2.0f); });
  pcl::PolygonMesh mesh;
  organizedFastMesh (cloud, OrganizedFastMeshParameters(), mesh);
  EXPECT_EQ (mesh.polygons.size(), 684u);
  const TriangleSoup soup = toTriangleSoup (mesh);
  EXPECT_EQ (veilShare (soup, Eigen::Vector3d::Zero()), 0.0);
  EXPECT_EQ (evaluateTopology (soup).topology.components, 2u);
}

TEST (OrganizedFastMesh, CloudsThatAreNotImagesGiveAnEmptyMesh)
{
  pcl::PolygonMesh mesh;
  organizedFastMesh (nullptr, OrganizedFastMeshParameters(), mesh);
  EXPECT_TRUE (mesh.polygons.empty());
  // A row of points (height 1), and an image whose size does not match its width and
  // height.
  Cloud::Ptr row = makeDepthImage ([] (int, int) { return (1.0f); });
  row->width = static_cast<std::uint32_t> (row->size());
  row->height = 1;
  organizedFastMesh (row, OrganizedFastMeshParameters(), mesh);
  EXPECT_TRUE (mesh.polygons.empty());
  Cloud::Ptr torn = makeDepthImage ([] (int, int) { return (1.0f); });
  torn->resize (torn->size() - 5, 1);
  torn->width = kSide;
  torn->height = kSide;
  organizedFastMesh (torn, OrganizedFastMeshParameters(), mesh);
  EXPECT_TRUE (mesh.polygons.empty());
  // Every pixel NaN: no triangle.
  organizedFastMesh (makeDepthImage ([] (int, int) {
                       return (std::numeric_limits<float>::quiet_NaN());
                     }),
                     OrganizedFastMeshParameters(),
                     mesh);
  EXPECT_TRUE (mesh.polygons.empty());
}
