/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * What the project's searches (SortedAxis, UniformGrid) build from: the finite points of the input.
 */

#pragma once

#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/pcl_base.h>
#include <pcl/types.h>

#include <algorithm>
#include <string>
#include <vector>

namespace pcl
{
  namespace search
  {
    namespace detail
    {
      /** \brief A finite input point (its own float coordinates) and its cloud index. */
      struct SearchPoint
      {
        float xyz[3];
        index_t index;
      };

      /** \brief Search points on huge pages (fan_mesh::LargeVector): a buffer of a few hundred KiB
        * of them, as a cloud of some ten thousand points fills, is then one mapping rather than a
        * page fault per 4 KiB. */
      using SearchPoints = pcl::fan_mesh::LargeVector<SearchPoint>;

      /** \brief The finite points of \a cloud (or of cloud[indices], indices out of range skipped),
        * in the order of the cloud or of the indices: one index space, the cloud's. */
      template <typename PointT> SearchPoints
      finitePoints (const pcl::PointCloud<PointT>& cloud, const pcl::IndicesConstPtr& indices)
      {
        SearchPoints points;
        points.reserve (indices ? indices->size () : cloud.size ());
        const auto add = [&] (index_t i) {
          if (i >= 0 && static_cast<std::size_t> (i) < cloud.size () && pcl::isFinite (cloud[i]))
            points.push_back ({{cloud[i].x, cloud[i].y, cloud[i].z}, i});
        };
        if (indices)
          std::for_each (indices->cbegin (), indices->cend (), add);
        else
          for (index_t i = 0; i < static_cast<index_t> (cloud.size ()); ++i)
            add (i);
        return (points);
      }

      /** \brief Whether the search \a name, holding \a size finite points, can answer a query at
        * \a point in \a method: false with a PCL_ERROR when it holds none or the point is not finite. */
      template <typename PointT> bool
      usableQuery (const std::string& name, std::size_t size, const PointT& point, const char* method)
      {
        if (size == 0)
        {
          PCL_ERROR ("[pcl::search::%s::%s] No input cloud with finite points was given!\n", name.c_str (), method);
          return (false);
        }
        if (!pcl::isFinite (point))
        {
          PCL_ERROR ("[pcl::search::%s::%s] Invalid (NaN, Inf) query point!\n", name.c_str (), method);
          return (false);
        }
        return (true);
      }
    } // namespace detail
  } // namespace search
} // namespace pcl
