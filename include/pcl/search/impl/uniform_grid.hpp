/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Exact k-NN and radius search for dense scans through a uniform grid of the points.
 */

#pragma once

#include <pcl/common/point_tests.h> // pcl::isFinite
#include <pcl/console/print.h>
#include <pcl/search/uniform_grid.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
pcl::search::UniformGrid<PointT>::UniformGrid (bool sorted)
: pcl::search::Search<PointT> ("UniformGrid", sorted)
{}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
void
pcl::search::UniformGrid<PointT>::setCellSize (double cell_size)
{
  if (!(cell_size >= 0.0) || !std::isfinite (cell_size)) {
    PCL_ERROR ("[pcl::search::%s::setCellSize] Cell size must be finite and ≥ 0 (0: "
               "automatic), got %g; keeping %g.\n",
               getName().c_str(),
               cell_size,
               cell_size_);
    return;
  }
  cell_size_ = cell_size;
  if (input_)
    setInputCloud (input_, indices_);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
void
pcl::search::UniformGrid<PointT>::setInputCloud (const PointCloudConstPtr& cloud,
                                                 const IndicesConstPtr& indices)
{
  input_ = cloud;
  indices_ = indices;
  grid_.clear();
  detail::SearchPoints points =
      detail::pointsToSearch<PointT> (getName(), cloud, indices);
  if (points.empty())
    return;
  grid_.build (points, cell_size_);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
int
pcl::search::UniformGrid<PointT>::nearestKSearch (
    const PointT& point,
    int k,
    Indices& k_indices,
    std::vector<float>& k_sqr_distances) const
{
  k = detail::startKnnQuery (getName(), size(), point, k, k_indices, k_sqr_distances);
  if (k == 0)
    return (0);
  const float query[3] = {point.x, point.y, point.z};
  return (grid_.nearestK (
      query, k, std::numeric_limits<float>::infinity(), k_indices, k_sqr_distances));
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
int
pcl::search::UniformGrid<PointT>::radiusSearch (const PointT& point,
                                                double radius,
                                                Indices& k_indices,
                                                std::vector<float>& k_sqr_distances,
                                                unsigned int max_nn) const
{
  if (!detail::startRadiusQuery (
          getName(), size(), point, radius, k_indices, k_sqr_distances))
    return (0);
  const float query[3] = {point.x, point.y, point.z};
  const float sqr_radius = static_cast<float> (radius * radius);
  if (max_nn > 0 && max_nn < size()) // the max_nn closest within the radius (as FLANN)
    return (grid_.nearestK (
        query, static_cast<int> (max_nn), sqr_radius, k_indices, k_sqr_distances));

  grid_.collectRadius (query, sqr_radius, k_indices, k_sqr_distances);
  if (sorted_results_)
    detail::sortByDistance (k_indices, k_sqr_distances);
  return (static_cast<int> (k_indices.size()));
}

#define PCL_INSTANTIATE_UniformGrid(T)                                                 \
  template class PCL_FAN_MESH_EXPORTS pcl::search::UniformGrid<T>;
