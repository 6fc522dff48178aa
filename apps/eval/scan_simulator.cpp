/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/scan_simulator.h"

#include "eval/ray_box.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace fan_mesh_tools {
namespace {

constexpr double kPi = 3.14159265358979323846;

double
uniform01 (std::mt19937& rng)
{
  return std::uniform_real_distribution<double> (0.0, 1.0) (rng);
}

class Sphere : public Shape {
public:
  Sphere (const Eigen::Vector3d& center, double radius)
  : center_ (center), radius_ (radius)
  {}

  double
  signedDistance (const Eigen::Vector3d& p) const override
  {
    return (p - center_).norm() - radius_;
  }

  double
  area () const override
  {
    return 4.0 * kPi * radius_ * radius_;
  }

  Eigen::AlignedBox3d
  bounds () const override
  {
    const Eigen::Vector3d r = Eigen::Vector3d::Constant (radius_);
    return {center_ - r, center_ + r};
  }

  std::vector<Eigen::Vector3d>
  sampleSurface (std::size_t n, std::uint32_t seed) const override
  {
    std::mt19937 rng (seed);
    std::normal_distribution<double> normal;
    std::vector<Eigen::Vector3d> out;
    out.reserve (n);
    while (out.size() < n) {
      const Eigen::Vector3d g (normal (rng), normal (rng), normal (rng));
      const double len = g.norm();
      if (len > 1e-12)
        out.emplace_back (center_ + g * (radius_ / len));
    }
    return out;
  }

private:
  Eigen::Vector3d center_;
  double radius_;
};

class Torus : public Shape {
public:
  Torus (const Eigen::Vector3d& center, double major, double minor)
  : center_ (center), major_ (major), minor_ (minor)
  {}

  double
  signedDistance (const Eigen::Vector3d& p) const override
  {
    const Eigen::Vector3d d = p - center_;
    const double ring = std::sqrt (d.x() * d.x() + d.y() * d.y()) - major_;
    return std::sqrt (ring * ring + d.z() * d.z()) - minor_;
  }

  double
  area () const override
  {
    return 4.0 * kPi * kPi * major_ * minor_;
  }

  Eigen::AlignedBox3d
  bounds () const override
  {
    const Eigen::Vector3d r (major_ + minor_, major_ + minor_, minor_);
    return {center_ - r, center_ + r};
  }

  // Area element (R + r cos(phi)) r dtheta dphi: theta uniform, phi by rejection.
  std::vector<Eigen::Vector3d>
  sampleSurface (std::size_t n, std::uint32_t seed) const override
  {
    std::mt19937 rng (seed);
    std::vector<Eigen::Vector3d> out;
    out.reserve (n);
    while (out.size() < n) {
      const double theta = 2.0 * kPi * uniform01 (rng);
      const double phi = 2.0 * kPi * uniform01 (rng);
      const double ring = major_ + minor_ * std::cos (phi);
      if (uniform01 (rng) * (major_ + minor_) > ring)
        continue;
      out.emplace_back (center_ + Eigen::Vector3d (ring * std::cos (theta),
                                                   ring * std::sin (theta),
                                                   minor_ * std::sin (phi)));
    }
    return out;
  }

private:
  Eigen::Vector3d center_;
  double major_, minor_;
};

class Box : public Shape {
public:
  Box (const Eigen::Vector3d& center, const Eigen::Vector3d& half)
  : center_ (center), half_ (half)
  {}

  double
  signedDistance (const Eigen::Vector3d& p) const override
  {
    const Eigen::Vector3d q = (p - center_).cwiseAbs() - half_;
    return q.cwiseMax (0.0).norm() + std::min (q.maxCoeff(), 0.0);
  }

  double
  area () const override
  {
    const Eigen::Vector3d& h = half_;
    return 8.0 * (h.x() * h.y() + h.y() * h.z() + h.x() * h.z());
  }

  Eigen::AlignedBox3d
  bounds () const override
  {
    return {center_ - half_, center_ + half_};
  }

