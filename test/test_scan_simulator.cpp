// Virtual range scanner: hits lie on the true surface, range noise has the requested
// sigma, the views see what they should (and only that), sizes and seeds behave.
#include <pcl/search/kdtree.h>

#include <gtest/gtest.h>

#include "eval/mesh_ray_caster.h"
#include "eval/scan_simulator.h"

#include <cmath>

using namespace fan_mesh_tools;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<Shape::ConstPtr>
testShapes ()
{
  return {makeSphere ({0.3, -0.2, 0.1}, 1.0),
          makeTorus ({0.0, 0.5, 0.0}, 1.0, 0.3),
          makeBox ({0.1, 0.2, 0.3}, {1.0, 0.7, 0.4})};
}

Eigen::Vector3d
toEigen (const pcl::PointXYZ& p)
{
  return {p.x, p.y, p.z};
}

// Mean and standard deviation of the signed distances of the cloud's points.
std::pair<double, double>
signedDistanceStats (const Shape& shape, const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  double sum = 0.0, sum2 = 0.0;
  for (const auto& p : cloud) {
    const double d = shape.signedDistance (toEigen (p));
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / cloud.size();
  return {mean, std::sqrt (sum2 / cloud.size() - mean * mean)};
}

} // namespace

TEST (ScanSimulator, PointsLieOnTheSurfaceWithoutNoise)
{
  ScanSettings settings;
  settings.rows = settings.cols = 150;
  for (const auto& shape : testShapes()) {
    const auto cloud = scan (*shape, viewsAround (*shape, 10), settings);
    ASSERT_GT (cloud.size(), 10000u);
    double worst = 0.0;
    for (const auto& p : cloud)
      worst = std::max (worst, std::abs (shape->signedDistance (toEigen (p))));
    EXPECT_LT (worst, 1e-6); // float storage of the coordinates dominates
  }
}

TEST (ScanSimulator, RangeNoiseOnFacesSeenHeadOnHasTheRequestedSigma)
{
  // The six axis views see only the box faces facing them, at incidence < 15 degrees,
  // so the noise along the ray shows almost unchanged in the signed distance.
  const auto box = makeBox ({0.1, 0.2, 0.3}, {1.0, 0.7, 0.4});
  ScanSettings settings;
  settings.rows = settings.cols = 200;
  settings.range_noise_sigma = 0.01;
  const auto cloud = scan (*box, viewsAround (*box, 6), settings);
  const auto [mean, sigma] = signedDistanceStats (*box, cloud);
  EXPECT_NEAR (sigma, 0.01, 0.001);
  EXPECT_NEAR (mean, 0.0, 0.001);
}

TEST (ScanSimulator, RangeNoiseMovesPointsAlongTheRayBySigma)
{
  const auto torus = makeTorus ({0.0, 0.5, 0.0}, 1.0, 0.3);
  ScanSettings settings;
  settings.rows = settings.cols = 150;
  const auto views = viewsAround (*torus, 8);
  const auto clean = scan (*torus, views, settings);
  settings.range_noise_sigma = 0.02;
  const auto noisy = scan (*torus, views, settings);
  ASSERT_EQ (clean.size(),
             noisy.size()); // same rays hit: noise is applied after the hit
  double sum2 = 0.0;
  for (std::size_t i = 0; i < clean.size(); ++i)
    sum2 += (toEigen (noisy[i]) - toEigen (clean[i])).squaredNorm();
  EXPECT_NEAR (std::sqrt (sum2 / clean.size()), 0.02, 0.002);
  // On the curved torus the normal component is smaller: sigma * rms(cos incidence).
  const auto [mean, sigma] = signedDistanceStats (*torus, noisy);
  EXPECT_LT (sigma, 0.02);
  EXPECT_GT (sigma, 0.5 * 0.02);
  EXPECT_NEAR (mean, 0.0, 0.002);
}

