/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The manifold mesh of one piece of a cloud meshed in pieces (pcl_fan_mesh_tiles): the
 * piece's fans are built into a manifold mesh around the triangles that the pieces
 * meshed before it gave at their seams, which stay as they are; the piece gives the
 * new triangles of its own region, in parts (components), each linked to the given
 * parts it meets, and routes those that a piece meshed after it must build around.
 */

#pragma once

#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/fan_mesh/tile_grid.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include "out_of_core/part_orientation.h"
#include "out_of_core/piece_files.h"

#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace fan_mesh_tools {
/** \brief A triangle a piece gave: its vertices in cloud indices, as it runs in the
 * output, and its part (PartOrientation's number). */
struct GivenTriangle {
  std::array<std::int32_t, 3> vertices;
  std::uint32_t part;
};

/** \brief Where a piece lies among the others. */
struct PieceSeams {
  const pcl::fan_mesh::TileGrid* grid = nullptr;
  std::uint32_t tile = 0;
  /// added to the piece's positions, the stream's frame (where the grid lies)
  Eigen::Vector3d offset{Eigen::Vector3d::Zero()};
  /// the point the open components face, in the stream's frame
  Eigen::Vector3d viewpoint{Eigen::Vector3d::Zero()};
  /// whether a tile's piece was meshed in an earlier phase (its triangles are given)
  std::function<bool (std::uint32_t)> meshed_before;
  /// whether a tile has a piece meshed in a later phase
  std::function<bool (std::uint32_t)> meshed_after;
};

/** \brief What a piece gives. */
struct PieceManifold {
  /// the new triangles, in cloud indices, as they run, part after part
  std::vector<std::array<std::int32_t, 3>> triangles;
  std::vector<std::uint32_t> part_sizes; ///< triangles per part, in order
  std::vector<PartFigures> part_figures; ///< per part, in the stream's frame
  struct Link {
    std::uint32_t part;       ///< of this piece
    std::uint32_t given_part; ///< of a given triangle it meets
    bool against;             ///< part runs against given_part
  };
  std::vector<Link> links;
  struct Route {
    std::uint32_t triangle; ///< into triangles
    std::uint32_t tile;     ///< a later piece holding one of its points
  };
  std::vector<Route> routes;
  std::size_t given_used = 0; ///< given triangles found in the piece
};

/** \brief The piece \a piece (positions in its frame, bounds \a lower, \a upper of the
 * cloud in that frame) meshed by \a reconstruction's fans into a manifold mesh around
 * \a given (its triangles all inside the piece; \a given_components per given triangle
 * its component and whether it runs against it, as the pieces before knew them).
 *
 * The piece gives each new triangle with a vertex in its core, and those of an earlier
 * piece's core within half the halo of its own (where its hole closing meets the
 * triangles given): every triangle meeting one it gives is then inside the piece, given
 * or its own, so that the seams are manifold as the rest. \return false when the
 * reconstruction refused the piece (\a out is then empty). */
bool
meshPieceManifold (const pcl::FanMeshReconstruction<pcl::PointXYZ>& reconstruction,
                   const LoadedPiece& piece,
                   const Eigen::Vector3f& lower,
                   const Eigen::Vector3f& upper,
                   const std::vector<GivenTriangle>& given,
                   const std::vector<std::pair<std::uint32_t, bool>>& given_components,
                   const PieceSeams& seams,
                   PieceManifold& out);
} // namespace fan_mesh_tools
