/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Near copies: points much nearer to another than to the rest of their neighbours, as a
 * lidar's first and last returns off one spot, or a position rounded twice. Like exact
 * copies, they take no part in the fans.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/types.h>

#include <cstddef>

namespace pcl {
namespace fan_mesh {
/** \brief Remove the near copies from \a walk (cloud indices, no two at one position,
 * all of them in \a search), keeping its order. Point j is a near copy of point i < j
 * when it lies within \a ratio times the distance from i to i's \a k-th nearest
 * neighbour; in index order, each point that is no near copy makes those after it near
 * copies of it. A sample of the walk (1,024 points, evenly spread) is looked at first:
 * where fewer than 1 % of it have a near copy, none is removed (finding them all would
 * cost more than they cost the walk). \a threads (OpenMP, 0: all cores)
 * find the neighbours; the result is the same for any count. Returns the number
 * removed. */
PCL_FAN_MESH_EXPORTS std::size_t
removeNearCopies (const PointPositions& positions,
                  const NeighborSearch& search,
                  float ratio,
                  int k,
                  unsigned int threads,
                  Indices& walk);
} // namespace fan_mesh
} // namespace pcl
