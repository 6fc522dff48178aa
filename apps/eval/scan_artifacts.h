/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Two faults of meshes of scans that the mesh-ness figures do not see: veils (triangles
 * spanning a depth jump, which the sensor sees edge-on) and spikes (triangles reaching
 * far beyond the spacing of the points they join).
 */

#pragma once

#include <Eigen/Core>

#include "eval/point_spacing.h"
#include "eval/triangle_soup.h"

#include <cstddef>

namespace fan_mesh_tools {
/** \brief The angle beyond which veilShare counts a triangle as seen edge-on, degrees.
 */
constexpr double kVeilAngleDeg = 80.0;

/** \brief The share (0 to 1) of \a mesh's area in the triangles that \a sensor sees at
 * more than \a angle_deg: the angle between the triangle's normal (either side) and the
 * ray from \a sensor to its centroid. A triangle whose centroid is the sensor counts as
 * seen head on; NaN when the mesh has no area. */
double
veilShare (const TriangleSoup& mesh,
           const Eigen::Vector3d& sensor,
           double angle_deg = kVeilAngleDeg);

/** \brief Percentile 99 and maximum of the spike ratios of a mesh's triangles. */
struct SpikeRatios {
  double p99 = 0.0, max = 0.0;
  std::size_t triangles = 0; ///< the triangles measured
};

/** \brief The spike ratio of each triangle of \a mesh: its longest edge over the
 * smallest spacing (\a spacing, PointSpacing::at) of its three vertices. Vertices that
 * are none of the cloud's points (or whose spacing is not positive and finite) are left
 * out of the smallest, triangles without any such vertex out of the figures; p99 and
 * max are NaN when no triangle is left. */
SpikeRatios
spikeRatios (const TriangleSoup& mesh, const PointSpacing& spacing);
} // namespace fan_mesh_tools
