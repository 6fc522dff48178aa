// Organized range images of the virtual scanner: a frame has width x height points, NaN
// exactly where a pixel's ray misses, hits on the surface along their pixel's ray, the
// camera's pose as the cloud's sensor pose, deterministic range noise along the rays,
// and bad cameras refused with an error.
#include <gtest/gtest.h>

#include "eval/range_camera.h"
#include "eval/ray_box.h"
#include "eval/scan_scenes.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

using namespace fan_mesh_tools;

namespace {

Eigen::Vector3d
toEigen (const pcl::PointXYZ& p)
{
  return {p.x, p.y, p.z};
}

bool
isFinite (const pcl::PointXYZ& p)
{
  return std::isfinite (p.x) && std::isfinite (p.y) && std::isfinite (p.z);
}

// The two boxes of makeBoxBeforeWall (), as its documentation gives them.
const Eigen::AlignedBox3d kCube (Eigen::Vector3d (-0.2, -0.2, 1.0),
                                 Eigen::Vector3d (0.2, 0.2, 1.4));
const Eigen::AlignedBox3d kWall (Eigen::Vector3d (-1.5, -1.5, 2.0),
                                 Eigen::Vector3d (1.5, 1.5, 2.02));

// Whether the ray from the origin along d meets the cube or the wall (exact slab test).
bool
rayMeetsBoxOrWall (const Eigen::Vector3d& d)
{
  double t0, t1;
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  return clipToBox (kCube, o, d, t0, t1) || clipToBox (kWall, o, d, t0, t1);
}

void
expectRefused (const RangeCamera& camera, const std::string& words)
{
  const auto scene = makeBoxBeforeWall();
  try {
    scanRangeImage (*scene, camera);
    ADD_FAILURE() << "accepted; expected an error about " << words;
  }
  catch (const std::invalid_argument& e) {
    EXPECT_NE (std::string (e.what()).find (words), std::string::npos) << e.what();
  }
}

} // namespace

TEST (RangeCamera, FrameHasWidthTimesHeightPointsAndNaNExactlyWhereRaysMiss)
{
  const auto scene = makeBoxBeforeWall();
  const RangeCamera camera = boxBeforeWallCamera (160, 120);
  const auto frame = scanRangeImage (*scene, camera);
  ASSERT_EQ (frame.width, 160u);
  ASSERT_EQ (frame.height, 120u);
  ASSERT_EQ (frame.size(), 160u * 120u);
  EXPECT_TRUE (frame.isOrganized());
  EXPECT_FALSE (frame.is_dense);
  std::size_t misses = 0, wrong = 0;
  double worst_distance = 0.0, worst_off_ray = 0.0;
  for (int row = 0; row < camera.height; ++row)
    for (int col = 0; col < camera.width; ++col) {
      const pcl::PointXYZ& p = frame.at (col, row);
      const Eigen::Vector3d ray = pixelRay (camera, col, row);
      const bool hit = isFinite (p);
      // A miss is NaN in all three coordinates, never in one alone.
      if (!hit && !(std::isnan (p.x) && std::isnan (p.y) && std::isnan (p.z)))
        ++wrong;
      if (hit != rayMeetsBoxOrWall (ray))
        ++wrong;
      if (!hit) {
        ++misses;
        continue;
      }
      const Eigen::Vector3d q = toEigen (p);
      worst_distance = std::max (worst_distance, std::abs (scene->signedDistance (q)));
      worst_off_ray = std::max (worst_off_ray, (q - q.dot (ray) * ray).norm());
    }
  EXPECT_EQ (wrong, 0u);
  // At 90 degrees the image spans +-2 m at the wall: its left and right margins miss.
  EXPECT_GT (misses, frame.size() / 10);
  EXPECT_LT (misses, frame.size() / 2);
  for (const auto& corner :
       {frame.at (0, 0), frame.at (159, 0), frame.at (0, 119), frame.at (159, 119)})
    EXPECT_FALSE (isFinite (corner));
  EXPECT_TRUE (isFinite (frame.at (80, 60)));
  EXPECT_LT (worst_distance, 1e-6); // float storage of the coordinates dominates
  EXPECT_LT (worst_off_ray, 1e-6);
}

TEST (RangeCamera, SensorPoseIsTheCameraPoseAndRowZeroIsTheTop)
{
  const Eigen::Vector3d center (0.5, -0.3, 0.2);
  const auto sphere = makeSphere (center, 1.0);
  RangeCamera camera;
  camera.width = 41;
  camera.height = 31;
  camera.horizontal_fov_deg = 50.0;
  camera.position = {4.0, 1.0, 2.0};
  camera.look_at = center;
  camera.up = Eigen::Vector3d::UnitZ();
  const auto frame = scanRangeImage (*sphere, camera);
  EXPECT_TRUE (
      frame.sensor_origin_.isApprox (Eigen::Vector4f (4.0f, 1.0f, 2.0f, 0.0f)));
  const Eigen::Matrix3d rotation = cameraRotation (camera);
  EXPECT_TRUE (rotation.isUnitary (1e-12));
  EXPECT_NEAR (rotation.determinant(), 1.0, 1e-12);
  EXPECT_TRUE (frame.sensor_orientation_.toRotationMatrix().isApprox (
      rotation.cast<float>(), 1e-6f));
  // The camera's z looks at the target, its y points down (away from up).
  const Eigen::Vector3d forward = (center - camera.position).normalized();
  EXPECT_TRUE (rotation.col (2).isApprox (forward, 1e-12));
  EXPECT_LT (rotation.col (1).dot (camera.up), 0.0);
  // The centre pixel sees the sphere's nearest point straight ahead, at the range
  // |position - center| - radius; in the camera frame x = y = 0.
  const Eigen::Vector3d p = toEigen (frame.at (20, 15));
  const Eigen::Vector3d local = rotation.transpose() * (p - camera.position);
  EXPECT_NEAR (local.x(), 0.0, 1e-5);
  EXPECT_NEAR (local.y(), 0.0, 1e-5);
  EXPECT_NEAR (local.z(), (camera.position - center).norm() - 1.0, 1e-5);
  // A hit of the top half lies higher (along up) than one of the bottom half.
  EXPECT_GT (frame.at (20, 8).z, frame.at (20, 22).z);
  // The pixel rays span the field of view: focal length (w / 2) / tan (fov / 2).
  EXPECT_NEAR (
      focalLengthInPixels (camera), 20.5 / std::tan (25.0 * M_PI / 180.0), 1e-9);
}

