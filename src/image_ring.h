/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The eight pixels around a pixel of a range image, in the image's turning order.
 */

#pragma once

#include <array>

namespace pcl {
namespace fan_mesh {
/** \brief The ring around a pixel: (row, column) offsets in the image's turning order,
 * from the top left one. */
constexpr std::array<std::array<int, 2>, 8> image_ring{
    {{-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}}};
} // namespace fan_mesh
} // namespace pcl
