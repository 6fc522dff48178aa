/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Closing the small boundary loops of the manifold mesh over their own points.
 */

#pragma once

#include <pcl/surface/fan_mesh/triangle_merge.h>

#include "vertex_fans.h"

#include <cstddef>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace manifold {
/** \brief The triangles that close the boundary loop \a loop (its vertices in the order
 * its edges run in the mesh's triangles), appended to \a triangles running the other
 * way: the triangulation of the loop's polygon whose triangles are the most regular
 * (least sum of (l1² + l2² + l3²) / (4 √3 area), 1 for an equilateral one; Liepa's
 * dynamic programme over the polygon), among those that add no edge the mesh has and
 * whose corners lie, around each vertex's normal (VertexFans::frame, as the mesh
 * runs: see frameByTaken), in the gap its triangles leave between its two loop edges.
 * False, and nothing appended, when there is none. */
bool
closeLoop (const VertexFans& fans,
           const PointPositions& positions,
           const std::vector<index_t>& loop,
           TriangleList& triangles);

/** \brief The boundary loops along \a next (per vertex, the vertex its border edge runs
 * to, -1 for none; every vertex is one fan, so at most one edge leaves it): each loop's
 * vertices in the order its edges run in the triangles. Loops longer than \a max_edges,
 * and chains that do not close, are only counted, with their first vertex into
 * \a long_starts. */
void
traceBoundaryLoops (const std::vector<index_t>& next,
                    std::size_t max_edges,
                    std::vector<std::vector<index_t>>& loops,
                    std::vector<index_t>& long_starts);
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
