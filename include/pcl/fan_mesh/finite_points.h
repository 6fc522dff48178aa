/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * What the project's searches (SortedAxis, UniformGrid) build from, the finite points
 * of the input, and their common part, FinitePointSearch. Their contract is
 * pcl::search::KdTree's in PCL 1.13: k-NN results sorted by ascending squared distance,
 * indices into the input cloud, non-finite points never returned, k clamped to the
 * number of finite points, radius results sorted when getSortedResults () is true,
 * points strictly closer than the radius, max_nn > 0 keeps the max_nn closest. Bad
 * arguments (k <= 0, radius <= 0) give 0 neighbours (as pcl::search::BruteForce); a
 * non-finite query point or a search without a usable input gives 0 neighbours and a
 * PCL_ERROR. All searches are const and thread-safe.
 */

#pragma once

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/search/search.h>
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

/** \brief What the project's searches (SortedAxis, UniformGrid) share: a
 * pcl::search::Search over the finite points of its input, with the contract above. It
 * collects the finite points (pointsToSearch), starts every query (the outputs cleared,
 * bad arguments and unusable queries answered with 0 neighbours) and sorts radius
 * results; the rest it leaves to the engine of \a Derived, called statically (CRTP: a
 * query costs no virtual call but pcl::search::Search's own). Derived provides these
 * members (private ones with this class a friend); query is the query point's x, y and
 * z, sqr_radius is float (radius * radius):
 *
 * size (): the number of finite points held. clearPoints (): drop them.
 * buildFrom (points): hold \a points (finite, not empty; it may reorder them).
 *
 * nearestFinite (query, k, k_indices, k_sqr_distances): the k (1 ≤ k ≤ size ())
 * nearest points, ascending. \return their number
 *
 * nearestWithin (query, radius, sqr_radius, max_nn, k_indices, k_sqr_distances): the
 * max_nn (1 ≤ max_nn < size ()) nearest points strictly closer than radius, ascending.
 * \return their number
 *
 * collectWithin (query, radius, sqr_radius, k_indices, k_sqr_distances): every point
 * strictly closer than radius, appended in any order.
 */
template <typename PointT, typename Derived>
class FinitePointSearch : public pcl::search::Search<PointT> {
public:
  using PointCloud = typename pcl::search::Search<PointT>::PointCloud;
  using PointCloudConstPtr = typename pcl::search::Search<PointT>::PointCloudConstPtr;
  using IndicesConstPtr = pcl::IndicesConstPtr;

  using pcl::search::Search<PointT>::getName;
  using pcl::search::Search<PointT>::getSortedResults;
  using pcl::search::Search<PointT>::nearestKSearch;
  using pcl::search::Search<PointT>::radiusSearch;

  /** \brief Build the search over the finite points of cloud (or of cloud[indices] when
   * indices are given); without any, an empty search and a PCL_ERROR. */
  void
  setInputCloud (const PointCloudConstPtr& cloud,
                 const IndicesConstPtr& indices = IndicesConstPtr()) override
  {
    input_ = cloud;
    indices_ = indices;
    derived().clearPoints();
    SearchPoints points = pointsToSearch<PointT> (getName(), cloud, indices);
    if (!points.empty())
      derived().buildFrom (points);
  }

  /** \brief The k nearest finite points of point, sorted by ascending squared distance.
   * \return the number of neighbours found (min (k, size ())), 0 on bad input */
  int
  nearestKSearch (const PointT& point,
                  int k,
                  Indices& k_indices,
                  std::vector<float>& k_sqr_distances) const override
  {
    k_indices.clear();
    k_sqr_distances.clear();
    if (k < 1 || !usableQuery (point, "nearestKSearch"))
      return (0);
    const float query[3] = {point.x, point.y, point.z};
    return (
        derived().nearestFinite (query,
                                 static_cast<int> (std::min<std::size_t> (
                                     static_cast<std::size_t> (k), derived().size())),
                                 k_indices,
                                 k_sqr_distances));
  }

  /** \brief All finite points strictly closer than radius to point (the max_nn closest
   * of them when max_nn > 0). Sorted by ascending distance when getSortedResults ().
   * \return the number of neighbours found, 0 on bad input */
  int
  radiusSearch (const PointT& point,
                double radius,
                Indices& k_indices,
                std::vector<float>& k_sqr_distances,
                unsigned int max_nn = 0) const override
  {
    k_indices.clear();
    k_sqr_distances.clear();
    if (!(radius > 0.0) || !usableQuery (point, "radiusSearch"))
      return (0);
    const float query[3] = {point.x, point.y, point.z};
    const float sqr_radius = static_cast<float> (radius * radius);
    if (max_nn > 0 && max_nn < derived().size()) // the max_nn closest (as FLANN)
      return (derived().nearestWithin (query,
                                       radius,
                                       sqr_radius,
                                       static_cast<int> (max_nn),
                                       k_indices,
                                       k_sqr_distances));
    derived().collectWithin (query, radius, sqr_radius, k_indices, k_sqr_distances);
    if (sorted_results_)
      sortByDistance (k_indices, k_sqr_distances);
    return (static_cast<int> (k_indices.size()));
  }

protected:
  /** \param[in] name the search's name (getName ())
   * \param[in] sorted whether radiusSearch sorts its results (k-NN results always are)
   */
  FinitePointSearch (const std::string& name, bool sorted)
  : pcl::search::Search<PointT> (name, sorted)
  {}

  using pcl::search::Search<PointT>::input_;
  using pcl::search::Search<PointT>::indices_;
  using pcl::search::Search<PointT>::sorted_results_;

private:
  inline const Derived&
  derived () const
  {
    return (static_cast<const Derived&> (*this));
  }

  inline Derived&
  derived ()
  {
    return (static_cast<Derived&> (*this));
  }

  /** \brief Whether a query at \a point in \a method has an answer: false with a
   * PCL_ERROR when the search holds no point or the point is not finite. */
  bool
  usableQuery (const PointT& point, const char* method) const
  {
    if (derived().size() == 0) {
      PCL_ERROR ("[pcl::search::%s::%s] No input cloud with finite points was given!\n",
                 getName().c_str(),
                 method);
      return (false);
    }
    if (!pcl::isFinite (point)) {
      PCL_ERROR ("[pcl::search::%s::%s] Invalid (NaN, Inf) query point!\n",
                 getName().c_str(),
                 method);
      return (false);
    }
    return (true);
  }
};
} // namespace detail
} // namespace search
} // namespace pcl
