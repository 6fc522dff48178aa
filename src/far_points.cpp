/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The far-point rule: the robust box, the shells of distance out of it, the gap.
 */

#include <pcl/surface/fan_mesh/far_points.h>

#include <algorithm>
#include <cmath>
#include <limits>

pcl::fan_mesh::FarPointRule::FarPointRule (const Eigen::Vector3d& lower,
                                           const Eigen::Vector3d& upper)
: lower_ (lower), upper_ (upper), extent_ ((upper - lower).maxCoeff()), shells_ (shells)
{}

double
pcl::fan_mesh::FarPointRule::distance (const Eigen::Vector3f& p) const
{
  const Eigen::Vector3d q = p.cast<double>();
  return (std::max ({0.0, (lower_ - q).maxCoeff(), (q - upper_).maxCoeff()}));
}

void
pcl::fan_mesh::FarPointRule::add (const Eigen::Vector3f& p)
{
  if (shells_.empty())
    return;
  const double d = distance (p);
  Shell& shell =
      d > 0.0 ? shells_[std::clamp (std::ilogb (d) - lowest_exponent, 0, shells - 1)]
              : inside_;
  if (shell.count++ == 0) {
    shell.nearest = shell.farthest = d;
    shell.lower = shell.upper = p;
    return;
  }
  shell.nearest = std::min (shell.nearest, d);
  shell.farthest = std::max (shell.farthest, d);
  shell.lower = shell.lower.cwiseMin (p);
  shell.upper = shell.upper.cwiseMax (p);
}

void
pcl::fan_mesh::FarPointRule::finish()
{
  threshold_ = -1.0;
  bool started = false;
  double reach = 0.0; // the farthest out of the bulk so far
  const auto take = [&] (const Shell& shell) {
    bulk_lower_ = started ? bulk_lower_.cwiseMin (shell.lower) : shell.lower;
    bulk_upper_ = started ? bulk_upper_.cwiseMax (shell.upper) : shell.upper;
    reach = shell.farthest;
    started = true;
  };
  if (inside_.count > 0)
    take (inside_);
  for (const Shell& shell : shells_) {
    if (shell.count == 0)
      continue;
    // The bulk lies within the robust box widened by reach on every side.
    if (started && shell.nearest - reach > far_point_gap * (extent_ + 2.0 * reach)) {
      threshold_ = shell.nearest;
      return;
    }
    take (shell);
  }
}

bool
pcl::fan_mesh::FarPointRule::separates() const
{
  return (threshold_ >= 0.0);
}

bool
pcl::fan_mesh::FarPointRule::isFar (const Eigen::Vector3f& p) const
{
  return (threshold_ >= 0.0 && distance (p) >= threshold_);
}

bool
pcl::fan_mesh::FarPointRule::canSeparate (const Eigen::Vector3f& lower,
                                          const Eigen::Vector3f& upper) const
{
  // A far point lies over far_point_gap extents out of the robust box.
  return (!shells_.empty() &&
          std::max (distance (lower), distance (upper)) > far_point_gap * extent_);
}

void
pcl::fan_mesh::robustBox (const std::vector<Eigen::Vector3f>& sample,
                          Eigen::Vector3d& lower,
                          Eigen::Vector3d& upper)
{
  lower = upper = Eigen::Vector3d::Zero();
  const std::size_t n = sample.size();
  if (n == 0)
    return;
  const std::size_t low = n / 50, high = n - 1 - n / 50;
  std::vector<float> values (n);
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < n; ++i)
      values[i] = sample[i][a];
    std::nth_element (values.begin(), values.begin() + low, values.end());
    lower[a] = values[low];
    std::nth_element (values.begin(), values.begin() + high, values.end());
    upper[a] = values[high];
  }
}

pcl::fan_mesh::FarPointRule
pcl::fan_mesh::farPointRule (const PointPositions& positions, const Indices& indices)
{
  const std::size_t n = indices.size(), samples = std::min<std::size_t> (n, 2048);
  std::vector<Eigen::Vector3f> sample (samples);
  for (std::size_t s = 0; s < samples; ++s)
    sample[s] = positions[indices[s * n / samples]];
  Eigen::Vector3d lower, upper;
  robustBox (sample, lower, upper);
  FarPointRule rule (lower, upper);
  for (const index_t i : indices)
    rule.add (positions[i]);
  rule.finish();
  return (rule);
}

pcl::Indices
pcl::fan_mesh::separateFarPoints (const PointPositions& positions, Indices& indices)
{
  Indices far;
  if (indices.empty())
    return (far);
  const FarPointRule rule = farPointRule (positions, indices);
  if (!rule.separates())
    return (far);
  std::size_t kept = 0;
  for (const index_t i : indices)
    if (rule.isFar (positions[i]))
      far.push_back (i);
    else
      indices[kept++] = i;
  indices.resize (kept);
  return (far);
}
