/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The local spacing of a cloud's points, looked up by position: what the spike ratio
 * (scan_artifacts.h) divides a triangle's longest edge by, and whose mean is the
 * cloud's h.
 */

#pragma once

#include <Eigen/Core>

#include <vector>

namespace fan_mesh_tools {
/** \brief The local spacing of the distinct positions of a cloud: the distance of each
 * to its nearest other distinct position (nearestDistances of the distinct positions),
 * so that the copies of a point (a scan merged with itself, a rounded grid) take the
 * spacing of the nearest point that is not one of them. */
class PointSpacing {
public:
  /** \brief The spacing of the finite ones of \a points. */
  explicit PointSpacing (const std::vector<Eigen::Vector3f>& points);

  /** \brief The distinct finite positions, in lexicographic (x, y, z) order. */
  const std::vector<Eigen::Vector3f>&
  distinctPoints () const
  {
    return (distinct_);
  }

  /** \brief h of the distinct positions: the mean of their spacings (meanSpacing); 0
   * for fewer than two. */
  double
  meanSpacing () const
  {
    return (mean_);
  }

  /** \brief The spacing of the position \a p: +inf when it is the only distinct
   * position, NaN when it is none of the cloud's (or not finite). */
  double
  at (const Eigen::Vector3f& p) const;

private:
  std::vector<Eigen::Vector3f> distinct_;
  std::vector<double> spacing_; ///< of each of distinct_
  double mean_ = 0.0;
};
} // namespace fan_mesh_tools
