/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Pairs of triangles that share no vertex and still meet: a surface covered twice, or
 * sheets crossing. Built where CMake finds CGAL (exact predicates).
 */

#pragma once

#include "eval/triangle_soup.h"

#include <cstddef>

namespace fan_mesh_tools {
/** \brief What countIntersectingTrianglePairs found. */
struct IntersectingTrianglePairs {
  /// pairs of triangles with no vertex index in common that intersect (touching
  /// counts), each pair once
  std::size_t pairs = 0;
  /// triangles left out: their three positions are collinear (or equal)
  std::size_t degenerate = 0;
};

/** \brief The vertex-disjoint pairs of \a mesh's triangles that intersect, by CGAL's
 * exact predicates over the triangles' float positions: candidates from the overlaps
 * of their bounding boxes (CGAL::box_self_intersection_d), then
 * CGAL::do_intersect. Pairs sharing a vertex index are never counted, even when they
 * overlap elsewhere. */
IntersectingTrianglePairs
countIntersectingTrianglePairs (const TriangleSoup& mesh);
} // namespace fan_mesh_tools
