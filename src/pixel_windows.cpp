/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Pixel windows: ring by ring around the query pixel.
 */

#include <pcl/surface/fan_mesh/pixel_windows.h>

#include <algorithm>
#include <cmath>
#include <utility>

pcl::fan_mesh::PixelWindows::PixelWindows (const PointPositions& positions,
                                           std::size_t width,
                                           std::size_t height,
                                           const Indices& members,
                                           const Eigen::Vector3f& sensor_origin,
                                           float depth_jump_angle)
: positions_ (positions)
, width_ (width)
, height_ (height)
, member_ (width * height, 0)
, sensor_origin_ (sensor_origin)
, min_sine_ (std::sin (depth_jump_angle))
{
  for (const index_t i : members)
    if (i >= 0 && static_cast<std::size_t> (i) < member_.size())
      member_[static_cast<std::size_t> (i)] = 1;
}

bool
pcl::fan_mesh::PixelWindows::joins (index_t point, index_t neighbor) const
{
  if (!member_[static_cast<std::size_t> (neighbor)])
    return (false);
  if (!(min_sine_ > 0.0f))
    return (true);
  const Eigen::Vector3f p = positions_[point];
  const Eigen::Vector3f edge = Eigen::Vector3f (positions_[neighbor]) - p;
  const Eigen::Vector3f ray = p - sensor_origin_;
  // Across a jump when the angle between edge and ray is below the depth jump angle:
  // |edge × ray| < sin (angle) |edge| |ray|.
  return (edge.cross (ray).squaredNorm() >=
          min_sine_ * min_sine_ * edge.squaredNorm() * ray.squaredNorm());
}

int
pcl::fan_mesh::PixelWindows::nearestKSearch (index_t point,
                                             int k,
                                             Indices& indices,
                                             std::vector<float>& sqr_distances) const
{
  indices.clear();
  sqr_distances.clear();
  if (k < 1 || point < 0 || static_cast<std::size_t> (point) >= member_.size())
    return (0);
  thread_local std::vector<std::pair<float, index_t>> found;
  found.clear();
  const Eigen::Vector3f p = positions_[point];
  const long row = static_cast<long> (static_cast<std::size_t> (point) / width_);
  const long col = static_cast<long> (static_cast<std::size_t> (point) % width_);
  const long w = static_cast<long> (width_), h = static_cast<long> (height_);
  const auto consider = [&] (long r, long c) {
    if (r < 0 || r >= h || c < 0 || c >= w)
      return;
    const index_t q = static_cast<index_t> (r * w + c);
    if (joins (point, q))
      found.emplace_back ((Eigen::Vector3f (positions_[q]) - p).squaredNorm(), q);
  };
  if (member_[static_cast<std::size_t> (point)])
    found.emplace_back (0.0f, point);
  // Rings until k are found, then one more; at most max_ring (a sparse image region
  // stops the window, as a k-NN structure would reach farther).
  const long max_ring =
      2 * static_cast<long> (std::ceil (std::sqrt (static_cast<double> (k)))) + 2;
  long enough_at = -1;
  for (long ring = 1; ring <= max_ring; ++ring) {
    for (long c = col - ring; c <= col + ring; ++c) {
      consider (row - ring, c);
      consider (row + ring, c);
    }
    for (long r = row - ring + 1; r <= row + ring - 1; ++r) {
      consider (r, col - ring);
      consider (r, col + ring);
    }
    if (enough_at < 0 && found.size() >= static_cast<std::size_t> (k))
      enough_at = ring;
    if (enough_at >= 0 && ring > enough_at)
      break;
  }
  const std::size_t n = std::min (found.size(), static_cast<std::size_t> (k));
  std::partial_sort (found.begin(), found.begin() + n, found.end());
  indices.resize (n);
  sqr_distances.resize (n);
  for (std::size_t i = 0; i < n; ++i) {
    sqr_distances[i] = found[i].first;
    indices[i] = found[i].second;
  }
  return (static_cast<int> (n));
}
