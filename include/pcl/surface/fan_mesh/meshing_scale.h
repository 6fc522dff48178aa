/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The scale a cloud is meshed at: its own, or a power of two of it near unit scale.
 */

#pragma once

#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace pcl {
namespace fan_mesh {
/** \brief The spans (largest extent along an axis) meshed as they are: within them the
 * fans' products of lengths (squared lengths, the squared areas of corners) stay in
 * float's normal range, so that the triangles are those of the cloud at unit scale. */
constexpr double exact_span_lowest = 9.5367431640625e-07; // 2^-20
constexpr double exact_span_highest = 1099511627776.0;    // 2^40

/** \brief The largest extent along an axis of the points \a indices of \a positions
 * (finite ones), in double: above float's largest value when float cannot hold it; 0
 * for one position. */
inline double
spanOf (const PointPositions& positions, const Indices& indices)
{
  Eigen::Array3f lower = Eigen::Array3f::Constant (std::numeric_limits<float>::max());
  Eigen::Array3f upper = -lower;
  for (const index_t i : indices) {
    const Eigen::Array3f p = positions[i].array();
    lower = lower.min (p);
    upper = upper.max (p);
  }
  return (indices.empty() ? 0.0
                          : (upper.cast<double>() - lower.cast<double>()).maxCoeff());
}

/** \brief The power of two a cloud of span \a span is meshed at: 1 within the exact
 * spans, else the one that brings it to [1, 2). Scaling float values by a power of two
 * is exact, so the triangles are those of the cloud scaled by hand to unit size. */
inline float
meshingScale (double span)
{
  if (!(span > 0.0) || !std::isfinite (span) ||
      (span >= exact_span_lowest && span <= exact_span_highest))
    return (1.0f);
  return (static_cast<float> (std::ldexp (1.0, -std::ilogb (span))));
}
} // namespace fan_mesh
} // namespace pcl
