/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The triangles around each vertex while the manifold mesh is built: which candidates
 * are taken, and whether one more fits.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/surface/fan_mesh/triangle_merge.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace manifold {
/** \brief Directions around a vertex as pseudo-angles: a monotonic map of the angle in
 * its tangent plane onto 0 .. 65535 (a full turn), so that arcs compare exactly. */
using Direction = std::uint16_t;

/** \brief The corner of a triangle at a vertex, projected onto the vertex's tangent
 * plane: the arc from \a start, counter-clockwise, of \a width (under half a turn). */
struct Corner {
  Direction start = 0;
  Direction width = 0;

  /** \brief Whether the two corners share more than a boundary direction. */
  inline bool
  overlaps (const Corner& other) const
  {
    const Direction to_other = static_cast<Direction> (other.start - start);
    const Direction to_this = static_cast<Direction> (start - other.start);
    return (to_other < width || to_this < other.width);
  }
};

/** \brief Why a triangle does not fit. */
enum class Fit : std::uint8_t {
  fits,
  edge,      ///< one of its edges is in two triangles already
  overlap,   ///< its corner at a vertex overlaps a taken one's
  degenerate ///< a corner with no width around the vertex's normal
};

/** \brief The candidates around each vertex (the triangles with it, in candidate order)
 * with their corners around the vertex's normal, and which of them are taken. The
 * normal of a vertex is the sum of its candidates' normals, each turned to the side of
 * its first candidate's. */
class PCL_FAN_MESH_EXPORTS VertexFans {
public:
  using Triangle = std::array<index_t, 3>;

  /** \brief Index \a candidates (cloud indices into \a positions) by vertex. The
   * normals and corners come with frameVertices. */
  VertexFans (const PointPositions& positions, const TriangleList& candidates);

  /** \brief Work out each vertex's normal and tangent plane, and its candidates'
   * corners in it, with \a threads threads (OpenMP): the normal of the candidates
   * other than those \a left_out marks (per candidate; empty: none). */
  void
  frameVertices (const std::vector<std::uint8_t>& left_out, int threads);

  /** \brief Per vertex, the median length of its candidates' edges there (two a
   * candidate; medianEdgeLength), 0 for a vertex in none: TriangleScreen's spacing of
   * the candidates. */
  std::vector<float>
  edgeSpacings (int threads) const;

  /** \brief Whether candidate \a t could be taken now: each edge in at most one taken
   * triangle, and its corners overlapping no taken triangle's at each vertex. When it
   * fits, \a on_edges[i] (when given) is the taken triangle on its edge from vertex i
   * to vertex i + 1, or none. */
  Fit
  fit (std::uint32_t t, std::uint32_t* on_edges = nullptr) const;

  /** \brief Free the index by vertex and the normals: from then on only taken (),
   * candidate () and size () may be asked. */
  void
  releaseIndex ();

  /** \brief Take candidate \a t (not taken). */
  void
  take (std::uint32_t t);

  /** \brief Drop candidate \a t (taken). */
  void
  drop (std::uint32_t t);
  inline bool
  taken (std::uint32_t t) const
  {
    return (taken_[t] != 0);
  }

  /** \brief Take \a normal (unit) as the normal of \a vertex from now on: its tangent
   * plane, and its candidates' corners in it. */
  void
  setNormal (index_t vertex, const Eigen::Vector3f& normal);

  /** \brief The candidate over the vertices {\a a, \a b, \a c}, or none. */
  std::uint32_t
  find (index_t a, index_t b, index_t c) const;
  static constexpr std::uint32_t none = ~0u;

  /** \brief The taken triangles around \a vertex. */
  void
  takenAt (index_t vertex, std::vector<std::uint32_t>& triangles) const;

  /** \brief The number of taken triangles around \a vertex. */
  inline std::size_t
  takenCount (index_t vertex) const
  {
    return (taken_at_[vertex]);
  }

  /** \brief The fans of the taken triangles around \a vertex (fansAround):
   * \a fan_of[i] for the i-th of takenAt (vertex). \return their number. */
  std::size_t
  takenFans (index_t vertex, std::vector<std::uint32_t>& fan_of) const;

  /** \brief The taken triangles on the edge (\a a, \a b): up to two. */
  int
  takenOnEdge (index_t a, index_t b, std::uint32_t* triangles) const;

  /** \brief The vertex that the border edge from \a vertex runs to, as its taken
   * triangles run (triangle t against its candidate order where \a reversed (t)), or
   * -1 where no border edge leaves it. A vertex that is one fan has at most one.
   * \a ends is scratch room, for the ends of the edges that leave it. */
  template <typename Reversed>
  index_t
  borderOut (index_t vertex,
             const Reversed& reversed,
             std::vector<std::array<index_t, 2>>& ends) const
  {
    // Each taken triangle's edges from the vertex, (the one it runs out on, the one
    // it comes in on), read once: the edge out is on a border when no other triangle
    // has its end.
    ends.clear();
    const std::size_t begin = first_[vertex], end = begin + taken_at_[vertex];
    for (std::size_t e = begin; e < end; ++e) {
      const std::uint32_t t = entries_[e].triangle;
      const std::array<index_t, 2> others = othersOf (vertex, t);
      ends.push_back (reversed (t) ? std::array<index_t, 2>{others[1], others[0]}
                                   : others);
    }
    index_t out = -1;
    for (const auto& edge : ends) {
      int on_edge = 0;
      for (const auto& other : ends)
        on_edge += (other[0] == edge[0] || other[1] == edge[0]);
      if (on_edge == 1)
        out = edge[0];
    }
    return (out);
  }

  /** \brief The corner of taken triangle \a t at its vertex \a vertex. */
  Corner
  cornerOf (std::uint32_t t, index_t vertex) const;

  /** \brief Two unit vectors spanning \a vertex's tangent plane; their cross product
   * is its normal. */
  inline std::array<Eigen::Vector3f, 2>
  frame (index_t vertex) const
  {
    return (frameOf (normals_[vertex]));
  }

  inline const Triangle&
  candidate (std::uint32_t t) const
  {
    return (candidates_[t]);
  }

  inline std::size_t
  size () const
  {
    return (candidates_.size());
  }

private:
  /** \brief A candidate at a vertex, and its corner there. */
  struct Entry {
    std::uint32_t triangle;
    Corner corner;
  };

  /** \brief The other two vertices of candidate \a t, one of whose vertices is \a
   * vertex, in its order from there. */
  inline std::array<index_t, 2>
  othersOf (index_t vertex, std::uint32_t t) const
  {
    const Triangle& v = candidates_[t];
    return (v[0] == vertex   ? std::array<index_t, 2>{v[1], v[2]}
            : v[1] == vertex ? std::array<index_t, 2>{v[2], v[0]}
                             : std::array<index_t, 2>{v[0], v[1]});
  }

  /** \brief Whether candidate \a t has the vertex \a v. */
  inline bool
  hasVertex (std::uint32_t t, index_t v) const
  {
    const Triangle& u = candidates_[t];
    return (u[0] == v || u[1] == v || u[2] == v);
  }

  /** \brief The entry of candidate \a t in \a vertex's row. */
  std::size_t
  locate (index_t vertex, std::uint32_t t) const;

  /** \brief Whether \a corner at \a vertex overlaps a taken triangle's, or the edge
   * to \a other is in two taken triangles already; \a on_edge gets the first taken
   * triangle on that edge, or none. */
  Fit
  fitAt (index_t vertex,
         const Corner& corner,
         index_t other,
         std::uint32_t& on_edge) const;

  /** \brief The tangent plane of the unit normal \a normal: two unit vectors, the
   * first perpendicular to it along the axis it leans on least. */
  static std::array<Eigen::Vector3f, 2>
  frameOf (const Eigen::Vector3f& normal);

  /** \brief The corner over the points \a a and \a b seen from \a vertex, in the
   * tangent plane \a frame; width 0 when degenerate. */
  Corner
  cornerAt (index_t vertex,
            const std::array<Eigen::Vector3f, 2>& frame,
            index_t a,
            index_t b) const;

  const PointPositions& positions_;
  const TriangleList& candidates_;
  /// per vertex, its first entry (one more at the end): the taken ones first, then the
  /// others
  std::vector<std::size_t> first_;
  std::vector<std::uint16_t> taken_at_; ///< per vertex, its taken triangles
  LargeVector<Entry> entries_;
  /// per vertex, the unit normal of its tangent plane (frameOf)
  LargeVector<Eigen::Vector3f> normals_;
  std::vector<std::uint8_t> taken_;
};
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
