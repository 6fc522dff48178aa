/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Whether a point type carries the viewpoint it was seen from.
 */

#pragma once

#include <pcl/point_types.h> // pcl::fields::vp_x ... and pcl::traits::has_all_fields

namespace pcl {
namespace fan_mesh {
/** \brief Whether \a PointT holds its own viewpoint, vp_x, vp_y and vp_z (as
 * pcl::PointWithViewpoint, a point of a scan merged from several views). */
template <typename PointT>
constexpr bool has_viewpoint = pcl::traits::has_all_fields<
    PointT,
    boost::mpl::vector<pcl::fields::vp_x, pcl::fields::vp_y, pcl::fields::vp_z>>::value;
} // namespace fan_mesh
} // namespace pcl
