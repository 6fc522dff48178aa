/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/range_camera.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fan_mesh_tools {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxSide = 16384;
constexpr long long kMaxPixels = 1LL << 26;

void
refuse (const std::string& message)
{
  throw std::invalid_argument ("scanRangeImage: " + message);
}

} // namespace

void
checkRangeCamera (const RangeCamera& camera)
{
  if (camera.width < 1 || camera.width > kMaxSide || camera.height < 1 ||
      camera.height > kMaxSide)
    refuse ("width and height must be 1 to " + std::to_string (kMaxSide) + ", not " +
            std::to_string (camera.width) + "x" + std::to_string (camera.height));
  if (static_cast<long long> (camera.width) * camera.height > kMaxPixels)
    refuse ("width x height must be at most " + std::to_string (kMaxPixels) +
            " pixels, not " + std::to_string (camera.width) + "x" +
            std::to_string (camera.height));
  if (!(camera.horizontal_fov_deg > 0.0 && camera.horizontal_fov_deg < 180.0)) {
    std::ostringstream fov;
    fov << camera.horizontal_fov_deg;
    refuse ("the horizontal field of view must be in (0, 180) degrees, not " +
            fov.str());
  }
  if (!camera.position.allFinite() || !camera.look_at.allFinite() ||
      !camera.up.allFinite())
    refuse ("the position, look-at point and up vector must be finite");
  const Eigen::Vector3d view = camera.look_at - camera.position;
  if (!(view.norm() > 0.0))
    refuse ("the look-at point must differ from the position");
  if (!(view.normalized().cross (camera.up).norm() > 1e-9 * camera.up.norm()))
    refuse ("the up vector must not be zero or along the view");
  if (!(std::isfinite (camera.range_noise_sigma) && camera.range_noise_sigma >= 0.0))
    refuse ("the range noise sigma must be finite and not negative");
}

Eigen::Matrix3d
cameraRotation (const RangeCamera& camera)
{
  const Eigen::Vector3d forward = (camera.look_at - camera.position).normalized();
  const Eigen::Vector3d right = forward.cross (camera.up).normalized();
  Eigen::Matrix3d rotation;
  rotation.col (0) = right;
  rotation.col (1) = forward.cross (right); // down
  rotation.col (2) = forward;
  return rotation;
}

double
focalLengthInPixels (const RangeCamera& camera)
{
  return 0.5 * camera.width / std::tan (0.5 * camera.horizontal_fov_deg * kPi / 180.0);
}

Eigen::Vector3d
pixelRay (const RangeCamera& camera, int col, int row)
{
  const double f = focalLengthInPixels (camera);
  const Eigen::Vector3d in_camera (
      (col + 0.5 - 0.5 * camera.width) / f, (row + 0.5 - 0.5 * camera.height) / f, 1.0);
  return (cameraRotation (camera) * in_camera).normalized();
}

pcl::PointCloud<pcl::PointXYZ>
scanRangeImage (const ScanTarget& target, const RangeCamera& camera)
{
  checkRangeCamera (camera);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pcl::PointCloud<pcl::PointXYZ> cloud (static_cast<std::uint32_t> (camera.width),
                                        static_cast<std::uint32_t> (camera.height),
                                        pcl::PointXYZ (nan, nan, nan));
  // Each row writes its own points only. (at (col, row) refuses a frame of one row,
  // which PCL does not count as organized.)
#pragma omp parallel for schedule(dynamic, 4)
  for (int row = 0; row < camera.height; ++row)
    for (int col = 0; col < camera.width; ++col) {
      Eigen::Vector3d p;
      if (measureRay (target,
                      camera.position,
                      pixelRay (camera, col, row),
                      camera.range_noise_sigma,
                      {camera.seed, 0, row, col},
                      p))
        cloud[static_cast<std::size_t> (row) * camera.width + col] =
            pcl::PointXYZ (static_cast<float> (p.x()),
                           static_cast<float> (p.y()),
                           static_cast<float> (p.z()));
    }
  cloud.is_dense = false;
  cloud.sensor_origin_ << camera.position.cast<float>(), 0.0f;
  cloud.sensor_orientation_ =
      Eigen::Quaternionf (cameraRotation (camera).cast<float>());
  return cloud;
}

} // namespace fan_mesh_tools
