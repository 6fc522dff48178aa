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
#include <cstdint>
#include <vector>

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
 * number of flips.
 *
 * With \a part_of (per point: its part, ~0u for none), the edges whose two triangles
 * lie within one part are flipped first, the parts side by side on \a threads threads
 * (OpenMP); then the passes go over the triangles at a part's border, and over what
 * their flips change. The parts, not the threads, decide the order of the flips: the
 * result is the same for any thread count. */
std::size_t
flipTowardsDelaunay (const PointPositions& positions,
                     TriangleList& triangles,
                     int passes,
                     std::size_t fixed = 0,
                     const std::vector<std::uint32_t>* part_of = nullptr,
                     int threads = 1);
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
