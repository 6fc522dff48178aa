/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Edge flips towards the Delaunay triangulation of a manifold mesh's points.
 */

#pragma once

#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/surface/fan_mesh/triangle_merge.h>

#include <cstddef>

namespace pcl {
namespace fan_mesh {
namespace manifold {
/** \brief Flip each interior edge of \a triangles (oriented, manifold: every edge in at
 * most two triangles running along it opposite ways, one fan per vertex) whose two
 * opposite angles sum to more than pi, while the flip keeps the mesh manifold (the new
 * edge is not in the mesh yet) and folds it by less than the edge did; until none is
 * left, or \a passes passes over the edges. A flip makes both triangles more regular
 * and, on a sampled smooth surface, brings the mesh closer to it. Orientation and
 * manifoldness are kept. The first \a fixed triangles are never flipped. Returns the
 * number of flips. */
std::size_t
flipTowardsDelaunay (const PointPositions& positions,
                     TriangleList& triangles,
                     int passes,
                     std::size_t fixed = 0);
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