  // A face pair (normal axis) is chosen by area, then a side and a uniform point on
  // that face.
  std::vector<Eigen::Vector3d>
  sampleSurface (std::size_t n, std::uint32_t seed) const override
  {
    const Eigen::Vector3d& h = half_;
    const double pair[3] = {h.y() * h.z(), h.x() * h.z(), h.x() * h.y()};
    std::mt19937 rng (seed);
    std::vector<Eigen::Vector3d> out;
    out.reserve (n);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = uniform01 (rng) * (pair[0] + pair[1] + pair[2]);
      const int axis = u < pair[0] ? 0 : (u < pair[0] + pair[1] ? 1 : 2);
      Eigen::Vector3d local;
      for (int a = 0; a < 3; ++a)
        local[a] = (2.0 * uniform01 (rng) - 1.0) * h[a];
      local[axis] = uniform01 (rng) < 0.5 ? -h[axis] : h[axis];
      out.emplace_back (center_ + local);
    }
    return out;
  }

private:
  Eigen::Vector3d center_, half_;
};

/** Orthonormal camera frame: forward, right, up. */
struct Frame {
  Eigen::Vector3d forward, right, up;
};

Frame
makeFrame (const ScanView& view)
{
  Frame f;
  f.forward = (view.target - view.position).normalized();
  const Eigen::Vector3d helper = std::abs (f.forward.z()) < 0.9
                                     ? Eigen::Vector3d::UnitZ()
                                     : Eigen::Vector3d::UnitX();
  f.right = f.forward.cross (helper).normalized();
  f.up = f.right.cross (f.forward);
  return f;
}

/** Ray-tracing tolerances, in absolute units of the shape. */
struct TraceParams {
  double tolerance; ///< |signed distance| accepted as a hit
  double min_step;  ///< smallest marching step near the surface
  int max_steps;
};

