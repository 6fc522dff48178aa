/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The neighbours of an organized cloud's point from the pixels around it: no k-NN
 * structure, and no neighbour across a depth jump.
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
/** \brief The walk's NeighborSearch over a range image (an organized cloud of width ×
 * height points, point r · width + c at pixel (r, c)): the k nearest of a point are the
 * k nearest in space among the pixels of the smallest square window around it that
 * holds k of them, and one ring of pixels more (ties by index). A pixel is no neighbour
 * when it is not a member (no finite point, or not taking part), or when it lies across
 * a depth jump: the edge to it runs within depth_jump_angle of the sensor's ray through
 * the query (OrganizedFastMesh's shadow test). Windows grow to at most
 * max_ring pixels from the query. */
class PCL_FAN_MESH_EXPORTS PixelWindows : public NeighborSearch {
public:
  /** \param[in] members the cloud indices that take part (finite points)
   * \param[in] depth_jump_angle radians, 0 for no depth rule */
  PixelWindows (const PointPositions& positions,
                std::size_t width,
                std::size_t height,
                const Indices& members,
                const Eigen::Vector3f& sensor_origin,
                float depth_jump_angle);

  int
  nearestKSearch (index_t point,
                  int k,
                  Indices& indices,
                  std::vector<float>& sqr_distances) const override;

  /** \brief Whether \a neighbor may be a neighbour of \a point (a member, and not
   * across a depth jump). */
  bool
  joins (index_t point, index_t neighbor) const;

private:
  const PointPositions& positions_;
  std::size_t width_, height_;
  std::vector<std::uint8_t> member_;
  Eigen::Vector3f sensor_origin_;
  float min_sine_; ///< of the depth jump angle: an edge nearer the ray is a jump
};
} // namespace fan_mesh
} // namespace pcl
