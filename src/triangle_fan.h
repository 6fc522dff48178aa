/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/memory.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief A neighbour of a fan's centre: its cloud index and its position relative to
 * the centre (relative positions keep full float precision for clouds far from the
 * origin, e.g. UTM). */
struct Neighbor {
  index_t index;
  Eigen::Vector3f offset;
  float sqr_distance;
};

/** \brief One Fan-Mesh (§3.1): a centre P0 and its neighbours P1..PK in angular order
 * around the best-fit plane, with the local remeshing steps of §4 as member functions.
 * Triangles are (P0, Pi, Pi+1), counter-clockwise about the plane normal; a gap left
 * open at a boundary emits no triangle.
 *
 * The class holds only local geometry and is reused from fan to fan without allocating.
 */
class PCL_FAN_MESH_EXPORTS TriangleFan {
public:
  explicit TriangleFan (const FanParameters& parameters = FanParameters())
  : parameters_ (parameters)
  , elevation_limited_ (parameters.max_elevation < static_cast<float> (M_PI / 2.0))
  , max_elevation_tangent_ (elevation_limited_ ? std::tan (parameters.max_elevation)
                                               : 0.0f)
  {}

  /** \brief §3.4: fit the plane F of the centre and neighbours[0, k) (normal =
   * eigenvector of the covariance's smallest eigenvalue, closed form), project onto F
   * and order the neighbours by angle. Neighbours coincident with the centre, or
   * straight above it, are left out. \return false when fewer than two neighbours
   * remain (no fan can be built). */
  bool
  organizeNeighbors (const std::vector<Neighbor>& neighbors, std::size_t k);

  /** \brief §4.2: while a vertex angle is below min_angle (smallest first), drop the
   * farther of its two neighbours, the nearer making the more regular triangles; a drop
   * must keep the merged vertex angle within max_angle or only widen a gap that is open
   * already. \return true when a neighbour was dropped. */
  bool
  remeshWithinFan ();

  /** \brief §4.3 (insert criterion): fill every vertex angle above max_angle from
   * candidates[begin, end) (sorted by distance). Candidates steeper than max_elevation
   * to the plane are refused.
   * - regular_split (the paper): the nearest candidate that splits the angle into two
   * regular ones (for an angle above twice max_angle: into two of at least min_angle)
   * is inserted;
   * - empty_circle: walking from the gap's first neighbour Pa towards its last Pb, the
   * next neighbour is the candidate inside the gap that sees the edge (P0, Pa) under
   * the largest angle (the 2-D Delaunay choice on the plane), until Pb itself is that
   * choice. On sparsely sampled patches this picks the far points a fair triangulation
   * uses, where the nearest regular split makes long slivers. \return the number of
   * neighbours inserted. */
  std::size_t
  adjustNeighbors (const std::vector<Neighbor>& candidates, std::size_t begin);

  /** \brief §4.3 (sharp edge): re-project onto the plane whose normal is the
   * covariance's largest-eigenvalue eigenvector; kept only when it leaves no vertex
   * angle above max_angle. \return true when the rebuilt order was kept. */
  bool
  rebuildPlane ();

  /** \brief §4.3 (boundary): mark every vertex angle still above max_angle as open, so
   * that no triangle is emitted across it; this settles which triangles the fan emits
   * (call it last). \return the number of open gaps. */
  std::size_t
  markBoundary ();

  /** \brief Whether some vertex angle exceeds max_angle. */
  bool
  hasWideGap () const;

  /** \brief Whether triangle i, across the gap (Pi, Pi+1), is emitted (settled by
   * markBoundary). */
  inline bool
  emits (std::size_t i) const
  {
    return (i < emit_.size() && emit_[i]);
  }

  /** \brief Edges the fan gives neighbour i: its spoke to the centre and one rim edge
   * per emitted triangle it belongs to, 1 to 3 (§3.2 counts these against the
   * centre-use limit). */
  std::size_t
  edgesAt (std::size_t i) const;

  /** \brief The three corner angles (radians) of triangle i, (centre, Pi, Pi+1), in
   * that order, on the fan's plane. Summed around a vertex they reach 2 pi when its
   * umbrella is closed, on a curved surface too (angles in space sum to less there, by
   * the vertex's angle defect). */
  std::array<float, 3>
  cornerAngles (std::size_t i) const;

