/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Helpers shared by the tests: grids with known geometry and one-call reconstruction.
 */

#pragma once

#include <pcl/io/ply_io.h>
#include <pcl/surface/fan_mesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "eval/mesh_metrics.h"
#include "eval/mesh_topology.h"
#include "eval/scan_simulator.h"
#include "eval/triangle_distance.h"
#include "eval/triangle_soup.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace fan_mesh_test {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Reconstruction = pcl::FanMeshReconstruction<pcl::PointXYZ>;

/** A planar nx x ny grid of the given spacing at z = 0, without the points for which \a
 * removed is true; \a jitter (fraction of the spacing, fixed seed) perturbs x and y. */
inline Cloud::Ptr
makeGrid (int nx,
          int ny,
          double spacing,
          const std::function<bool (int, int)>& removed = {},
          double jitter = 0.0,
          std::uint32_t seed = 7)
{
  Cloud::Ptr cloud (new Cloud);
  std::mt19937 rng (seed);
  std::uniform_real_distribution<double> offset (-jitter * spacing, jitter * spacing);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (removed && removed (i, j))
        continue;
      const double dx = offset (rng), dy = offset (rng);
      cloud->push_back (pcl::PointXYZ (static_cast<float> (i * spacing + dx),
                                       static_cast<float> (j * spacing + dy),
                                       0.0f));
    }
  return (cloud);
}

/** \a then, after the output mode set to the paper's fan set (OutputMode::fans): for
 * the tests of the fans' own properties. */
inline std::function<void (Reconstruction&)>
inFansMode (const std::function<void (Reconstruction&)>& then = {})
{
  return [then] (Reconstruction& r) {
    r.setOutputMode (Reconstruction::OutputMode::fans);
    if (then)
      then (r);
  };
}

/** Share (%) of area-uniform samples of the unit-spaced rectangle [x0,x1] x [y0,y1] at
 * z = 0 that lie within \a tolerance of the mesh. */
inline double
rectangleCoverage (const pcl::PolygonMesh& mesh,
                   float x0,
                   float x1,
                   float y0,
                   float y1,
                   double tolerance)
{
  const fan_mesh_tools::TriangleDistance distance (
      fan_mesh_tools::toTriangleSoup (mesh));
  std::mt19937 rng (3);
  std::uniform_real_distribution<float> ux (x0, x1), uy (y0, y1);
  const int samples = 20000;
  int covered = 0;
  for (int s = 0; s < samples; ++s)
    covered += distance.within (Eigen::Vector3f (ux (rng), uy (rng), 0.0f), tolerance);
  return (100.0 * covered / samples);
}

/** The standard output of the shell command \a command ("" when it cannot run). */
inline std::string
commandOutput (const std::string& command)
{
  std::unique_ptr<FILE, int (*) (FILE*)> pipe (popen (command.c_str(), "r"), pclose);
  std::string out;
  if (!pipe)
    return (out);
  char buffer[4096];
  for (std::size_t n; (n = std::fread (buffer, 1, sizeof (buffer), pipe.get())) > 0;)
    out.append (buffer, n);
  return (out);
}

/** Reconstruct \a cloud with the defaults, then \a configure applied. */
inline pcl::PolygonMesh
reconstruct (const Cloud::ConstPtr& cloud,
             const std::function<void (Reconstruction&)>& configure = {},
             pcl::FanMeshStatistics* statistics = nullptr)
{
  Reconstruction fan_mesh;
  fan_mesh.setInputCloud (cloud);
  if (configure)
    configure (fan_mesh);
  pcl::PolygonMesh mesh;
  fan_mesh.reconstruct (mesh);
  if (statistics)
    *statistics = fan_mesh.getStatistics();
  return (mesh);
}

/** The triangles of \a polygons as vertex triples, in their order and orientation. */
inline std::vector<std::array<pcl::index_t, 3>>
orderedTriangles (const std::vector<pcl::Vertices>& polygons)
{
  std::vector<std::array<pcl::index_t, 3>> triangles;
  triangles.reserve (polygons.size());
  for (const pcl::Vertices& p : polygons)
    triangles.push_back ({p.vertices[0], p.vertices[1], p.vertices[2]});
  return (triangles);
}

/** The triangles of \a mesh as sorted vertex triples (a set: duplicates collapse). */
inline std::set<std::array<pcl::index_t, 3>>
triangleSet (const std::vector<pcl::Vertices>& polygons)
{
  std::set<std::array<pcl::index_t, 3>> set;
  for (const pcl::Vertices& p : polygons) {
    std::array<pcl::index_t, 3> t{p.vertices[0], p.vertices[1], p.vertices[2]};
    std::sort (t.begin(), t.end());
    set.insert (t);
  }
  return (set);
}

