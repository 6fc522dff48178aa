/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "out_of_core/part_orientation.h"

std::uint32_t
fan_mesh_tools::PartOrientation::add (const PartFigures& figures)
{
  figures_.push_back (figures);
  return (forest_.add());
}

std::pair<std::uint32_t, bool>
fan_mesh_tools::PartOrientation::find (std::uint32_t part)
{
  return (forest_.find (part));
}

bool
fan_mesh_tools::PartOrientation::link (std::uint32_t a, std::uint32_t b, bool against)
{
  const auto [root_a, a_flipped] = forest_.find (a);
  const auto [root_b, b_flipped] = forest_.find (b);
  if (root_a == root_b)
    return ((a_flipped != b_flipped) == against);
  if ((a_flipped != b_flipped) != against)
    forest_.turn (root_a);
  forest_.join (root_a, root_b);
  return (true);
}

std::vector<std::uint8_t>
fan_mesh_tools::PartOrientation::turns()
{
  const std::size_t n = figures_.size();
  std::vector<PartFigures> component (n);
  std::vector<std::pair<std::uint32_t, bool>> roots (n);
  for (std::uint32_t p = 0; p < n; ++p) {
    roots[p] = find (p);
    component[roots[p].first].add (figures_[p], roots[p].second);
  }
  std::vector<std::uint8_t> turn (n, 0);
  for (std::uint32_t p = 0; p < n; ++p) {
    // Whether a part's component is closed is not known here: its vector area tells.
    turn[p] = component[roots[p].first].turns (false) != roots[p].second;
  }
  return (turn);
}
