/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The pieces of a tiled cloud on disk: one file per tile holding its core and halo
 * points in cloud order, written through a bounded buffer, read back one piece at a
 * time.
 */

#pragma once

#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

namespace fan_mesh_tools {
/** \brief One point of a piece file: its index in the whole cloud (the top bit set for
 * a core point) and its position. */
struct PieceRecord {
  std::uint32_t index_and_core;
  float xyz[3];
};

/** \brief A piece read back: its points in cloud order, which are core, their cloud
 * indices. */
struct LoadedPiece {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint8_t> core;
  std::vector<std::uint32_t> cloud_index;
};

/** \brief Distributes points to the piece files of a folder through buffers of about
 * \a buffer_bytes in all, allocated once: two of records and their tiles, and one to
 * sort the records by tile. When one is full, a thread of the writer's own sorts it and
 * writes it to the files, a tile's records in one write, while the other one fills.
 * Points must come in cloud order. */
class PieceWriter {
public:
  PieceWriter (const std::string& folder, std::size_t buffer_bytes);

  /** \brief Waits for the last write (its failure is lost: call close () to learn it).
   */
  ~PieceWriter();

  PieceWriter (const PieceWriter&) = delete;
  PieceWriter&
  operator= (const PieceWriter&) = delete;

  /** \brief Add point \a index at \a p to the piece of \a tile. False when a write
   * failed. */
  bool
  add (std::uint32_t tile, std::uint32_t index, const Eigen::Vector3f& p, bool core);

  /** \brief Start writing what is buffered (after the last write is done). False when a
   * write failed. */
  bool
  flush ();

  /** \brief Write what is buffered and free the buffer: the last call. False when a
   * write failed. */
  bool
  close ();

  /** \brief Per tile with a file: (points, core points). */
  inline const std::map<std::uint32_t, std::pair<std::size_t, std::size_t>>&
  counts () const
  {
    return (counts_);
  }

  /** \brief The file of \a tile in \a folder. */
  static std::string
  pathOf (const std::string& folder, std::uint32_t tile);

private:
  /** \brief Wait for the write in progress, if any; false when it failed. */
  bool
  finishWriting ();

  /** \brief Sort \a records by their \a tiles (stably) and append each tile's to its
   * file. */
  bool
  write (const pcl::fan_mesh::LargeVector<PieceRecord>& records,
         const pcl::fan_mesh::LargeVector<std::uint32_t>& tiles);

  std::string folder_;
  std::size_t capacity_; ///< records a buffer holds
  pcl::fan_mesh::LargeVector<PieceRecord> records_, writing_records_, sorted_;
  /// the tile of each buffered record
  pcl::fan_mesh::LargeVector<std::uint32_t> tiles_, writing_tiles_;
  std::thread writer_; ///< writing writing_records_, when joinable
  bool written_{true}; ///< whether the writer's write succeeded
  std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> counts_;
  std::uint32_t last_tile_{0}; ///< the tile of the last add ()
  std::pair<std::size_t, std::size_t>* last_count_{nullptr}; ///< its counts
};

/** \brief Read the piece file \a path (\a points records). False when it cannot be
 * read, or its points are not in cloud order. */
bool
loadPiece (const std::string& path, std::size_t points, LoadedPiece& piece);
} // namespace fan_mesh_tools