/** The triangles of \a soup as sorted vertex triples (a set: duplicates collapse). */
inline std::set<std::array<pcl::index_t, 3>>
triangleSet (const fan_mesh_tools::TriangleSoup& soup)
{
  std::vector<pcl::Vertices> polygons (soup.triangles.size());
  for (std::size_t i = 0; i < polygons.size(); ++i)
    polygons[i].vertices.assign (soup.triangles[i].begin(), soup.triangles[i].end());
  return (triangleSet (polygons));
}

/** Mean nearest-neighbour spacing of a cloud. */
inline double
spacingOf (const Cloud& cloud)
{
  return (fan_mesh_tools::meanSpacing (cloud));
}

/** Reads a PLY mesh the test wrote or the shared data holds into \a soup, its vertices
 * relative to \a origin; false when PCL cannot read it or it has no triangle. */
inline bool
readPlyMesh (const std::string& path,
             fan_mesh_tools::TriangleSoup& soup,
             const Eigen::Vector3d& origin = Eigen::Vector3d::Zero())
{
  pcl::PolygonMesh mesh;
  if (pcl::io::loadPLYFile (path, mesh) < 0)
    return (false);
  soup = fan_mesh_tools::toTriangleSoup (mesh, origin);
  return (!soup.triangles.empty());
}

/** Folder of the shared data (horse.ply), or "" when it is absent. */
inline std::string
sharedDataFile (const std::string& name)
{
  const std::string path = std::string (FAN_MESH_SHARED_DATA_DIR) + "/" + name;
  std::ifstream probe (path);
  return (probe.good() ? path : std::string());
}
/** A closed shape the manifold tests scan, with its volume. */
struct ClosedShapeCase {
  const char* name;
  fan_mesh_tools::Shape::ConstPtr shape;
  double volume;
};

/** The unit sphere, the torus of radii 1 and 0.35, and the cube of side 2. */
inline std::vector<ClosedShapeCase>
closedShapes ()
{
  return {{"sphere",
           fan_mesh_tools::makeSphere (Eigen::Vector3d::Zero(), 1.0),
           4.0 / 3.0 * M_PI},
          {"torus",
           fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35),
           2.0 * M_PI * M_PI * 1.0 * 0.35 * 0.35},
          {"cube",
           fan_mesh_tools::makeBox (Eigen::Vector3d::Zero(),
                                    Eigen::Vector3d::Constant (1.0)),
           8.0}};
}

/** A scan of \a shape from the six axis views, meshed with holes up to \a max_hole
 * edges closed. */
struct ClosedShape {
  Cloud::Ptr cloud;
  pcl::PolygonMesh mesh;
  pcl::FanMeshStatistics statistics;
  fan_mesh_tools::MeshTopology topology;
};

inline ClosedShape
meshClosedShape (const fan_mesh_tools::Shape& shape, int max_hole)
{
  ClosedShape result;
  result.cloud.reset (new Cloud (fan_mesh_tools::scanToSize (
      shape, fan_mesh_tools::viewsAround (shape, 6), 50000)));
  result.mesh = reconstruct (
      result.cloud,
      [max_hole] (Reconstruction& r) { r.setMaximumHoleSize (max_hole); },
      &result.statistics);
  result.topology =
      fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (result.mesh));
  return (result);
}

/** The paper's horse's points, with its true mesh into \a ground_truth when set; null
 * (and the test skips) when the shared data is absent. */
inline Cloud::Ptr
horseOrSkip (fan_mesh_tools::TriangleSoup* ground_truth)
{
  const std::string path = sharedDataFile ("horse.ply");
  if (path.empty())
    return (nullptr);
  Cloud::Ptr cloud (new Cloud);
  if (pcl::io::loadPLYFile (path, *cloud) != 0 ||
      (ground_truth && !readPlyMesh (path, *ground_truth)))
    return (nullptr);
  return (cloud);
}

/** \brief No edge of more than two triangles, no vertex with more than one fan, no edge
 * run the same way by its two triangles. */
inline void
expectManifold (const fan_mesh_tools::MeshTopology& topology)
{
  EXPECT_EQ (topology.nonmanifold_edge_pct, 0.0);
  EXPECT_EQ (topology.nonmanifold_vertex_pct, 0.0);
  EXPECT_EQ (topology.inconsistent_edge_pct, 0.0);
}
} // namespace fan_mesh_test