/** Refines a bracket [lo, hi] (outside at lo, inside at hi) by the Illinois method. */
double
refineRoot (const Shape& shape,
            const Eigen::Vector3d& o,
            const Eigen::Vector3d& d,
            double lo,
            double f_lo,
            double hi,
            double f_hi,
            double tolerance)
{
  int side = 0;
  for (int i = 0; i < 100 && hi - lo > tolerance; ++i) {
    double t = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(t > lo && t < hi))
      t = 0.5 * (lo + hi);
    const double f = shape.signedDistance (o + t * d);
    if (std::abs (f) <= tolerance)
      return t;
    if (f > 0.0) {
      lo = t, f_lo = f;
      if (side == -1)
        f_hi *= 0.5;
      side = -1;
    }
    else {
      hi = t, f_hi = f;
      if (side == 1)
        f_lo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

/** First hit of the ray o + t d (|d| = 1) with the surface; false when it misses. */
bool
traceRay (const Shape& shape,
          const Eigen::AlignedBox3d& box,
          const TraceParams& params,
          const Eigen::Vector3d& o,
          const Eigen::Vector3d& d,
          double& t_hit)
{
  double t, t_end;
  if (!clipToBox (box, o, d, t, t_end))
    return false;
  double t_prev = t, f_prev = std::numeric_limits<double>::infinity();
  for (int i = 0; i < params.max_steps && t <= t_end; ++i) {
    const double f = shape.signedDistance (o + t * d);
    if (std::abs (f) <= params.tolerance) {
      t_hit = t;
      return true;
    }
    if (f < 0.0) { // crossed by a minimum step
      t_hit = refineRoot (shape, o, d, t_prev, f_prev, t, f, params.tolerance);
      return true;
    }
    t_prev = t, f_prev = f;
    t += std::max (f, params.min_step);
  }
  return false;
}

/** splitmix64 step. */
std::uint64_t
mix (std::uint64_t z)
{
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/** Standard normal deviate of one ray (Box-Muller on hashes of seed, view, row,
 * column), so the noise of a ray does not depend on the other rays or on the thread
 * count. */
double
rayGaussian (std::uint32_t seed, std::size_t view, int row, int col)
{
  const std::uint64_t h =
      mix (mix (mix (mix (seed) + view) + static_cast<std::uint64_t> (row)) +
           static_cast<std::uint64_t> (col));
  const double u1 = (static_cast<double> (h >> 11) + 1.0) * 0x1.0p-53; // (0, 1]
  const double u2 = static_cast<double> (mix (h) >> 11) * 0x1.0p-53;   // [0, 1)
  return std::sqrt (-2.0 * std::log (u1)) * std::cos (2.0 * kPi * u2);
}

/** Cosines and sines of a regular angular grid of n steps over the full field of view.
 */
struct AngleTable {
  std::vector<double> cos, sin;

  AngleTable (int n, double fov_rad)
  {
    for (int i = 0; i < n; ++i) {
      const double angle = fov_rad * ((i + 0.5) / n - 0.5);
      cos.push_back (std::cos (angle));
      sin.push_back (std::sin (angle));
    }
  }
};

void
scanRow (const ScanTarget& target,
         const ScanView& view,
         std::size_t view_index,
         int row,
         const ScanSettings& settings,
         const AngleTable& elevations,
         const AngleTable& azimuths,
         std::vector<pcl::PointXYZ>& out)
{
  const Frame f = makeFrame (view);
  const Eigen::Vector3d vertical = elevations.sin[row] * f.up;
  const double ce = elevations.cos[row];
  for (int col = 0; col < settings.cols; ++col) {
    const Eigen::Vector3d d =
        (ce * (azimuths.cos[col] * f.forward + azimuths.sin[col] * f.right) + vertical)
            .normalized();
    Eigen::Vector3d p;
    if (measureRay (target,
                    view.position,
                    d,
                    settings.range_noise_sigma,
                    {settings.seed, view_index, row, col},
                    p))
      out.emplace_back (static_cast<float> (p.x()),
                        static_cast<float> (p.y()),
                        static_cast<float> (p.z()));
  }
}

} // namespace

Shape::ConstPtr
makeSphere (const Eigen::Vector3d& center, double radius)
{
  return std::make_shared<const Sphere> (center, radius);
}

Shape::ConstPtr
makeTorus (const Eigen::Vector3d& center, double major_radius, double minor_radius)
{
  return std::make_shared<const Torus> (center, major_radius, minor_radius);
}

Shape::ConstPtr
makeBox (const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents)
{
  return std::make_shared<const Box> (center, half_extents);
}

std::vector<ScanView>
viewsAround (const Shape& shape, int count, double distance_factor)
{
  return viewsAround (shape.bounds(), count, distance_factor);
}

std::vector<ScanView>
viewsAround (const Eigen::AlignedBox3d& box, int count, double distance_factor)
{
  const Eigen::Vector3d center = box.center();
  const double distance = distance_factor * box.diagonal().norm();
  std::vector<ScanView> views;
  for (int i = 0; i < std::min (count, 6); ++i) {
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();
    dir[i / 2] = (i % 2 == 0) ? 1.0 : -1.0;
    views.push_back ({center + distance * dir, center});
  }
  const int extra = count - 6;
  const double golden = kPi * (3.0 - std::sqrt (5.0));
  for (int i = 0; i < extra; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / extra;
    const double r = std::sqrt (std::max (0.0, 1.0 - z * z));
    const double a = golden * i;
    const Eigen::Vector3d dir (r * std::cos (a), r * std::sin (a), z);
    views.push_back ({center + distance * dir, center});
  }
  return views;
}

ScanTarget::ScanTarget (const Shape& shape) : ScanTarget (targetOf (shape)) {}

ScanTarget
targetOf (const Shape& shape)
{
  const Eigen::AlignedBox3d tight = shape.bounds();
  const double diag = tight.diagonal().norm();
  const TraceParams params{1e-9 * diag, 1e-4 * diag, 4096};
  const Eigen::AlignedBox3d box (tight.min().array() - 1e-3 * diag,
                                 tight.max().array() + 1e-3 * diag);
  return {tight,
          [&shape, box, params] (
              const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t) {
            return traceRay (shape, box, params, o, d, t);
          }};
}

bool
measureRay (const ScanTarget& target,
            const Eigen::Vector3d& origin,
            const Eigen::Vector3d& direction,
            double range_noise_sigma,
            const RayKey& key,
            Eigen::Vector3d& point)
{
  double t;
  if (!target.first_hit (origin, direction, t))
    return false;
  if (range_noise_sigma > 0.0)
    t += range_noise_sigma * rayGaussian (key.seed, key.view, key.row, key.col);
  point = origin + t * direction;
  return true;
}

pcl::PointCloud<pcl::PointXYZ>
scan (const ScanTarget& target,
      const std::vector<ScanView>& views,
      const ScanSettings& settings,
      std::vector<std::uint32_t>* view_of)
{
  if (settings.rows <= 0 || settings.cols <= 0)
    throw std::invalid_argument ("scan: rows and cols must be positive");
  const long long lines = static_cast<long long> (views.size()) * settings.rows;
  const double fov = settings.field_of_view_deg * kPi / 180.0;
  const AngleTable elevations (settings.rows, fov), azimuths (settings.cols, fov);
  std::vector<std::vector<pcl::PointXYZ>> per_line (static_cast<std::size_t> (lines));
#pragma omp parallel for schedule(dynamic, 4)
  for (long long line = 0; line < lines; ++line) {
    const std::size_t v = static_cast<std::size_t> (line / settings.rows);
    scanRow (target,
             views[v],
             v,
             static_cast<int> (line % settings.rows),
             settings,
             elevations,
             azimuths,
             per_line[static_cast<std::size_t> (line)]);
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::size_t total = 0;
  for (const auto& l : per_line)
    total += l.size();
  cloud.reserve (total);
  if (view_of)
    view_of->clear();
  for (std::size_t line = 0; line < per_line.size(); ++line) {
    cloud.insert (cloud.end(), per_line[line].begin(), per_line[line].end());
    if (view_of)
      view_of->insert (view_of->end(),
                       per_line[line].size(),
                       static_cast<std::uint32_t> (line / settings.rows));
  }
  cloud.width = static_cast<std::uint32_t> (cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  return cloud;
}

pcl::PointCloud<pcl::PointXYZ>
scanToSize (const ScanTarget& target,
            const std::vector<ScanView>& views,
            std::size_t target_points,
            double range_noise_sigma,
            std::uint32_t seed,
            std::vector<std::uint32_t>* view_of)
{
  ScanSettings settings;
  settings.rows = settings.cols = 128;
  settings.seed = seed;
  const double pilot_rays = 128.0 * 128.0 * static_cast<double> (views.size());
  const double hit_fraction =
      scan (target, views, settings).size() / std::max (pilot_rays, 1.0);
  if (hit_fraction <= 0.0 || target_points == 0)
    return {};
  const double per_view =
      static_cast<double> (target_points) / (hit_fraction * views.size());
  settings.rows = settings.cols =
      std::max (1, static_cast<int> (std::lround (std::sqrt (per_view))));
  settings.range_noise_sigma = range_noise_sigma;
  pcl::PointCloud<pcl::PointXYZ> cloud = scan (target, views, settings, view_of);
  const double ratio =
      static_cast<double> (target_points) / std::max<std::size_t> (cloud.size(), 1);
  if (std::abs (ratio - 1.0) >
      0.03) { // pilot estimate too coarse (tiny targets): one correction
    const double n = settings.rows * std::sqrt (ratio);
    settings.rows = settings.cols = std::max (1, static_cast<int> (std::lround (n)));
    cloud = scan (target, views, settings, view_of);
  }
  return cloud;
}

} // namespace fan_mesh_tools
