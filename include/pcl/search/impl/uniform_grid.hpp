/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Exact k-NN and radius search for dense scans through a uniform grid of the points.
 */

#pragma once

#include <pcl/console/print.h>
#include <pcl/search/uniform_grid.h>

#include <cmath>

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
pcl::search::UniformGrid<PointT>::UniformGrid (bool sorted)
: Base ("UniformGrid", sorted)
{}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename PointT>
void
pcl::search::UniformGrid<PointT>::setCellSize (double cell_size)
{
  if (!(cell_size >= 0.0) || !std::isfinite (cell_size)) {
    PCL_ERROR ("[pcl::search::%s::setCellSize] Cell size must be finite and ≥ 0 (0: "
               "automatic), got %g; keeping %g.\n",
               this->getName().c_str(),
               cell_size,
               cell_size_);
    return;
  }
  cell_size_ = cell_size;
  if (input_)
    this->setInputCloud (input_, indices_);
}

#define PCL_INSTANTIATE_UniformGrid(T)                                                 \
  template class PCL_FAN_MESH_EXPORTS pcl::search::UniformGrid<T>;
