/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Mesh quality metrics: the C++ twin of tools/eval_mesh.py (same definitions, same
 * units).
 */

#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/PolygonMesh.h>

#include <Eigen/Core>

#include "eval/mesh_topology.h"
#include "eval/scan_simulator.h"
#include "eval/triangle_distance.h"
#include "eval/triangle_soup.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fan_mesh_tools {

/** \brief The distance of each point of \a points to its nearest other point (0 for
 * exact duplicates), in their order, as Open3D's compute_nearest_neighbor_distance;
 * exact, through a grid of the points. +inf for a point alone. */
std::vector<double>
nearestDistances (const std::vector<Eigen::Vector3f>& points);

/** \brief h: the mean of nearestDistances (\a points). 0 for fewer than two points. The
 * one spacing estimate of the tools, benchmarks and tests (GP3's parameters,
 * greedyProjectionParametersFor, take it).
 */
double
meanSpacing (const std::vector<Eigen::Vector3f>& points);

/** \brief meanSpacing () of the cloud's finite points. */
double
meanSpacing (const pcl::PointCloud<pcl::PointXYZ>& cloud);

/** \brief numpy.percentile (linear interpolation) \a q (0 to 100) of \a values, which
 * it reorders; +inf when empty. */
double
percentile (std::vector<double>& values, double q);

/** \brief n points uniformly by area on the triangles (sqrt(r1) barycentrics, as
 * eval_mesh.py). */
std::vector<Eigen::Vector3f>
sampleTriangles (const TriangleSoup& mesh, std::size_t n, std::uint32_t seed);

struct MeshQuality {
  std::size_t vertices = 0, triangles = 0, duplicate_triangles = 0,
              degenerate_triangles = 0;
  double tri_per_point = 0, regular_pct = 0, min_angle_median_deg = 0;
  /// edges, non-manifold vertices, orientation, components, loops, area (area_ratio
  /// filled by evaluateAgainst* only)
  MeshTopology topology;
  // filled by evaluateAgainst* only:
  double spacing_h = 0;
  double coverage_005h_pct = 0, coverage_01h_pct = 0, coverage_025h_pct = 0;
  double accuracy_mean_h = 0, accuracy_p99_h = 0, accuracy_max_h = 0,
         completeness_p99_h = 0;
};

/** \brief Counts, angles and measureTopology (tri_per_point = triangles / vertices).
 */
MeshQuality
evaluateTopology (const TriangleSoup& mesh);

/** \brief Against a ground-truth mesh; h = meanSpacing of the ground truth's vertices,
 * or h_override when > 0 (e.g. the reconstruction's spacing for scans). Recon samples
 * use seed 1, GT samples seed 2. Without triangles, as eval_mesh.py: coverage 0,
 * accuracy and completeness +inf, boundary 100 %.
 */
MeshQuality
evaluateAgainstMesh (const TriangleSoup& recon,
                     const TriangleSoup& ground_truth,
                     std::size_t samples = 200000,
                     double h_override = 0.0);

/** \brief Against an analytic shape: coverage from shape.sampleSurface (seed 2),
 * accuracy from |signedDistance| of recon samples (seed 1), all in units of the given
 * h.
 */
MeshQuality
evaluateAgainstShape (const TriangleSoup& recon,
                      const Shape& shape,
                      double h,
                      std::size_t samples = 200000);

} // namespace fan_mesh_tools
