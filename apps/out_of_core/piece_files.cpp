/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "out_of_core/piece_files.h"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <memory>
#include <utility>

namespace {
constexpr std::uint32_t core_bit = 0x80000000u;

struct FileCloser {
  void
  operator() (std::FILE* file) const
  {
    std::fclose (file);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;
} // namespace

fan_mesh_tools::PieceWriter::PieceWriter (const std::string& folder,
                                          std::size_t buffer_bytes)
: folder_ (folder)
, capacity_ (std::max<std::size_t> (
      buffer_bytes / (3 * sizeof (PieceRecord) + 2 * sizeof (std::uint32_t)), 1024))
{
  records_.reserve (capacity_);
  tiles_.reserve (capacity_);
  writing_records_.reserve (capacity_);
  writing_tiles_.reserve (capacity_);
}

fan_mesh_tools::PieceWriter::~PieceWriter() { finishWriting(); }

std::string
fan_mesh_tools::PieceWriter::pathOf (const std::string& folder, std::uint32_t tile)
{
  return (folder + "/piece_" + std::to_string (tile) + ".bin");
}

bool
fan_mesh_tools::PieceWriter::add (std::uint32_t tile,
                                  std::uint32_t index,
                                  const Eigen::Vector3f& p,
                                  bool core)
{
  if (!last_count_ || tile != last_tile_) // points of a scan come in runs of one tile
  {
    last_tile_ = tile;
    last_count_ = &counts_[tile];
  }
  records_.push_back ({index | (core ? core_bit : 0u), {p.x(), p.y(), p.z()}});
  tiles_.push_back (tile);
  ++last_count_->first;
  last_count_->second += core;
  return (records_.size() < capacity_ || flush());
}

bool
fan_mesh_tools::PieceWriter::finishWriting()
{
  if (writer_.joinable())
    writer_.join();
  return (written_);
}

bool
fan_mesh_tools::PieceWriter::flush()
{
  if (!finishWriting())
    return (false);
  records_.swap (writing_records_);
  tiles_.swap (writing_tiles_);
  records_.clear();
  tiles_.clear();
  writer_ =
      std::thread ([this] { written_ = write (writing_records_, writing_tiles_); });
  return (true);
}

bool
fan_mesh_tools::PieceWriter::write (
    const pcl::fan_mesh::LargeVector<PieceRecord>& records,
    const pcl::fan_mesh::LargeVector<std::uint32_t>& tiles)
{
  // Counting sort of the buffer by tile (stable: cloud order within a tile), then a
  // write per tile. Records come in runs of one tile: the map is searched only where a
  // run starts.
  std::map<std::uint32_t, std::size_t> start;
  const auto slotOf = [] (std::map<std::uint32_t, std::size_t>& slots,
                          std::map<std::uint32_t, std::size_t>::iterator& run,
                          std::uint32_t tile) -> std::size_t& {
    if (run == slots.end() || run->first != tile)
      run = slots.try_emplace (tile, 0).first;
    return (run->second);
  };
  auto run = start.end();
  for (const std::uint32_t tile : tiles)
    ++slotOf (start, run, tile);
  std::size_t offset = 0;
  for (auto& [tile, count] : start)
    offset += std::exchange (count, offset);
  sorted_.resize (records.size());
  {
    std::map<std::uint32_t, std::size_t> next (start);
    run = next.end();
    for (std::size_t i = 0; i < records.size(); ++i)
      sorted_[slotOf (next, run, tiles[i])++] = records[i];
  }
  bool good = true;
  for (auto it = start.begin(); it != start.end(); ++it) {
    const std::size_t first = it->second, last = std::next (it) == start.end()
                                                     ? sorted_.size()
                                                     : std::next (it)->second;
    File file (std::fopen (pathOf (folder_, it->first).c_str(), "ab"));
    good = good && file &&
           std::fwrite (sorted_.data() + first,
                        sizeof (PieceRecord),
                        last - first,
                        file.get()) == last - first;
    good = good && std::fclose (file.release()) == 0;
  }
  return (good);
}

bool
fan_mesh_tools::PieceWriter::close()
{
  const bool good = flush() && finishWriting();
  records_ = pcl::fan_mesh::LargeVector<PieceRecord>();
  writing_records_ = pcl::fan_mesh::LargeVector<PieceRecord>();
  sorted_ = pcl::fan_mesh::LargeVector<PieceRecord>();
  tiles_ = pcl::fan_mesh::LargeVector<std::uint32_t>();
  writing_tiles_ = pcl::fan_mesh::LargeVector<std::uint32_t>();
  return (good);
}

bool
fan_mesh_tools::loadPiece (const std::string& path,
                           std::size_t points,
                           LoadedPiece& piece)
{
  piece = LoadedPiece();
  File file (std::fopen (path.c_str(), "rb"));
  if (!file)
    return (false);
  piece.cloud.reserve (points);
  piece.core.reserve (points);
  piece.cloud_index.reserve (points);
  std::vector<PieceRecord> block (std::min<std::size_t> (points, 65536));
  for (std::size_t done = 0; done < points;) {
    const std::size_t count = std::min (block.size(), points - done);
    if (std::fread (block.data(), sizeof (PieceRecord), count, file.get()) != count)
      return (false);
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t index = block[i].index_and_core & ~core_bit;
      if (!piece.cloud_index.empty() && index <= piece.cloud_index.back())
        return (false); // not in cloud order: not a piece file this tool wrote
      piece.cloud.push_back (
          pcl::PointXYZ (block[i].xyz[0], block[i].xyz[1], block[i].xyz[2]));
      piece.core.push_back ((block[i].index_and_core & core_bit) != 0);
      piece.cloud_index.push_back (index);
    }
    done += count;
  }
  return (true);
}
