// Composite scenes of the virtual scanner: the union of shapes (minimum of the signed
// distances, area of disjoint parts, samples on the union's surface where parts
// overlap) and the box before a wall, whose depth image has two levels.
#include <gtest/gtest.h>

#include "eval/range_camera.h"
#include "eval/scan_scenes.h"

#include <cmath>
#include <stdexcept>

using namespace fan_mesh_tools;

namespace {
constexpr double kPi = 3.14159265358979323846;
} // namespace

TEST (ScanScenes, UnionIsTheMinimumOfItsPartsAndTheSumOfTheirAreas)
{
  const auto a = makeSphere ({0.0, 0.0, 0.0}, 1.0);
  const auto b = makeBox ({3.0, 0.0, 0.0}, {0.5, 0.5, 0.5});
  const auto both = makeUnion ({a, b});
  for (const Eigen::Vector3d& p : {Eigen::Vector3d (0.0, 0.0, 0.0),
                                   Eigen::Vector3d (1.5, 0.2, 0.0),
                                   Eigen::Vector3d (3.0, 0.1, 0.2),
                                   Eigen::Vector3d (-2.0, 4.0, 1.0)})
    EXPECT_EQ (both->signedDistance (p),
               std::min (a->signedDistance (p), b->signedDistance (p)));
  EXPECT_NEAR (both->area(), 4.0 * kPi + 6.0, 1e-12);
  EXPECT_TRUE (both->bounds().min().isApprox (Eigen::Vector3d (-1.0, -1.0, -1.0)));
  EXPECT_TRUE (both->bounds().max().isApprox (Eigen::Vector3d (3.5, 1.0, 1.0)));
  EXPECT_THROW (makeUnion ({}), std::invalid_argument);
  EXPECT_THROW (makeUnion ({a, nullptr}), std::invalid_argument);
}

TEST (ScanScenes, UnionSamplesLieOnTheUnionsSurfaceWhereItsPartsOverlap)
{
  // Two unit spheres 1 apart: each hides a quarter of the other's area (a cap of
  // height 1/2: 2 pi r h = pi), so the visible surface is 2 x 3 pi, half on each
  // sphere.
  const auto left = makeSphere ({-0.5, 0.0, 0.0}, 1.0);
  const auto right = makeSphere ({0.5, 0.0, 0.0}, 1.0);
  const auto both = makeUnion ({left, right});
  const auto samples = both->sampleSurface (100000, 3);
  ASSERT_EQ (samples.size(), 100000u);
  std::size_t on_left = 0;
  for (const auto& s : samples) {
    ASSERT_LT (std::abs (both->signedDistance (s)), 1e-12);
    ASSERT_GE (left->signedDistance (s), -1e-12);
    ASSERT_GE (right->signedDistance (s), -1e-12);
    on_left += s.x() < 0.0 ? 1 : 0;
  }
  EXPECT_NEAR (on_left / 100000.0, 0.5, 0.01);
  const auto again = both->sampleSurface (100000, 3);
  EXPECT_TRUE (std::equal (samples.begin(), samples.end(), again.begin()));
}

TEST (ScanScenes, BoxBeforeWallDepthImageHasTwoLevels)
{
  const auto scene = makeBoxBeforeWall();
  EXPECT_NEAR (scene->area(),
               6 * 0.4 * 0.4 + 2 * 3.0 * 3.0 + 4 * 3.0 * 0.02,
               1e-12); // disjoint parts: the sum is exact
  const RangeCamera camera = boxBeforeWallCamera (320, 240);
  const auto frame = scanRangeImage (*scene, camera);
  // In the camera frame (the identity rotation) a point's z is its depth.
  std::size_t near = 0, far = 0, other = 0, cube_pixels = 0;
  for (int row = 0; row < camera.height; ++row)
    for (int col = 0; col < camera.width; ++col) {
      const Eigen::Vector3d ray = pixelRay (camera, col, row);
      // The cube's front face (|x|, |y| <= 0.2 at z = 1) covers these pixels.
      cube_pixels +=
          std::abs (ray.x() / ray.z()) <= 0.2 && std::abs (ray.y() / ray.z()) <= 0.2
              ? 1
              : 0;
      const float z = frame.at (col, row).z;
      if (!std::isfinite (z))
        continue;
      if (std::abs (z - 1.0f) < 1e-5f)
        ++near;
      else if (std::abs (z - 2.0f) < 1e-5f)
        ++far;
      else
        ++other;
    }
  EXPECT_EQ (other, 0u);
  EXPECT_EQ (near, cube_pixels);
  EXPECT_GT (near, 1000u);
  EXPECT_GT (far, 10 * near);
  // Along the middle row: wall, the cube, wall again, each step between two
  // neighbouring pixels.
  int steps = 0;
  for (int col = 1; col < camera.width; ++col) {
    const float a = frame.at (col - 1, camera.height / 2).z;
    const float b = frame.at (col, camera.height / 2).z;
    if (std::isfinite (a) && std::isfinite (b) && std::abs (a - b) > 0.99f)
      ++steps;
  }
  EXPECT_EQ (steps, 2);
}
