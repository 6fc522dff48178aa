/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The pixels of a range image: the depth rule.
 */

#include <pcl/surface/fan_mesh/image_pixels.h>

#include <cmath>

pcl::fan_mesh::ImagePixels::ImagePixels (const PointPositions& positions,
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
pcl::fan_mesh::ImagePixels::joins (index_t point, index_t neighbor) const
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

bool
pcl::fan_mesh::ImagePixels::links (index_t a, index_t b, index_t c) const
{
  const auto joined = [this] (index_t x, index_t y) {
    return (joins (x, y) && joins (y, x));
  };
  return (isMember (a) && joined (a, b) && joined (b, c) && joined (c, a));
}

bool
pcl::fan_mesh::ImagePixels::spans (index_t a, index_t b, index_t c) const
{
  if (!links (a, b, c))
    return (false);
  if (!(min_sine_ > 0.0f))
    return (true);
  const Eigen::Vector3f pa = positions_[a];
  const Eigen::Vector3f normal = (Eigen::Vector3f (positions_[b]) - pa)
                                     .cross (Eigen::Vector3f (positions_[c]) - pa);
  const Eigen::Vector3f ray =
      (pa + Eigen::Vector3f (positions_[b]) + Eigen::Vector3f (positions_[c])) / 3.0f -
      sensor_origin_;
  // Seen at no more than pi/2 - angle: |cos| of normal and ray at least sin (angle).
  return (std::abs (normal.dot (ray)) >= min_sine_ * normal.norm() * ray.norm());
}
