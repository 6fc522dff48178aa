/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/point_spacing.h"

#include "eval/mesh_metrics.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace fan_mesh_tools {
namespace {
/** The order of distinctPoints (): x, then y, then z. */
bool
lexicographicLess (const Eigen::Vector3f& a, const Eigen::Vector3f& b)
{
  return (
      std::lexicographical_compare (a.data(), a.data() + 3, b.data(), b.data() + 3));
}
} // namespace

PointSpacing::PointSpacing (const std::vector<Eigen::Vector3f>& points)
{
  distinct_.reserve (points.size());
  std::copy_if (points.begin(),
                points.end(),
                std::back_inserter (distinct_),
                [] (const Eigen::Vector3f& p) { return (p.allFinite()); });
  std::sort (distinct_.begin(), distinct_.end(), lexicographicLess);
  distinct_.erase (std::unique (distinct_.begin(), distinct_.end()), distinct_.end());
  spacing_ = nearestDistances (distinct_);
  if (distinct_.size() >= 2)
    mean_ = std::accumulate (spacing_.begin(), spacing_.end(), 0.0) /
            static_cast<double> (spacing_.size());
}

double
PointSpacing::at (const Eigen::Vector3f& p) const
{
  const auto found =
      std::lower_bound (distinct_.begin(), distinct_.end(), p, lexicographicLess);
  if (!p.allFinite() || found == distinct_.end() || *found != p)
    return (std::numeric_limits<double>::quiet_NaN());
  return (spacing_[found - distinct_.begin()]);
}
} // namespace fan_mesh_tools
