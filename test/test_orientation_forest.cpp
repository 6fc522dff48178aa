/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl::fan_mesh::manifold::OrientationForest: through random joins and turns, every
 * triangle's component and flip are those of a plain model that relabels and turns
 * whole components; the smaller component goes under the larger; added triangles start
 * alone; more triangles than the forest can count are refused.
 */

#include <pcl/fan_mesh/orientation_forest.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace {

using pcl::fan_mesh::manifold::OrientationForest;

/** Every triangle's component (by label) and flip, turned and relabelled whole. */
struct Model {
  std::vector<std::uint32_t> label;
  std::vector<bool> flipped;

  explicit Model (std::size_t n) : label (n), flipped (n, false)
  {
    for (std::size_t t = 0; t < n; ++t)
      label[t] = static_cast<std::uint32_t> (t);
  }

  void
  turn (std::uint32_t t)
  {
    const std::uint32_t l = label[t];
    for (std::size_t u = 0; u < label.size(); ++u)
      if (label[u] == l)
        flipped[u] = !flipped[u];
  }

  void
  join (std::uint32_t a, std::uint32_t b)
  {
    const std::uint32_t from = label[b], to = label[a];
    for (auto& l : label)
      if (l == from)
        l = to;
  }

  std::size_t
  sizeOf (std::uint32_t t) const
  {
    std::size_t n = 0;
    for (const auto l : label)
      n += l == label[t];
    return (n);
  }
};

void
expectSameAs (OrientationForest& forest, const Model& model)
{
  const std::size_t n = model.label.size();
  std::vector<std::uint32_t> root (n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const auto found = forest.find (t);
    root[t] = found.first;
    ASSERT_EQ (found.second, model.flipped[t]) << "triangle " << t;
  }
  for (std::uint32_t t = 0; t < n; ++t)
    for (std::uint32_t u = t + 1; u < n; ++u)
      ASSERT_EQ (root[t] == root[u], model.label[t] == model.label[u])
          << "triangles " << t << " and " << u;
}

TEST (OrientationForest, RandomJoinsAndTurnsKeepEveryComponentAndFlip)
{
  constexpr std::size_t n = 300;
  std::mt19937 random (7);
  std::uniform_int_distribution<std::uint32_t> any (0, n - 1);
  OrientationForest forest (n);
  Model model (n);
  for (int step = 0; step < 600; ++step) {
    const std::uint32_t a = any (random), b = any (random);
    if (step % 3 == 0) {
      // Turn a's component, from its root.
      forest.turn (forest.find (a).first);
      model.turn (a);
    }
    else if (model.label[a] != model.label[b]) {
      // Join, so that b's component runs as a's needs: turned first when b's flip is
      // not the one wanted (a's, for this test's joins).
      const auto [root_a, flip_a] = forest.find (a);
      const auto [root_b, flip_b] = forest.find (b);
      if (flip_a != flip_b) {
        forest.turn (root_b);
        model.turn (b);
      }
      forest.join (root_a, root_b);
      model.join (a, b);
    }
    if (step % 50 == 0)
      expectSameAs (forest, model);
  }
  expectSameAs (forest, model);
}

TEST (OrientationForest, TheSmallerComponentGoesUnderTheLarger)
{
  OrientationForest forest (6);
  forest.join (0, 1); // {0, 1} under 0 (equal sizes: the first stays root)
  EXPECT_EQ (forest.find (1).first, 0u);
  forest.join (2, 3);
  forest.join (2, 4); // {2, 3, 4} under 2
  // {0, 1} is smaller than {2, 3, 4}: it goes under 2, whichever is named first.
  forest.join (0, 2);
  for (std::uint32_t t = 0; t < 5; ++t)
    EXPECT_EQ (forest.find (t).first, 2u) << "triangle " << t;
  EXPECT_EQ (forest.find (5).first, 5u);
}

TEST (OrientationForest, AddedTrianglesStartAloneAndUnflipped)
{
  OrientationForest forest (2);
  forest.setFlip (0, true);
  forest.join (0, 1);
  const std::uint32_t added = forest.add();
  EXPECT_EQ (added, 2u);
  EXPECT_EQ (forest.size(), 3u);
  EXPECT_EQ (forest.find (added).first, added);
  EXPECT_FALSE (forest.flipped (added));
  EXPECT_TRUE (forest.flipped (0));
  EXPECT_FALSE (forest.flipped (1)); // joined under 0, it keeps its own flip
}

TEST (OrientationForest, MoreTrianglesThanItCountsAreRefused)
{
  EXPECT_THROW (OrientationForest (std::size_t (1) << 31), std::length_error);
  EXPECT_NO_THROW (OrientationForest (0));
}

} // namespace
