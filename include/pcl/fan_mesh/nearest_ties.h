/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The k nearest neighbours the same for every exact search: neighbours at equal
 * distance are ordered by point index, and a k-NN query is widened across a tie at the
 * k-th distance, so that which of the tied points a search happened to return never
 * decides which are kept.
 */

#pragma once

#include <cstddef>

namespace pcl {
namespace fan_mesh {
/** \brief Relative margin of squared distances within which two neighbours count as
 * tied: far above the rounding by which two searches' float distances of one pair of
 * points can differ (a few units in the last place), far below the spacing of distinct
 * distances in a scan. */
constexpr float tie_margin = 1e-5f;

/** \brief Whether \a a comes before \a b among the neighbours of a point: nearer, or
 * as near and of a smaller index. \a Neighbor has \c sqr_distance and \c index. */
template <typename Neighbor>
inline bool
nearerOrLowerIndex (const Neighbor& a, const Neighbor& b)
{
  return (a.sqr_distance < b.sqr_distance ||
          (a.sqr_distance == b.sqr_distance && a.index < b.index));
}

/** \brief Whether a k-NN query must be asked again for more points before its nearest
 * are cut at the one of squared distance \a cut: the search returned all \a wanted
 * points it was asked for (so there may be more beyond) and the farthest of them, at
 * squared distance \a farthest, is tied with the cut. The points the search left out
 * may then be as near as the cut, and which of them it returned was its own choice. */
inline bool
tieAtCut (std::size_t returned, std::size_t wanted, float farthest, float cut)
{
  return (returned >= wanted && farthest <= cut + cut * tie_margin);
}
} // namespace fan_mesh
} // namespace pcl
