/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh_compare's table: a row per method of its time, counts and the project's
 * metrics (fan_mesh_tools), with a ground truth its coverage, accuracy and area ratio,
 * with CGAL its intersecting triangle pairs.
 */

#pragma once

#include <pcl/PolygonMesh.h>

#include "eval/triangle_soup.h"

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace pcl_fan_mesh_compare {
#ifdef PCL_FAN_MESH_WITH_CGAL
constexpr bool kWithCgal = true;
#else
constexpr bool kWithCgal = false;
#endif

/** One method of the table: what it is called, the file -out writes its mesh to, how it
 * runs, and what its runs gave. */
struct Method {
  Method (std::string n, std::string f, std::function<void (pcl::PolygonMesh&)> r)
  : name (std::move (n)), file (std::move (f)), run (std::move (r))
  {}

  std::string name, file;
  std::function<void (pcl::PolygonMesh&)> run;
  /// share of points used as centres (FanMeshReconstruction)
  std::string centers = "-";
  std::vector<double> times; ///< of each run, seconds
  pcl::PolygonMesh mesh;     ///< of the last run
};

/** \brief The vertex-disjoint triangle pairs of \a soup that intersect (0 without
 * CGAL). */
std::size_t
intersectingPairs (const fan_mesh_tools::TriangleSoup& soup);

/** \brief Prints the Markdown table of \a methods: the median time, the speed-up
 * against the one at \a gp3_row, triangles per point of the cloud's \a points, and the
 * metrics of each mesh (with \a gt, against it). */
void
printTable (const std::vector<Method>& methods,
            std::size_t gp3_row,
            std::size_t points,
            const fan_mesh_tools::TriangleSoup* gt);
} // namespace pcl_fan_mesh_compare
