/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The triangle screen: local spacings from the fans' edges, the spike and veil rules.
 */

#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/surface/fan_mesh/triangle_screen.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

float
pcl::fan_mesh::medianEdgeLength (std::vector<float>& squared)
{
  // The median of the squared lengths, which order as the lengths do: the one of rank
  // n / 2 in (length, position) order. A point has a few dozen; counting each one's
  // rank, without branches, costs less than a selection's mispredicted branches.
  const std::size_t n = squared.size(), middle = n / 2;
  constexpr std::size_t counted = 64;
  if (n <= counted)
    for (std::size_t i = 0; i < n; ++i) {
      const float x = squared[i];
      std::size_t rank = 0;
      for (std::size_t j = 0; j < n; ++j)
        rank += squared[j] < x;
      for (std::size_t j = 0; j < i; ++j)
        rank += squared[j] == x;
      if (rank == middle)
        return (std::sqrt (x));
    }
  // Many lengths, or ones that do not order (not finite).
  std::nth_element (squared.begin(), squared.begin() + middle, squared.end());
  return (std::sqrt (squared[middle]));
}

pcl::fan_mesh::TriangleScreen::TriangleScreen (const ScreenParameters& parameters,
                                               const PointPositions& positions,
                                               std::vector<float> spacing)
: parameters_ (parameters)
, positions_ (positions)
, spacing_ (std::move (spacing))
, min_view_cosine_ (std::cos (parameters.max_view_angle))
{}

pcl::fan_mesh::TriangleScreen::TriangleScreen (const ScreenParameters& parameters,
                                               const PointPositions& positions,
                                               const TriangleList& triangles)
: parameters_ (parameters)
, positions_ (positions)
, spacing_ (positions.size(), 0.0f)
, min_view_cosine_ (std::cos (parameters.max_view_angle))
{
  if (passesAll())
    return;
  // Each point's triangles (a counting sort), then, per point, the median of the edges
  // its corners have: two a corner.
  const std::size_t n = positions.size();
  LargeVector<std::uint32_t> first (n + 1, 0);
  for (const auto& t : triangles)
    for (const index_t v : t)
      ++first[static_cast<std::size_t> (v) + 1];
  for (std::size_t i = 0; i < n; ++i)
    first[i + 1] += first[i];
  LargeVector<std::uint32_t> around (first[n]);
  {
    LargeVector<std::uint32_t> next (first.begin(), first.end() - 1);
    for (std::size_t t = 0; t < triangles.size(); ++t)
      for (const index_t v : triangles[t])
        around[next[static_cast<std::size_t> (v)]++] = static_cast<std::uint32_t> (t);
  }
  spacing_ = medianEdgeLengths (
      positions,
      [&] (index_t v, const auto& add) {
        for (std::uint32_t s = first[v]; s < first[v + 1]; ++s)
          for (const index_t u : triangles[around[s]])
            if (u != v)
              add (u);
      },
      threadCount (parameters.threads));
}

std::array<float, 2>
pcl::fan_mesh::TriangleScreen::spacingAndLongestEdge (
    const std::array<index_t, 3>& t) const
{
  const Eigen::Vector3f a = positions_[t[0]], b = positions_[t[1]],
                        c = positions_[t[2]];
  const float longest = std::sqrt (
      std::max ({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()}));
  const float smallest = std::min ({spacing (t[0]), spacing (t[1]), spacing (t[2])});
  return {smallest, longest};
}

bool
pcl::fan_mesh::TriangleScreen::isSpike (const std::array<index_t, 3>& t) const
{
  if (!(parameters_.max_edge_ratio > 0.0f))
    return (false);
  const std::array<float, 2> s = spacingAndLongestEdge (t);
  return (s[1] > parameters_.max_edge_ratio * s[0]);
}

bool
pcl::fan_mesh::TriangleScreen::isVeil (const std::array<index_t, 3>& t) const
{
  if (!veilRuleOn())
    return (false);
  const std::array<float, 2> s = spacingAndLongestEdge (t);
  if (!(s[1] > parameters_.veil_edge_ratio * s[0]))
    return (false);
  const Eigen::Vector3f a = positions_[t[0]], b = positions_[t[1]],
                        c = positions_[t[2]];
  const Eigen::Vector3f normal = (b - a).cross (c - a);
  const Eigen::Vector3f ray = (a + b + c) / 3.0f - parameters_.sensor_origin;
  // Seen at more than the angle: |cos| of normal and ray below the angle's cosine.
  return (std::abs (normal.dot (ray)) < min_view_cosine_ * normal.norm() * ray.norm());
}

pcl::fan_mesh::TriangleScreen::Refusal
pcl::fan_mesh::TriangleScreen::refusal (const std::array<index_t, 3>& t) const
{
  return (isSpike (t) ? Refusal::spike : isVeil (t) ? Refusal::veil : Refusal::none);
}

std::array<std::size_t, 2>
pcl::fan_mesh::TriangleScreen::removeRefused (TriangleList& triangles) const
{
  if (passesAll())
    return {0, 0};
  // Which are refused, in parallel; then the admitted ones move up, in order.
  std::vector<std::uint8_t> refused (triangles.size(), 0);
  const std::array<std::size_t, 2> counts = findRefused (
      0,
      triangles.size(),
      [&] (std::size_t i) -> const std::array<index_t, 3>& { return (triangles[i]); },
      [&] (std::size_t i, Refusal) { refused[i] = 1; });
  std::size_t kept = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i)
    if (!refused[i])
      triangles[kept++] = triangles[i];
  triangles.resize (kept);
  return (counts);
}
