/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Organized range images: one view of the virtual scanner as a pinhole range camera,
 * width x height pixels, NaN where a pixel's ray misses (as PCL's organized clouds of
 * depth sensors).
 */

#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include "eval/scan_simulator.h"

#include <cstdint>

namespace fan_mesh_tools {

/** \brief A pinhole range camera: its image, its field of view and its pose. The camera
 * frame is PCL's (that of OrganizedFastMesh and the OpenNI grabber): x to the right of
 * the image, y down, z forward. Pixels are square, so the vertical field of view
 * follows from the aspect. The defaults are a 640 x 480 camera at the origin looking
 * along +z with y down, whose rotation (cameraRotation ()) is the identity.
 */
struct RangeCamera {
  int width = 640;                 ///< pixels a row, 1 to 16384
  int height = 480;                ///< rows, 1 to 16384; width x height at most 2^26
  double horizontal_fov_deg = 60.; ///< full horizontal angle, in (0, 180) degrees
  Eigen::Vector3d position{0.0, 0.0, 0.0};
  Eigen::Vector3d look_at{0.0, 0.0, 1.0};
  Eigen::Vector3d up{
      0.0, -1.0, 0.0};            ///< towards the image's top row; not along the view
  double range_noise_sigma = 0.0; ///< Gaussian noise along the ray (absolute units)
  std::uint32_t seed = 1;
};

/** \brief Throws std::invalid_argument, with a message that names the bad value, unless
 * \a camera is usable: sizes in range, field of view in (0, 180) degrees, finite pose
 * with look_at away from position and up not along the view, noise sigma finite and
 * not negative. */
void
checkRangeCamera (const RangeCamera& camera);

/** \brief The camera's rotation: its columns are the camera's x (right), y (down) and z
 * (forward) axes in world coordinates, so that world = position + rotation * camera.
 * \a camera must pass checkRangeCamera (). */
Eigen::Matrix3d
cameraRotation (const RangeCamera& camera);

/** \brief The focal length in pixels, (width / 2) / tan (horizontal_fov / 2). */
double
focalLengthInPixels (const RangeCamera& camera);

/** \brief The unit direction, in world coordinates, of the ray through the centre of
 * pixel (\a col, \a row); row 0 is the top row, col 0 the left column. */
Eigen::Vector3d
pixelRay (const RangeCamera& camera, int col, int row);

/** \brief One frame of \a camera: an organized cloud of width x height points in world
 * coordinates, point (col, row) at index row * width + col (cloud.at (col, row)), the
 * target's first hit along that pixel's ray moved by the range noise (measureRay (),
 * key (seed, view 0, row, col): the same frame for the same seed, whatever the thread
 * count). A pixel whose ray misses has NaN x, y and z; is_dense is false.
 * sensor_origin_ is the camera position, sensor_orientation_ its rotation
 * (cameraRotation ()), so that PCD's VIEWPOINT keeps the pose. Throws
 * std::invalid_argument for a camera that checkRangeCamera () refuses.
 */
pcl::PointCloud<pcl::PointXYZ>
scanRangeImage (const ScanTarget& target, const RangeCamera& camera);

} // namespace fan_mesh_tools
