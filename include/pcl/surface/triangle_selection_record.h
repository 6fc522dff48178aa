/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace pcl {
/** \brief The Triangle Selection Record (TSR) of the Fan-Meshes paper (§5): a
 * three-level record of the triangles accepted so far, used to reject duplicates and,
 * optionally, overlapping triangles.
 *
 * A triangle {a, b, c} is keyed by its sorted vertex indices x < y < z. Level 1 holds x
 * (one slot per vertex index), level 2 the distinct y recorded under x, level 3 the z
 * recorded under (x, y). The levels are flat arrays of nodes linked by array positions
 * (the paper's pointers), so an insertion costs a walk over the few edges of one vertex
 * and never allocates per node.
 *
 * Overlap (the paper's partial step): a new triangle that shares its level-1 and
 * level-2 vertices, i.e. its edge (x, y), with a recorded triangle whose third vertex
 * lies on the same side of that edge overlaps it and is skipped. The side test needs
 * positions, so it is supplied by the caller.
 *
 * \author pcl_fan_mesh developers
 * \ingroup surface
 */
class PCL_FAN_MESH_EXPORTS TriangleSelectionRecord {
public:
  /** \brief What happened to a triangle offered to the record. */
  enum class Outcome : std::uint8_t {
    inserted,  ///< new: recorded
    duplicate, ///< the same vertex set was recorded before (any vertex order)
    overlap, ///< shares edge (x, y) with a recorded triangle on the same side: skipped
    degenerate ///< a vertex index repeats or is negative: never recorded
  };

  /** \brief Empty record; \a num_vertices pre-sizes level 1 (it grows on demand). */
  explicit TriangleSelectionRecord (std::size_t num_vertices = 0);

  /** \brief Forget every triangle; keep the memory. */
  void
  clear ();

  /** \brief Pre-size for \a num_vertices vertex indices and about \a num_triangles
   * triangles. */
  void
  reserve (std::size_t num_vertices, std::size_t num_triangles);

  /** \brief Record triangle {a, b, c} unless the same vertex set is recorded already.
   * \return true when the triangle is new (and now recorded). */
  inline bool
  insert (index_t a, index_t b, index_t c)
  {
    return (insert (a, b, c, [] (index_t, index_t, index_t, index_t) {
              return (false);
            }) == Outcome::inserted);
  }

  /** \brief Record triangle {a, b, c} unless it is a duplicate or overlaps a recorded
   * triangle. \param[in] same_side callable (x, y, z_recorded, z_new) -> bool telling
   * whether z_new lies on the same side of edge (x, y) as z_recorded; called for each
   * triangle recorded under the edge (x, y).
   */
  template <typename SameSide>
  Outcome
  insert (index_t a, index_t b, index_t c, SameSide&& same_side);

  /** \brief Record triangle {a, b, c} of \a cloud's points unless it is a duplicate or,
   * when \a skip_overlaps is set, overlaps a recorded triangle (sides decided on the
   * points' positions). */
  template <typename PointT>
  Outcome
  insert (index_t a,
          index_t b,
          index_t c,
          const pcl::PointCloud<PointT>& cloud,
          bool skip_overlaps)
  {
    if (!skip_overlaps)
      return (insert (
          a, b, c, [] (index_t, index_t, index_t, index_t) { return (false); }));
    return (insert (
        a, b, c, [&cloud] (index_t x, index_t y, index_t z_recorded, index_t z_new) {
          return (sameSide (cloud[x].getVector3fMap(),
                            cloud[y].getVector3fMap(),
                            cloud[z_recorded].getVector3fMap(),
                            cloud[z_new].getVector3fMap()));
        }));
  }

  /** \brief Whether the vertex set {a, b, c} is recorded. */
  bool
  contains (index_t a, index_t b, index_t c) const;

  /** \brief The overlap side test on positions: whether \a z_new lies on the same side
   * of the edge (x, y) as \a z_recorded, i.e. the two triangles' half-planes about the
   * edge open by less than 90°. */
  static inline bool
  sameSide (const Eigen::Vector3f& x,
            const Eigen::Vector3f& y,
            const Eigen::Vector3f& z_recorded,
            const Eigen::Vector3f& z_new)
  {
    const Eigen::Vector3f edge = y - x;
    const float edge_sqr = edge.squaredNorm();
    if (!(edge_sqr > 0.0f))
      return (false);
    const Eigen::Vector3f a = z_recorded - x, b = z_new - x;
    const Eigen::Vector3f a_across = a - (a.dot (edge) / edge_sqr) * edge;
    const Eigen::Vector3f b_across = b - (b.dot (edge) / edge_sqr) * edge;
    return (a_across.dot (b_across) > 0.0f);
  }

  /** \brief Number of triangles recorded. */
  inline std::size_t
  size () const
  {
    return (level3_.size());
  }

  /** \brief Every recorded triangle as sorted keys (x < y < z), in level order. */
  std::vector<std::array<index_t, 3>>
  triangles () const;

private:
  static constexpr std::int32_t none_ = -1;

  /** \brief A level-2 node: the second vertex, its first level-3 child, the next
   * sibling. */
  struct SecondVertex {
    index_t vertex;
    std::int32_t first_third;
    std::int32_t next_second;
  };

  /** \brief A level-3 node: the third vertex and the next sibling under the same (x,
   * y). */
  struct ThirdVertex {
    index_t vertex;
    std::int32_t next_third;
  };

  /** \brief Sort (a, b, c) into x < y < z; false for a repeated or negative index. */
  static bool
  sortKey (index_t a, index_t b, index_t c, index_t& x, index_t& y, index_t& z);

  /** \brief Level-2 node of (x, y), appended when absent. */
  std::int32_t
  findOrAddSecond (index_t x, index_t y);

  /** \brief Append z under level-2 node \a second. */
  void
  appendThird (std::int32_t second, index_t z);

  fan_mesh::LargeVector<std::int32_t>
      level1_; ///< per first vertex index: its first level-2 node or none_
  fan_mesh::LargeVector<SecondVertex> level2_;
  fan_mesh::LargeVector<ThirdVertex> level3_;
};

template <typename SameSide>
TriangleSelectionRecord::Outcome
TriangleSelectionRecord::insert (index_t a, index_t b, index_t c, SameSide&& same_side)
{
  index_t x, y, z;
  if (!sortKey (a, b, c, x, y, z))
    return (Outcome::degenerate);
  const std::int32_t second = findOrAddSecond (x, y);
  for (std::int32_t t = level2_[second].first_third; t != none_;
       t = level3_[t].next_third)
    if (level3_[t].vertex == z)
      return (Outcome::duplicate);
  for (std::int32_t t = level2_[second].first_third; t != none_;
       t = level3_[t].next_third)
    if (same_side (x, y, level3_[t].vertex, z))
      return (Outcome::overlap);
  appendThird (second, z);
  return (Outcome::inserted);
}
} // namespace pcl