  /** \brief Cloud indices of triangle i, (centre, Pi, Pi+1), counter-clockwise about
   * the normal. */
  inline std::array<index_t, 3>
  triangle (index_t center, std::size_t i) const
  {
    return {center, ring_[i].index, ring_[(i + 1) % ring_.size()].index};
  }

  /** \brief Number of neighbours in the fan. */
  inline std::size_t
  size () const
  {
    return (ring_.size());
  }

  /** \brief Cloud index of the i-th neighbour in angular order. */
  inline index_t
  neighborIndex (std::size_t i) const
  {
    return (ring_[i].index);
  }

  /** \brief Unit normal of the plane the neighbours are ordered on. */
  inline const Eigen::Vector3f&
  normal () const
  {
    return (normal_);
  }

  /** \brief Vertex angle between neighbour i and neighbour i+1 (cyclic), radians. */
  inline float
  gapAngle (std::size_t i) const
  {
    const std::size_t n = ring_.size();
    if (n < 2)
      return (static_cast<float> (2.0 * M_PI));
    if (i + 1 < n)
      return (ring_[i + 1].angle - ring_[i].angle);
    return (ring_[0].angle + static_cast<float> (2.0 * M_PI) - ring_[n - 1].angle);
  }

private:
  /** \brief A neighbour in the fan: its cloud index, offset and projected angle. */
  struct Member {
    index_t index;
    Eigen::Vector3f offset;
    float angle;
  };

  /** \brief Set the plane basis from a unit normal. */
  void
  setPlane (const Eigen::Vector3f& normal);

  /** \brief Coordinates of an offset projected on the plane (axis_u_, axis_v_). */
  inline Eigen::Vector2f
  planar (const Eigen::Vector3f& offset) const
  {
    return (Eigen::Vector2f (offset.dot (axis_u_), offset.dot (axis_v_)));
  }

  /** \brief Angle of an offset in the plane; false when it projects (almost) onto the
   * centre or, where \a limit_elevation, rises more steeply than the parameters'
   * max_elevation. */
  bool
  projectedAngle (const Eigen::Vector3f& offset,
                  bool limit_elevation,
                  float& angle) const;

  /** \brief Project every member onto the current plane and sort by angle. */
  void
  orderByAngle ();

  /** \brief regular_split insertion (see adjustNeighbors). */
  std::size_t
  insertRegularSplits (const std::vector<Neighbor>& candidates, std::size_t begin);

  /** \brief empty_circle insertion into gap \a gap from projected_ (see
   * adjustNeighbors). */
  std::size_t
  insertEmptyCircle (std::size_t gap);

  /** \brief Position in ring_ after which angle \a angle falls (the gap that contains
   * it). */
  std::size_t
  gapContaining (float angle) const;

  /** \brief At most this many neighbours are inserted into one gap. */
  static constexpr std::size_t max_gap_insertions_ = 16;

  /** \brief A candidate for insertion, projected on the current plane. */
  struct ProjectedCandidate {
    const Neighbor* neighbor;
    Eigen::Vector2f planar;
    float angle;
  };

  FanParameters parameters_;
  bool elevation_limited_;      ///< max_elevation is under a right angle
  float max_elevation_tangent_; ///< its tangent, where it is
  Eigen::Matrix3f
      covariance_; ///< of the centre and the neighbours the plane was fitted to
  Eigen::Vector3f normal_{Eigen::Vector3f::UnitZ()};
  Eigen::Vector3f axis_u_{Eigen::Vector3f::UnitX()};
  Eigen::Vector3f axis_v_{Eigen::Vector3f::UnitY()};
  float coincident_sqr_distance_{0.0f};
  std::vector<Member> ring_; ///< neighbours in increasing angle
  std::vector<std::uint8_t>
      emit_; ///< per gap (ring_[i], ring_[i+1]): its triangle is emitted
  std::vector<Member> saved_ring_; ///< ring before rebuildPlane, to restore on failure
  std::vector<ProjectedCandidate> projected_; ///< adjustNeighbors' candidates

public:
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
} // namespace fan_mesh
} // namespace pcl
