/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * From the fans' triangles to a mesh (src/manifold_mesh.cpp): the candidates are taken
 * best first into a mesh that refuses any triangle that would break it, small holes are
 * closed over the existing points, and each component is oriented.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/surface/fan_mesh/triangle_merge.h>
#include <pcl/surface/fan_mesh/triangle_screen.h>
#include <pcl/surface/fan_mesh_statistics.h>
#include <pcl/types.h>
#include <pcl/Vertices.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief What FanMeshReconstruction returns. */
enum class OutputMode : std::uint8_t {
  manifold, ///< a mesh: see buildManifoldMesh
  fans      ///< the paper's fan set after the Triangle Selection Record
};

/** \brief Triangles a manifold mesh is built around: those the pieces of a cloud meshed
 * before gave at their seams (cloud indices, each running as it does there). They are
 * taken first, whatever they overlap, never removed nor flipped, and lead the result in
 * their order, each turned only as its whole component is; a candidate over the
 * vertices of one is left out. */
struct FixedTriangles {
  TriangleList triangles;
  /// per triangle, the component it belongs to beyond these triangles (those of one
  /// are one component here, whether or not they meet here); empty: each its own
  std::vector<std::uint32_t> components;
  /// per triangle, whether it runs against its component's way round; empty: none does
  std::vector<std::uint8_t> reversed;
};

/** \brief The most points of a part of the mesh's taking (ManifoldParameters::part_of),
 * cut from the walk's batches: on a 3M-point scan (batches of 131072 points) two
 * threads share 185 parts instead of 24 and take the mesh about a tenth faster, with
 * the same coverage and regularity (doc/performance.md). */
constexpr std::size_t manifold_part_points = 16384;

/** \brief What buildManifoldMesh is told. */
struct ManifoldParameters {
  /// boundary loops of up to this many edges are closed (0: none)
  int max_hole_edges = 80;
  /// an open component faces this point (the cloud's sensor origin)
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
  unsigned int threads = 0; ///< 0: all cores
  /// per cloud index, the part of the cloud it belongs to (a run of the walk within a
  /// batch: manifold_part_points), parts taken in parallel; a candidate with vertices
  /// in two parts is taken after the parts. Null, or with fixed triangles (whose
  /// components reach across parts): one part. The mesh depends on the parts, never on
  /// the thread count.
  const std::vector<std::uint32_t>* part_of = nullptr;
  /// when set, the candidates a TriangleScreen with these parameters refuses (spikes
  /// and veils, by the spacing of the candidates) are left out, counted in the
  /// statistics, and a hole is closed only with triangles it admits (no veil or spike
  /// closes a depth jump); the fixed triangles are not screened
  const ScreenParameters* screening = nullptr;
  /// triangles the mesh is built around (null: none): see FixedTriangles
  const FixedTriangles* fixed = nullptr;
};

/** \brief The mesh made of \a candidates (triangles of the fans, no two with the same
 * vertex set; cloud indices into \a positions), into \a triangles (what it held is
 * overwritten):
 * - every edge lies in at most two triangles, and the two run along it in opposite
 *   directions;
 * - the triangles around each vertex form one fan (a disk, or a half-disk on a border),
 *   whose corners do not overlap around the vertex's normal: no part of the surface is
 *   covered twice;
 * - boundary loops of up to parameters.max_hole_edges edges are closed by triangles
 *   over their own points;
 * - a closed component faces outward (positive signed volume), an open one faces
 *   parameters.viewpoint (the side its area-weighted normals point to).
 *
 * Candidates are taken by votes (the fans that proposed them: one, and one more for
 * each of \a duplicates, the fans' triangles the Triangle Selection Record dropped as
 * repeats; a list freed once counted, so pass it by std::move where it is not needed
 * after), then by quality (regular first), ties in their order, each one kept unless
 * it breaks one of the rules above; the result depends on the candidates alone,
 * never on the thread count. The figures are added to \a statistics. */
PCL_FAN_MESH_EXPORTS void
buildManifoldMesh (const ManifoldParameters& parameters,
                   const PointPositions& positions,
                   const TriangleList& candidates,
                   TriangleList duplicates,
                   TriangleList& triangles,
                   FanMeshStatistics& statistics);
} // namespace fan_mesh
} // namespace pcl
