/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The pixels of a range image (an organized cloud): which take part, and which may be
 * joined by an edge or a triangle without crossing a depth jump.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief A range image of width × height points (point r · width + c at pixel (r,
 * c)) seen from \a sensor_origin. Two pixels are across a depth jump when the edge
 * between them runs within depth_jump_angle of the sensor's ray (OrganizedFastMesh's
 * shadow test); a triangle is also refused when it is seen at more than pi/2 less that
 * angle. */
class PCL_FAN_MESH_EXPORTS ImagePixels {
public:
  /** \param[in] members the cloud indices that take part (finite points)
   * \param[in] depth_jump_angle radians, 0 for no depth rule */
  ImagePixels (const PointPositions& positions,
               std::size_t width,
               std::size_t height,
               const Indices& members,
               const Eigen::Vector3f& sensor_origin,
               float depth_jump_angle);

  /** \brief Whether \a neighbor may be joined to \a point by an edge: a member, and not
   * across a depth jump seen from \a point. */
  bool
  joins (index_t point, index_t neighbor) const;

  /** \brief Whether the pixels \a a, \a b, \a c are members, with no edge between
   * them across a depth jump either way (joins): OrganizedFastMesh's rule. */
  bool
  links (index_t a, index_t b, index_t c) const;

  /** \brief Whether the triangle \a a, \a b, \a c may be made of these pixels:
   * members, no edge across a depth jump either way (joins), and seen from the sensor
   * at no more than pi/2 less the depth jump angle (its normal against the ray to its
   * centre): the triangles of a range image and those closing its holes. */
  bool
  spans (index_t a, index_t b, index_t c) const;

  /** \brief Whether cloud index \a point takes part (a finite point). */
  inline bool
  isMember (index_t point) const
  {
    return (member_[static_cast<std::size_t> (point)] != 0);
  }

  inline std::size_t
  width () const
  {
    return (width_);
  }

  inline std::size_t
  height () const
  {
    return (height_);
  }

  inline const PointPositions&
  positions () const
  {
    return (positions_);
  }

private:
  const PointPositions& positions_;
  std::size_t width_, height_;
  std::vector<std::uint8_t> member_;
  Eigen::Vector3f sensor_origin_;
  float min_sine_; ///< of the depth jump angle: an edge nearer the ray is a jump
};
} // namespace fan_mesh
} // namespace pcl
