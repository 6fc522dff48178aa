/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Points far out from the bulk of a cloud (a stray return: a sensor glitch, a bird, a
 * reflection), meshed apart from it, so that they do not size its search grid or its
 * walk's frame.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief The gap, in extents of the bulk, beyond which points are far out. A triangle
 * across such a gap has an edge over this many times the bulk's extent, so over this
 * many spacings of its bulk vertex: a spike at any edge ratio the triangle screen takes
 * (at most 100), and no triangle is lost by meshing the two sides apart. */
constexpr double far_point_gap = 1024.0;

/** \brief Which points lie far out from the bulk of a cloud. The bulk starts as the
 * points within a robust box (most of the points: robustBox), and grows outwards by
 * distance from it (the largest of the three axis distances); the first point whose
 * gap to the bulk grown so far is over far_point_gap times the bulk's extent, and every
 * point farther out, are far. The distances are taken by powers of two (within one, a
 * gap of 1024 extents cannot open), so the rule is one pass over the points with no
 * sort: add () every point, then finish (). */
class PCL_FAN_MESH_EXPORTS FarPointRule {
public:
  /** \brief A rule that separates nothing. */
  FarPointRule() = default;

  /** \brief A rule around the robust box [lower, upper]. */
  FarPointRule (const Eigen::Vector3d& lower, const Eigen::Vector3d& upper);

  /** \brief Count the finite point \a p. */
  void
  add (const Eigen::Vector3f& p);

  /** \brief Decide which of the points added are far, and the bounds of the others. */
  void
  finish ();

  /** \brief Whether some point added is far (after finish ()). */
  bool
  separates () const;

  /** \brief Whether \a p lies as far out as the far points do (after finish ()). */
  bool
  isFar (const Eigen::Vector3f& p) const;

  /** \brief The bounds of the points added that are not far (after finish ()). */
  const Eigen::Vector3f&
  bulkLower () const
  {
    return (bulk_lower_);
  }
  const Eigen::Vector3f&
  bulkUpper () const
  {
    return (bulk_upper_);
  }

  /** \brief Whether a cloud within [lower, upper] can have a far point at all: when
   * not, no pass of add () is needed and its bounds are the bulk's. */
  bool
  canSeparate (const Eigen::Vector3f& lower, const Eigen::Vector3f& upper) const;

private:
  /** \brief How far \a p lies out of the robust box, along the axis it lies farthest
   * out (0 within it). */
  double
  distance (const Eigen::Vector3f& p) const;

  /** \brief The points added at distances in [2^e, 2^(e+1)) for one exponent e (the
   * robust box's own points at distance 0 have theirs). */
  struct Shell {
    std::size_t count = 0;
    double nearest = 0.0, farthest = 0.0;
    Eigen::Vector3f lower, upper;
  };

  /** \brief Float differences lie within 2^-150 .. 2^129. */
  static constexpr int lowest_exponent = -160;
  static constexpr int shells = 300;

  Eigen::Vector3d lower_ = Eigen::Vector3d::Zero(), upper_ = Eigen::Vector3d::Zero();
  double extent_ = 0.0; ///< the robust box's largest side
  Shell inside_;
  std::vector<Shell> shells_;
  double threshold_ = -1.0; ///< distance from which points are far; < 0: none are
  Eigen::Vector3f bulk_lower_ = Eigen::Vector3f::Zero(),
                  bulk_upper_ = Eigen::Vector3f::Zero();
};

/** \brief The box from the 2nd to the 98th percentile of \a sample along each axis. */
PCL_FAN_MESH_EXPORTS void
robustBox (const std::vector<Eigen::Vector3f>& sample,
           Eigen::Vector3d& lower,
           Eigen::Vector3d& upper);

/** \brief The far-point rule of the points \a indices of \a positions (finite ones):
 * its robust box from up to 2048 of them, evenly strided, and every one added. */
PCL_FAN_MESH_EXPORTS FarPointRule
farPointRule (const PointPositions& positions, const Indices& indices);

/** \brief Take the far points out of \a indices (finite ones; the rest keep their
 * order) and return them, in order; none when the cloud has none. */
PCL_FAN_MESH_EXPORTS Indices
separateFarPoints (const PointPositions& positions, Indices& indices);
} // namespace fan_mesh
} // namespace pcl
