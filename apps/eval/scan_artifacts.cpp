/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/scan_artifacts.h"

#include <Eigen/Geometry>

#include "eval/mesh_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace fan_mesh_tools {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/** The corners of \a t in \a mesh, in double. */
std::array<Eigen::Vector3d, 3>
cornersOf (const TriangleSoup& mesh, const Triangle& t)
{
  return {mesh.vertices[t[0]].cast<double>(),
          mesh.vertices[t[1]].cast<double>(),
          mesh.vertices[t[2]].cast<double>()};
}
} // namespace

double
veilShare (const TriangleSoup& mesh, const Eigen::Vector3d& sensor, double angle_deg)
{
  const double cos_limit = std::cos (angle_deg * M_PI / 180.0);
  double area = 0.0, veil = 0.0;
  for (const Triangle& t : mesh.triangles) {
    if (*std::max_element (t.begin(), t.end()) >= mesh.vertices.size())
      continue;
    const auto [a, b, c] = cornersOf (mesh, t);
    const Eigen::Vector3d normal = (b - a).cross (c - a);
    const Eigen::Vector3d ray = (a + b + c) / 3.0 - sensor;
    const double twice_area = normal.norm(), distance = ray.norm();
    if (!std::isfinite (twice_area) || !std::isfinite (distance))
      continue;
    area += 0.5 * twice_area;
    // |cos| of the angle below cos_limit: the angle lies beyond angle_deg.
    if (distance > 0.0 &&
        std::abs (normal.dot (ray)) < cos_limit * twice_area * distance)
      veil += 0.5 * twice_area;
  }
  return (area > 0.0 ? veil / area : kNaN);
}

SpikeRatios
spikeRatios (const TriangleSoup& mesh, const PointSpacing& spacing)
{
  // The spacing of each vertex, looked up once (vertices are shared by triangles).
  std::vector<double> vertex_spacing (mesh.vertices.size(), kNaN);
  std::vector<bool> looked_up (mesh.vertices.size(), false);
  const auto spacingOf = [&] (std::uint32_t v) {
    if (!looked_up[v]) {
      looked_up[v] = true;
      vertex_spacing[v] = spacing.at (mesh.vertices[v]);
    }
    return (vertex_spacing[v]);
  };
  std::vector<double> ratios;
  ratios.reserve (mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) {
    if (*std::max_element (t.begin(), t.end()) >= mesh.vertices.size())
      continue;
    double smallest = std::numeric_limits<double>::infinity();
    for (const std::uint32_t v : t) {
      const double s = spacingOf (v);
      if (s > 0.0 && std::isfinite (s))
        smallest = std::min (smallest, s);
    }
    if (!std::isfinite (smallest))
      continue;
    const auto [a, b, c] = cornersOf (mesh, t);
    const double longest = std::sqrt (std::max (
        {(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()}));
    ratios.push_back (longest / smallest);
  }
  SpikeRatios result;
  result.triangles = ratios.size();
  if (ratios.empty()) {
    result.p99 = result.max = kNaN;
    return (result);
  }
  result.max = *std::max_element (ratios.begin(), ratios.end());
  result.p99 = percentile (ratios, 99.0);
  return (result);
}
} // namespace fan_mesh_tools
