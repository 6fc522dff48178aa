/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Closing the small boundary loops of the manifold mesh over their own points.
 */

#pragma once

#include <pcl/surface/fan_mesh/triangle_merge.h>
#include <pcl/surface/fan_mesh/triangle_screen.h>

#include "vertex_fans.h"

#include <cstddef>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace manifold {
/** \brief How the triangles that close a loop must fit the mesh around it. */
enum class LoopFit {
  /** Their corners lie in the gaps around each vertex's normal (VertexFans::frame). */
  in_gaps,
  /** The largest fold between two of their normals, or one of theirs and a normal of
   * the mesh's triangles along the loop, is the least there is. */
  least_folding
};

/** \brief The triangles that close the boundary loop \a loop (its vertices in the order
 * its edges run in the mesh's triangles), appended to \a triangles running the other
 * way: Liepa's dynamic programme over the loop's polygon, among the triangulations
 * that add no edge the mesh has, whose triangles \a screen (when set) admits and
 * that fit the mesh as \a fit says, the one whose triangles are the most regular
 * (least sum of (l1² + l2² + l3²) / (4 √3 area), 1 for an equilateral one), after,
 * for least_folding, the least largest fold. For in_gaps, each vertex's normal is
 * VertexFans::frame, as the mesh runs (see frameByTaken). A least_folding closing must
 * fold no more than the normals of the mesh's triangles along the loop differ (1 - the
 * least cosine between two of them): a hole across a crest is closed, a gap between
 * two flat layers is not. False, and nothing appended, when there is none, or when one
 * of its triangles would cross another or one the mesh has at a loop vertex. */
bool
closeLoop (const VertexFans& fans,
           const PointPositions& positions,
           const std::vector<index_t>& loop,
           LoopFit fit,
           const TriangleScreen* screen,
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
