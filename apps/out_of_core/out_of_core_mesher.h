/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Fan-Meshes of a cloud larger than memory (the core of pcl_fan_mesh_tiles): the cloud
 * is streamed into piece files on disk (pcl::fan_mesh::TileGrid, as pcl::FanMeshTiler),
 * the pieces are meshed one per thread, and the output PLY is written as it goes: the
 * points while they are distributed, each piece's triangles when it is meshed (in a
 * fixed order), the seams deduplicated by a Triangle Selection Record over the seam
 * triangles only.
 */

#pragma once

#include <cstddef>
#include <string>

namespace fan_mesh_tools {
struct OutOfCoreSettings {
  std::string input;  ///< binary PCD or binary little-endian PLY
  std::string output; ///< PLY, written through a temporary file in its folder
  /// budget of the data (the process's own code and libraries come on top)
  double memory_mb = 512.0;
  int k = 8; ///< K of FanMeshReconstruction
  /// halo in K-th neighbour distances (as FanMeshTiler::setHaloScale, whose default is
  /// 32); 0: 8 for a manifold mesh, 16 for the fans
  double halo_scale = 0.0;
  double tile_size = 0.0; ///< tile side; 0 derives it from the budget
  double halo = 0.0;      ///< halo; 0 derives it from halo_scale
  int threads = 0; ///< threads of the two pieces meshed side by side; 0 = all cores
                   ///< (the output is the same for any)
  /// a manifold mesh across the pieces (the default), or the fans' triangles
  bool manifold = true;
};

struct OutOfCoreReport {
  std::size_t points = 0, pieces = 0, max_piece_points = 0, triangles = 0,
              seam_triangles = 0, seam_duplicates_removed = 0;
  /// manifold: the triangles earlier pieces gave that later ones built around, the
  /// parts (a piece's components), those turned at the end, and the links between
  /// parts that met the other way round (0 but for a component that winds back on
  /// itself across pieces)
  std::size_t given_triangles = 0, parts = 0, parts_turned = 0,
              orientation_conflicts = 0;
  double tile_size = 0.0, halo = 0.0;
  /// whether each piece was meshed relative to its own tile's centre (a cloud with
  /// double axes reaching beyond 2^16 units from its origin)
  bool own_origins = false;
  /** Wall seconds of the stages: the first pass over the input (bounds, sample) and the
   * tile layout, the distribution into piece files (and of the points into the output),
   * the meshing of the pieces (and the writing of their triangles), the output's
   * completion (its header). */
  double scan_seconds = 0.0, distribute_seconds = 0.0, mesh_seconds = 0.0,
         write_seconds = 0.0;
};

/** \brief Bytes a point of a piece takes while it is meshed (FanMeshReconstruction's
 * records, the search, the fans' triangles, the piece itself), measured with some
 * margin. */
constexpr std::size_t mesh_bytes_per_point = 400;

/** \brief Bytes a point of a piece takes while its manifold mesh is built (the fans,
 * then the candidates' index and the mesh), measured with some margin. */
constexpr std::size_t manifold_bytes_per_point = 700;

/** \brief Mesh \a settings.input into \a settings.output within about \a
 * settings.memory_mb of data. \return false with \a error set (one line) on bad input
 * or a failed write; no file is left then. */
bool
meshOutOfCore (const OutOfCoreSettings& settings,
               OutOfCoreReport& report,
               std::string& error);

/** \brief Asks a running meshOutOfCore to stop at its next block of points or piece,
 * failing with "interrupted" and leaving no file. Async-signal-safe (an atomic store):
 * for SIGINT and SIGTERM. */
void
stopOutOfCore ();
} // namespace fan_mesh_tools
