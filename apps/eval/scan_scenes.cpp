/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/scan_scenes.h"

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>

namespace fan_mesh_tools {
namespace {

class Union : public Shape {
public:
  explicit Union (const std::vector<Shape::ConstPtr>& parts) : parts_ (parts) {}

  double
  signedDistance (const Eigen::Vector3d& p) const override
  {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& part : parts_)
      d = std::min (d, part->signedDistance (p));
    return d;
  }

  double
  area () const override
  {
    double sum = 0.0;
    for (const auto& part : parts_)
      sum += part->area();
    return sum;
  }

  Eigen::AlignedBox3d
  bounds () const override
  {
    Eigen::AlignedBox3d box;
    for (const auto& part : parts_)
      box.extend (part->bounds());
    return box;
  }

  // Rounds of: as many samples as are missing, shared among the parts by area; a
  // sample inside another part (deeper than 1e-12 of the bounds) is dropped.
  std::vector<Eigen::Vector3d>
  sampleSurface (std::size_t n, std::uint32_t seed) const override
  {
    std::vector<double> areas;
    for (const auto& part : parts_)
      areas.push_back (part->area());
    std::mt19937 rng (seed);
    std::discrete_distribution<std::size_t> pick (areas.begin(), areas.end());
    const double depth = 1e-12 * bounds().diagonal().norm();
    std::vector<Eigen::Vector3d> out;
    out.reserve (n);
    for (int round = 0; round < 64 && out.size() < n; ++round) {
      std::vector<std::size_t> count (parts_.size(), 0);
      for (std::size_t i = out.size(); i < n; ++i)
        ++count[pick (rng)];
      for (std::size_t k = 0; k < parts_.size(); ++k)
        for (const auto& s : parts_[k]->sampleSurface (count[k], rng()))
          if (!insideAnotherPart (s, k, depth))
            out.push_back (s);
    }
    if (out.size() < n)
      throw std::runtime_error ("Union::sampleSurface: the parts hide their surfaces");
    return out;
  }

private:
  bool
  insideAnotherPart (const Eigen::Vector3d& p, std::size_t part, double depth) const
  {
    for (std::size_t k = 0; k < parts_.size(); ++k)
      if (k != part && parts_[k]->signedDistance (p) < -depth)
        return true;
    return false;
  }

  std::vector<Shape::ConstPtr> parts_;
};

} // namespace

Shape::ConstPtr
makeUnion (const std::vector<Shape::ConstPtr>& parts)
{
  if (parts.empty())
    throw std::invalid_argument ("makeUnion: needs at least one part");
  for (const auto& part : parts)
    if (!part)
      throw std::invalid_argument ("makeUnion: a part is null");
  return std::make_shared<const Union> (parts);
}

Shape::ConstPtr
makeBoxBeforeWall ()
{
  return makeUnion ({makeBox ({0.0, 0.0, 1.2}, {0.2, 0.2, 0.2}),
                     makeBox ({0.0, 0.0, 2.01}, {1.5, 1.5, 0.01})});
}

RangeCamera
boxBeforeWallCamera (int width, int height)
{
  RangeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.horizontal_fov_deg = 90.0;
  return camera;
}

} // namespace fan_mesh_tools