TEST (ScanSimulator, SixAxisViewsSeeTheWholeSphere)
{
  const Eigen::Vector3d center (0.3, -0.2, 0.1);
  const auto sphere = makeSphere (center, 1.0);
  ScanSettings settings;
  settings.rows = settings.cols = 200;
  const auto views = viewsAround (*sphere, 6);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> (
      scan (*sphere, views, settings));
  // Grid spacing at the point nearest to a view.
  const double range = (views[0].position - center).norm() - 1.0;
  const double spacing =
      range * settings.field_of_view_deg * kPi / 180.0 / settings.cols;
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud (cloud);
  pcl::Indices index (1);
  std::vector<float> sqr (1);
  double worst = 0.0;
  for (const auto& s : sphere->sampleSurface (20000, 3)) {
    tree.nearestKSearch (pcl::PointXYZ (s.x(), s.y(), s.z()), 1, index, sqr);
    worst = std::max (worst, std::sqrt (static_cast<double> (sqr[0])));
  }
  EXPECT_LT (worst, 2.0 * spacing);
}

TEST (ScanSimulator, OnlyTheFirstHitAlongEachRayIsKept)
{
  // Every point must see its view: nothing of the surface lies between them. One view
  // of a torus from the side, where the far half of the tube hides behind the near
  // half.
  const auto torus = makeTorus ({0.0, 0.0, 0.0}, 1.0, 0.3);
  const ScanView view{{4.0, 0.0, 0.5}, {0.0, 0.0, 0.0}};
  ScanSettings settings;
  settings.rows = settings.cols = 200;
  const auto cloud = scan (*torus, {view}, settings);
  ASSERT_GT (cloud.size(), 5000u);
  std::size_t blocked = 0;
  for (const auto& pt : cloud) {
    const Eigen::Vector3d p = toEigen (pt), d = view.position - p;
    for (double t = 1e-3; t < 1.0; t += 1e-3)
      if (torus->signedDistance (p + t * d) < -1e-9) {
        ++blocked;
        break;
      }
  }
  EXPECT_EQ (blocked, 0u);
}

TEST (ScanSimulator, ScanToSizeIsWithinTenPercentOfTheTarget)
{
  const auto shapes = testShapes();
  const std::size_t targets[] = {50000, 200000, 20000};
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const auto cloud =
        scanToSize (*shapes[i], viewsAround (*shapes[i], 6 + 4 * i), targets[i]);
    EXPECT_NEAR (static_cast<double> (cloud.size()), targets[i], 0.1 * targets[i])
        << "shape " << i;
  }
}

TEST (ScanSimulator, SameSeedGivesTheSameCloudAndAnotherSeedDoesNot)
{
  const auto torus = makeTorus ({0.0, 0.5, 0.0}, 1.0, 0.3);
  const auto views = viewsAround (*torus, 9);
  const auto a = scanToSize (*torus, views, 30000, 0.01, 7);
  const auto b = scanToSize (*torus, views, 30000, 0.01, 7);
  const auto c = scanToSize (*torus, views, 30000, 0.01, 8);
  ASSERT_EQ (a.size(), b.size());
  ASSERT_EQ (a.size(), c.size());
  std::size_t same_ab = 0, same_ac = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same_ab += toEigen (a[i]) == toEigen (b[i]) ? 1 : 0;
    same_ac += toEigen (a[i]) == toEigen (c[i]) ? 1 : 0;
  }
  EXPECT_EQ (same_ab, a.size());
  EXPECT_LT (same_ac, a.size() / 100);
}

TEST (ScanSimulator, BoxIsSeenOnAllSixFaces)
{
  const Eigen::Vector3d center (0.1, 0.2, 0.3), half (1.0, 0.7, 0.4);
  const auto box = makeBox (center, half);
  ScanSettings settings;
  settings.rows = settings.cols = 120;
  const auto cloud = scan (*box, viewsAround (*box, 6), settings);
  std::size_t on_face[6] = {0, 0, 0, 0, 0, 0};
  for (const auto& p : cloud) {
    const Eigen::Vector3d local = toEigen (p) - center;
    for (int a = 0; a < 3; ++a) {
      on_face[2 * a] += std::abs (local[a] - half[a]) < 1e-6 ? 1 : 0;
      on_face[2 * a + 1] += std::abs (local[a] + half[a]) < 1e-6 ? 1 : 0;
    }
  }
  for (int f = 0; f < 6; ++f)
    EXPECT_GT (on_face[f], 1000u) << "face " << f;
}

