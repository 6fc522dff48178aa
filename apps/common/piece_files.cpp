/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "piece_files.h"

#include <cstdio>
#include <memory>

namespace
{
  constexpr std::uint32_t core_bit = 0x80000000u;

  struct FileCloser
  {
    void operator() (std::FILE* file) const { std::fclose (file); }
  };
  using File = std::unique_ptr<std::FILE, FileCloser>;
} // namespace

fan_mesh_tools::PieceWriter::PieceWriter (const std::string& folder, std::size_t buffer_bytes)
  : folder_ (folder), buffer_records_ (std::max<std::size_t> (buffer_bytes / sizeof (PieceRecord), 1024))
{
}

std::string
fan_mesh_tools::PieceWriter::pathOf (const std::string& folder, std::uint32_t tile)
{
  return (folder + "/piece_" + std::to_string (tile) + ".bin");
}

bool
fan_mesh_tools::PieceWriter::add (std::uint32_t tile, std::uint32_t index, const Eigen::Vector3f& p, bool core)
{
  if (!last_buffer_ || tile != last_tile_)  // points of a scan come in runs of one tile
  {
    last_tile_ = tile;
    last_buffer_ = &buffers_[tile];
    last_count_ = &counts_[tile];
  }
  last_buffer_->push_back ({index | (core ? core_bit : 0u), {p.x (), p.y (), p.z ()}});
  ++last_count_->first;
  last_count_->second += core;
  return (++buffered_ < buffer_records_ || flush ());
}

bool
fan_mesh_tools::PieceWriter::flush ()
{
  bool good = true;
  for (auto& [tile, records] : buffers_)
  {
    File file (std::fopen (pathOf (folder_, tile).c_str (), "ab"));
    if (!file)
    {
      good = false;
      continue;
    }
    good = good && std::fwrite (records.data (), sizeof (PieceRecord), records.size (), file.get ()) == records.size ();
    good = good && std::fclose (file.release ()) == 0;
  }
  buffers_.clear ();  // frees the buffers: a tile's next points may not come for long
  last_buffer_ = nullptr;
  buffered_ = 0;
  return (good);
}

bool
fan_mesh_tools::loadPiece (const std::string& path, std::size_t points, LoadedPiece& piece)
{
  piece = LoadedPiece ();
  File file (std::fopen (path.c_str (), "rb"));
  if (!file)
    return (false);
  piece.cloud.reserve (points);
  piece.core.reserve (points);
  piece.cloud_index.reserve (points);
  std::vector<PieceRecord> block (std::min<std::size_t> (points, 65536));
  for (std::size_t done = 0; done < points;)
  {
    const std::size_t count = std::min (block.size (), points - done);
    if (std::fread (block.data (), sizeof (PieceRecord), count, file.get ()) != count)
      return (false);
    for (std::size_t i = 0; i < count; ++i)
    {
      piece.cloud.push_back (pcl::PointXYZ (block[i].xyz[0], block[i].xyz[1], block[i].xyz[2]));
      piece.core.push_back ((block[i].index_and_core & core_bit) != 0);
      piece.cloud_index.push_back (block[i].index_and_core & ~core_bit);
    }
    done += count;
  }
  return (true);
}
