/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The output of the out-of-core mesher: a binary PLY written as it goes, the points
 * while they are distributed, each piece's triangles when it is meshed, the seams
 * deduplicated.
 */

#pragma once

#include <pcl/surface/fan_mesh/triangle_merge.h>
#include <pcl/surface/triangle_selection_record.h>

#include <Eigen/Core>

#include "out_of_core/out_of_core_mesher.h"
#include "out_of_core/piece_files.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

namespace fan_mesh_tools {
/** \brief The bytes of one PLY face: the vertex count (3), then the three vertex
 * indices. */
constexpr std::size_t ply_face_bytes = 1 + 3 * sizeof (std::int32_t);

/** \brief The triangles kept from a piece, in cloud indices: those within its points as
 * the output's face records already (converted by the worker that meshed the piece),
 * and the seam ones (with a vertex in the piece's halo), which another piece may also
 * give. */
struct PieceTriangles {
  pcl::fan_mesh::LargeVector<unsigned char> inner;
  std::vector<std::array<std::int32_t, 3>> seam;

  /** \brief From \a kept, in indices of \a piece. */
  void
  assign (const pcl::fan_mesh::TriangleList& kept, const LoadedPiece& piece);

  /** \brief \a triangles (cloud indices), all as inner ones: triangles no other piece
   * gives. */
  void
  assignInner (const std::vector<std::array<std::int32_t, 3>>& triangles);

  inline std::size_t
  size () const
  {
    return (inner.size() / ply_face_bytes + seam.size());
  }
};

/** \brief The output PLY, written as it goes: a header of a fixed length (the face
 * count is known at the end, when the header is written again, padded to the same
 * length), the input's points in order (during the distribution; as double when the
 * input has a double axis, with the file's values), then each piece's kept triangles
 * (its inner ones, then its seam ones), in the schedule's order whatever order the
 * pieces finish in, less the seam triangles that an earlier piece already gave: a
 * Triangle Selection Record over the seam triangles only, keyed by compact vertex ids,
 * so that memory follows the seams, not the cloud. */
class StreamedMeshWriter {
public:
  /** \brief Create \a path for \a points points and write the header. */
  bool
  open (const std::filesystem::path& path, std::size_t points, bool double_positions);

  /** \brief The points of \a block, or their file values \a exact for double positions.
   */
  bool
  writePoints (const std::vector<Eigen::Vector3f>& block,
               const std::vector<Eigen::Vector3d>& exact);

  /** \brief Piece \a position of the schedule is done with \a triangles; writes every
   * piece whose turn has come. */
  bool
  pieceDone (std::size_t position, PieceTriangles&& triangles, OutOfCoreReport& report);

  /** \brief Called with each piece's schedule position, its triangles and the number
   * of its first face, as it is written (in schedule order). */
  using WrittenCallback =
      std::function<void (std::size_t, const PieceTriangles&, std::size_t)>;
  inline void
  setWrittenCallback (WrittenCallback written)
  {
    written_ = std::move (written);
  }

  /** \brief Turn the \a count faces from face \a first on (written already): each
   * runs the other way round. */
  bool
  turnFaces (std::size_t first, std::size_t count);

  /** \brief The header with the face count, then the file closed. */
  bool
  close ();

private:
  /** \brief The header for \a faces, its comment padded to \a length bytes in all (none
   * when 0). */
  std::string
  headerFor (std::size_t faces, std::size_t length) const;

  /** \brief The piece's inner faces, then those of its seam triangles that no earlier
   * piece gave. */
  bool
  writeTriangles (const PieceTriangles& triangles, OutOfCoreReport& report);

  struct FileCloser {
    void
    operator() (std::FILE* file) const
    {
      std::fclose (file);
    }
  };

  std::unique_ptr<std::FILE, FileCloser> file_;
  std::size_t points_ = 0, header_length_ = 0, faces_ = 0, next_ = 0;
  bool double_positions_ = false;
  std::map<std::size_t, PieceTriangles>
      done_; ///< pieces done before their turn, by position
  pcl::TriangleSelectionRecord seams_;
  std::unordered_map<std::int32_t, pcl::index_t> compact_;
  std::vector<unsigned char> bytes_;
  WrittenCallback written_;
};
} // namespace fan_mesh_tools