TEST (ScanSimulator, SurfaceSamplesAreOnTheSurfaceAndUniformByArea)
{
  const double R = 1.0, r = 0.3;
  const auto torus = makeTorus ({0.0, 0.5, 0.0}, R, r);
  EXPECT_NEAR (torus->area(), 4.0 * kPi * kPi * R * r, 1e-12);
  const auto samples = torus->sampleSurface (200000, 4);
  ASSERT_EQ (samples.size(), 200000u);
  std::size_t outer = 0;
  for (const auto& s : samples) {
    ASSERT_LT (std::abs (torus->signedDistance (s)), 1e-12);
    outer += std::hypot (s.x(), s.y() - 0.5) > R ? 1 : 0;
  }
  // Area of the outer half (cos phi > 0) over the whole: (pi R + 2 r) / (2 pi R).
  EXPECT_NEAR (static_cast<double> (outer) / samples.size(),
               (kPi * R + 2 * r) / (2 * kPi * R),
               0.005);

  const auto box = makeBox ({0.0, 0.0, 0.0}, {1.0, 0.5, 0.25});
  EXPECT_NEAR (box->area(), 8.0 * (0.5 + 0.125 + 0.25), 1e-12);
  std::size_t on_x = 0;
  for (const auto& s : box->sampleSurface (100000, 5)) {
    ASSERT_LT (std::abs (box->signedDistance (s)), 1e-12);
    on_x += std::abs (std::abs (s.x()) - 1.0) < 1e-12 ? 1 : 0;
  }
  EXPECT_NEAR (on_x / 100000.0, 0.125 / 0.875, 0.005);
}

TEST (ScanSimulator, ViewsAroundStartOnTheAxesAtTwiceTheDiagonal)
{
  const auto box = makeBox ({1.0, 2.0, 3.0}, {1.0, 0.5, 0.25});
  const double distance = 2.0 * 2.0 * Eigen::Vector3d (1.0, 0.5, 0.25).norm();
  const auto views = viewsAround (*box, 26);
  ASSERT_EQ (views.size(), 26u);
  EXPECT_TRUE (views[0].position.isApprox (Eigen::Vector3d (1.0 + distance, 2.0, 3.0)));
  EXPECT_TRUE (views[5].position.isApprox (Eigen::Vector3d (1.0, 2.0, 3.0 - distance)));
  for (const auto& v : views) {
    EXPECT_NEAR ((v.position - v.target).norm(), distance, 1e-9);
    EXPECT_TRUE (v.target.isApprox (Eigen::Vector3d (1.0, 2.0, 3.0)));
  }
}

TEST (ScanSimulator, MeshTargetSeesWhatTheAnalyticShapeSees)
{
  // The box as 12 triangles, scanned through the mesh ray caster and as the analytic
  // box.
  const Eigen::Vector3d half (1.0, 0.7, 0.4), center (0.1, 0.2, 0.3);
  TriangleSoup mesh;
  for (int i = 0; i < 8; ++i)
    mesh.vertices.emplace_back (
        (center + half.cwiseProduct (
                      Eigen::Vector3d (i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1)))
            .cast<float>());
  const int quads[6][4] = {{0, 1, 3, 2},
                           {4, 6, 7, 5},
                           {0, 4, 5, 1},
                           {2, 3, 7, 6},
                           {0, 2, 6, 4},
                           {1, 5, 7, 3}};
  for (const auto& q : quads) {
    mesh.triangles.push_back (
        {std::uint32_t (q[0]), std::uint32_t (q[1]), std::uint32_t (q[2])});
    mesh.triangles.push_back (
        {std::uint32_t (q[0]), std::uint32_t (q[2]), std::uint32_t (q[3])});
  }
  const MeshRayCaster caster (mesh);
  const auto box = makeBox (center, half);
  const auto views = viewsAround (*box, 10);
  ScanSettings settings;
  settings.rows = settings.cols = 120;
  const auto from_mesh = scan (targetOf (caster), views, settings);
  const auto analytic = scan (*box, views, settings);
  ASSERT_GT (from_mesh.size(), 20000u);
  EXPECT_NEAR (static_cast<double> (from_mesh.size()),
               static_cast<double> (analytic.size()),
               0.001 * analytic.size());
  double worst = 0.0;
  for (const auto& p : from_mesh)
    worst = std::max (worst, std::abs (box->signedDistance (toEigen (p))));
  EXPECT_LT (worst, 1e-6);
}
