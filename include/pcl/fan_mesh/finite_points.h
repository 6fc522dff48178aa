/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * What the project's searches (SortedAxis, UniformGrid) build from, the finite points
 * of the input, and the start of their queries. Their contract is pcl::search::KdTree's
 * in PCL 1.13: k-NN results sorted by ascending squared distance, indices into the
 * input cloud, non-finite points never returned, k clamped to the number of finite
 * points, radius results sorted when getSortedResults () is true, points strictly
 * closer than the radius, max_nn > 0 keeps the max_nn closest. Bad arguments (k <= 0,
 * radius <= 0) give 0 neighbours (as pcl::search::BruteForce); a non-finite query point
 * or a search without a usable input gives 0 neighbours and a PCL_ERROR. All searches
 * are const and thread-safe.
 */

#pragma once

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <algorithm>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace pcl {
namespace search {
namespace detail {
/** \brief A finite input point (its own float coordinates) and its cloud index. */
struct SearchPoint {
  float xyz[3];
  index_t index;
};

/** \brief Search points on huge pages (fan_mesh::LargeVector): a buffer of a few
 * hundred KiB of them, as a cloud of some ten thousand points fills, is then one
 * mapping rather than a page fault per 4 KiB. */
using SearchPoints = pcl::fan_mesh::LargeVector<SearchPoint>;

/** \brief The finite points of \a cloud (or of cloud[indices], indices out of range
 * skipped), in the order of the cloud or of the indices: one index space, the cloud's.
 */
template <typename PointT>
SearchPoints
finitePoints (const pcl::PointCloud<PointT>& cloud, const pcl::IndicesConstPtr& indices)
{
  SearchPoints points;
  points.reserve (indices ? indices->size() : cloud.size());
  const auto add = [&] (index_t i) {
    if (i >= 0 && static_cast<std::size_t> (i) < cloud.size() &&
        pcl::isFinite (cloud[i]))
      points.push_back ({{cloud[i].x, cloud[i].y, cloud[i].z}, i});
  };
  if (indices)
    std::for_each (indices->cbegin(), indices->cend(), add);
  else
    for (index_t i = 0; i < static_cast<index_t> (cloud.size()); ++i)
      add (i);
  return (points);
}

/** \brief The finite points a search called \a name builds from: those of \a cloud, or
 * of cloud[indices]; none, with a PCL_ERROR, when \a cloud is null or has no finite
 * point. */
template <typename PointT>
SearchPoints
pointsToSearch (const std::string& name,
                const typename pcl::PointCloud<PointT>::ConstPtr& cloud,
                const pcl::IndicesConstPtr& indices)
{
  if (!cloud) {
    PCL_ERROR ("[pcl::search::%s::setInputCloud] Invalid (null) input cloud!\n",
               name.c_str());
    return (SearchPoints());
  }
  // One index space for the search: cloud indices of the finite points.
  SearchPoints points = finitePoints (*cloud, indices);
  if (points.empty())
    PCL_ERROR ("[pcl::search::%s::setInputCloud] Cannot search an input cloud without "
               "finite points!\n",
               name.c_str());
  return (points);
}

/** \brief Whether the search \a name, holding \a size finite points, can answer a query
 * at \a point in \a method: false with a PCL_ERROR when it holds none or the point is
 * not finite. */
template <typename PointT>
bool
usableQuery (const std::string& name,
             std::size_t size,
             const PointT& point,
             const char* method)
{
  if (size == 0) {
    PCL_ERROR ("[pcl::search::%s::%s] No input cloud with finite points was given!\n",
               name.c_str(),
               method);
    return (false);
  }
  if (!pcl::isFinite (point)) {
    PCL_ERROR ("[pcl::search::%s::%s] Invalid (NaN, Inf) query point!\n",
               name.c_str(),
               method);
    return (false);
  }
  return (true);
}

/** \brief The start of a k-NN query of the search \a name holding \a size finite
 * points: the outputs cleared, and the k to search for (k clamped to \a size), or 0
 * when the query has no answer (k < 1, or usableQuery fails). */
template <typename PointT>
int
startKnnQuery (const std::string& name,
               std::size_t size,
               const PointT& point,
               int k,
               Indices& k_indices,
               std::vector<float>& k_sqr_distances)
{
  k_indices.clear();
  k_sqr_distances.clear();
  if (k < 1 || !usableQuery (name, size, point, "nearestKSearch"))
    return (0);
  return (
      static_cast<int> (std::min<std::size_t> (static_cast<std::size_t> (k), size)));
}

/** \brief The start of a radius query of the search \a name holding \a size finite
 * points: the outputs cleared; false when the query has no answer (radius not above 0,
 * or usableQuery fails). */
template <typename PointT>
bool
startRadiusQuery (const std::string& name,
                  std::size_t size,
                  const PointT& point,
                  double radius,
                  Indices& k_indices,
                  std::vector<float>& k_sqr_distances)
{
  k_indices.clear();
  k_sqr_distances.clear();
  return (radius > 0.0 && usableQuery (name, size, point, "radiusSearch"));
}

/** \brief Radius results in ascending (squared distance, cloud index) order. */
inline void
sortByDistance (Indices& k_indices, std::vector<float>& k_sqr_distances)
{
  std::vector<std::pair<float, index_t>> order (k_indices.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = {k_sqr_distances[i], k_indices[i]};
  std::sort (order.begin(), order.end());
  for (std::size_t i = 0; i < order.size(); ++i)
    std::tie (k_sqr_distances[i], k_indices[i]) = order[i];
}
} // namespace detail
} // namespace search
} // namespace pcl
