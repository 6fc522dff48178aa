/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Whether a triangle set is a mesh: edge usage, non-manifold vertices, orientation
 * consistency, components, boundary loops and area, by the definitions of
 * tools/eval_mesh.py (its main () and topology ()).
 */

#pragma once

#include "eval/triangle_soup.h"

#include <cstddef>

namespace fan_mesh_tools {
/** \brief The mesh-ness of a triangle set. Edges are the triangles' undirected edges,
 * counted with the triangles that use them (a duplicate triangle uses its edges
 * again; a triangle with a repeated index has an edge (a, a)). */
struct MeshTopology {
  std::size_t edges = 0;           ///< distinct edges
  double boundary_edge_pct = 0;    ///< of the edges, those of one triangle
  double nonmanifold_edge_pct = 0; ///< of the edges, those of more than two triangles
  std::size_t used_vertices = 0;   ///< vertices of at least one triangle
  /// of the used vertices, those whose corners are not one fan: the corners joined
  /// through the edges of exactly two triangles, and no edge of more than two
  /// triangles at the vertex
  double nonmanifold_vertex_pct = 0;
  /// of the edges of exactly two triangles, those both triangles run along the same way
  double inconsistent_edge_pct = 0;
  /// triangles joined through edges of exactly two triangles (a triangle alone counts)
  std::size_t components = 0;
  /// connected sets of boundary edges (joined at shared vertices: a boundary through a
  /// bowtie vertex is one loop)
  std::size_t boundary_loops = 0;
  double area = 0;       ///< sum of the triangles' areas
  double area_ratio = 0; ///< area / the ground truth's area (0 without one)
};

/** \brief Sum of the areas of \a mesh's triangles (in double). */
double
surfaceArea (const TriangleSoup& mesh);

/** \brief The figures of \a mesh; area_ratio stays 0. Without triangles, as
 * eval_mesh.py: boundary 100 %, every other figure 0. */
MeshTopology
measureTopology (const TriangleSoup& mesh);

/** \brief measureTopology (\a mesh) with area_ratio against \a ground_truth's area (0
 * when that is not positive). */
MeshTopology
measureTopology (const TriangleSoup& mesh, const TriangleSoup& ground_truth);
} // namespace fan_mesh_tools
