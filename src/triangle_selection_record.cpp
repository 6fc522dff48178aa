/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/surface/triangle_selection_record.h>

#include <algorithm>

pcl::TriangleSelectionRecord::TriangleSelectionRecord (std::size_t num_vertices)
: level1_ (num_vertices, none_)
{}

void
pcl::TriangleSelectionRecord::clear()
{
  std::fill (level1_.begin(), level1_.end(), none_);
  level2_.clear();
  level3_.clear();
}

void
pcl::TriangleSelectionRecord::reserve (std::size_t num_vertices,
                                       std::size_t num_triangles)
{
  if (level1_.size() < num_vertices)
    level1_.resize (num_vertices, none_);
  level2_.reserve (num_triangles);
  level3_.reserve (num_triangles);
}

bool
pcl::TriangleSelectionRecord::sortKey (
    index_t a, index_t b, index_t c, index_t& x, index_t& y, index_t& z)
{
  if (a > b)
    std::swap (a, b);
  if (b > c)
    std::swap (b, c);
  if (a > b)
    std::swap (a, b);
  x = a;
  y = b;
  z = c;
  return (a >= 0 && a != b && b != c);
}

std::int32_t
pcl::TriangleSelectionRecord::findOrAddSecond (index_t x, index_t y)
{
  if (static_cast<std::size_t> (x) >= level1_.size())
    level1_.resize (std::max<std::size_t> (x + 1, 2 * level1_.size()), none_);
  std::int32_t* link = &level1_[x];
  for (; *link != none_; link = &level2_[*link].next_second)
    if (level2_[*link].vertex == y)
      return (*link);
  // link may point into level2_, which push_back can move: write it before, never read
  // it after.
  const auto added = static_cast<std::int32_t> (level2_.size());
  *link = added;
  level2_.push_back ({y, none_, none_});
  return (added);
}

void
pcl::TriangleSelectionRecord::appendThird (std::int32_t second, index_t z)
{
  level3_.push_back ({z, level2_[second].first_third});
  level2_[second].first_third = static_cast<std::int32_t> (level3_.size() - 1);
}

bool
pcl::TriangleSelectionRecord::contains (index_t a, index_t b, index_t c) const
{
  index_t x, y, z;
  if (!sortKey (a, b, c, x, y, z) || static_cast<std::size_t> (x) >= level1_.size())
    return (false);
  for (std::int32_t s = level1_[x]; s != none_; s = level2_[s].next_second) {
    if (level2_[s].vertex != y)
      continue;
    for (std::int32_t t = level2_[s].first_third; t != none_; t = level3_[t].next_third)
      if (level3_[t].vertex == z)
        return (true);
  }
  return (false);
}

std::vector<std::array<pcl::index_t, 3>>
pcl::TriangleSelectionRecord::triangles() const
{
  std::vector<std::array<index_t, 3>> result;
  result.reserve (level3_.size());
  for (std::size_t x = 0; x < level1_.size(); ++x)
    for (std::int32_t s = level1_[x]; s != none_; s = level2_[s].next_second)
      for (std::int32_t t = level2_[s].first_third; t != none_;
           t = level3_[t].next_third)
        result.push_back (
            {static_cast<index_t> (x), level2_[s].vertex, level3_[t].vertex});
  return (result);
}