TEST (RangeCamera, RangeNoiseMovesHitsAlongTheirRaysBySigmaAndDependsOnTheSeedAlone)
{
  const auto scene = makeBoxBeforeWall();
  RangeCamera camera = boxBeforeWallCamera (200, 150);
  const auto clean = scanRangeImage (*scene, camera);
  camera.range_noise_sigma = 0.005;
  camera.seed = 7;
  const auto noisy = scanRangeImage (*scene, camera);
  const auto again = scanRangeImage (*scene, camera);
  camera.seed = 8;
  const auto other = scanRangeImage (*scene, camera);
  ASSERT_EQ (noisy.size(), clean.size());
  std::size_t hits = 0, same_again = 0, same_other = 0, mask_differs = 0;
  double sum2 = 0.0, worst_off_ray = 0.0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    if (isFinite (clean[i]) != isFinite (noisy[i]))
      ++mask_differs; // the noise moves hits; it makes no miss and no hit
    if (!isFinite (clean[i]))
      continue;
    ++hits;
    const Eigen::Vector3d c = toEigen (clean[i]), n = toEigen (noisy[i]);
    const Eigen::Vector3d ray = c.normalized(); // the camera is at the origin
    sum2 += (n - c).squaredNorm();
    worst_off_ray = std::max (worst_off_ray, (n - n.dot (ray) * ray).norm());
    same_again += toEigen (again[i]) == n ? 1 : 0;
    same_other += toEigen (other[i]) == n ? 1 : 0;
  }
  EXPECT_EQ (mask_differs, 0u);
  ASSERT_GT (hits, 10000u);
  EXPECT_NEAR (std::sqrt (sum2 / hits), 0.005, 0.0003);
  EXPECT_LT (worst_off_ray, 1e-6);
  EXPECT_EQ (same_again, hits);
  EXPECT_LT (same_other, hits / 100);
}

TEST (RangeCamera, BadCamerasAreRefusedWithAnErrorThatNamesTheValue)
{
  RangeCamera camera = boxBeforeWallCamera (64, 48);
  camera.width = 0;
  expectRefused (camera, "width and height must be 1 to 16384, not 0x48");
  camera.width = 20000;
  expectRefused (camera, "not 20000x48");
  camera.width = camera.height = 16384;
  expectRefused (camera, "at most 67108864 pixels");
  camera = boxBeforeWallCamera (64, 48);
  for (const double fov :
       {0.0, 180.0, -5.0, std::numeric_limits<double>::quiet_NaN()}) {
    camera.horizontal_fov_deg = fov;
    expectRefused (camera, "field of view must be in (0, 180) degrees");
  }
  camera = boxBeforeWallCamera (64, 48);
  camera.position.x() = std::numeric_limits<double>::quiet_NaN();
  expectRefused (camera, "must be finite");
  camera = boxBeforeWallCamera (64, 48);
  camera.look_at = camera.position;
  expectRefused (camera, "look-at point must differ");
  camera = boxBeforeWallCamera (64, 48);
  camera.up = Eigen::Vector3d (0.0, 0.0, 2.0);
  expectRefused (camera, "up vector must not be zero or along the view");
  camera.up = Eigen::Vector3d::Zero();
  expectRefused (camera, "up vector must not be zero or along the view");
  camera = boxBeforeWallCamera (64, 48);
  camera.range_noise_sigma = -0.1;
  expectRefused (camera, "noise sigma");
  // The smallest frames work: one pixel (its ray hits the cube at 1 m) and one row
  // (which PCL does not count as organized).
  const auto pixel = scanRangeImage (*makeBoxBeforeWall(), boxBeforeWallCamera (1, 1));
  ASSERT_EQ (pixel.size(), 1u);
  EXPECT_NEAR (pixel[0].z, 1.0f, 1e-6f);
  const auto row = scanRangeImage (*makeBoxBeforeWall(), boxBeforeWallCamera (9, 1));
  ASSERT_EQ (row.width, 9u);
  ASSERT_EQ (row.height, 1u);
  EXPECT_NEAR (row[4].z, 1.0f, 1e-6f);
  EXPECT_FALSE (std::isfinite (row[0].z)); // 45 degrees aside: beyond the wall's edge
}
