/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh_compare's table: a row per method of its time, counts and the project's
 * metrics (fan_mesh_tools: mesh-ness, area, veil share where the cloud has a sensor,
 * spike ratios), with a ground truth its coverage, accuracy and area ratio, with CGAL
 * its intersecting triangle pairs.
 */

#pragma once

#include <pcl/PolygonMesh.h>

#include <Eigen/Core>

#include "eval/point_spacing.h"
#include "eval/triangle_soup.h"

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pcl_fan_mesh_compare {
#ifdef PCL_FAN_MESH_WITH_CGAL
constexpr bool kWithCgal = true;
#else
constexpr bool kWithCgal = false;
#endif

/** What a cell of a figure that does not apply shows. */
inline constexpr const char* kNoFigure = "–";

/** What the table measures the meshes against. */
struct Reference {
  std::size_t points = 0; ///< of the cloud, for triangles per point
  /// the local spacing of the cloud's points, for the spike ratios
  const fan_mesh_tools::PointSpacing* spacing = nullptr;
  /// where the cloud's sensor is (SensorPose::looksFromSensor), for the veil share:
  /// none, no veil share
  std::optional<Eigen::Vector3d> sensor;
  const fan_mesh_tools::TriangleSoup* gt = nullptr; ///< the ground truth, if any
};

/** One method of the table: what it is called, the file -out writes its mesh to, how it
 * runs, and what its runs gave. */
struct Method {
  Method (std::string n, std::string f, std::function<void (pcl::PolygonMesh&)> r)
  : name (std::move (n)), file (std::move (f)), run (std::move (r))
  {}

  std::string name, file;
  std::function<void (pcl::PolygonMesh&)> run;
  /// share of points used as centres (FanMeshReconstruction)
  std::string centers = kNoFigure;
  std::vector<double> times; ///< of each run, seconds
  pcl::PolygonMesh mesh;     ///< of the last run
};

/** \brief The vertex-disjoint triangle pairs of \a soup that intersect (0 without
 * CGAL). */
std::size_t
intersectingPairs (const fan_mesh_tools::TriangleSoup& soup);

/** \brief Prints the Markdown table of \a methods: the median time, the speed-up
 * against the one at \a gp3_row, triangles per point of the cloud, and the metrics of
 * each mesh against \a reference. */
void
printTable (const std::vector<Method>& methods,
            std::size_t gp3_row,
            const Reference& reference);
} // namespace pcl_fan_mesh_compare
