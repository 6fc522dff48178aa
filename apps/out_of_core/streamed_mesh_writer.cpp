/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "out_of_core/streamed_mesh_writer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

namespace {
/** \brief Writes \a count items of \a size bytes from \a data; none is success without
 * a call, as fwrite's pointer must not be null even for none (an empty vector's data()
 * is). */
bool
writeItems (const void* data, std::size_t size, std::size_t count, std::FILE* file)
{
  return (count == 0 || std::fwrite (data, size, count, file) == count);
}

/** \brief The face record of \a v at \a face; returns the next record's place. */
unsigned char*
writeFace (unsigned char* face, const std::array<std::int32_t, 3>& v)
{
  face[0] = 3;
  std::memcpy (face + 1, v.data(), sizeof (v));
  return (face + fan_mesh_tools::ply_face_bytes);
}
} // namespace

void
fan_mesh_tools::PieceTriangles::assign (const pcl::fan_mesh::TriangleList& kept,
                                        const LoadedPiece& piece)
{
  const auto isSeam = [&] (const std::array<pcl::index_t, 3>& v) {
    return (!piece.core[v[0]] || !piece.core[v[1]] || !piece.core[v[2]]);
  };
  const auto seams =
      static_cast<std::size_t> (std::count_if (kept.begin(), kept.end(), isSeam));
  inner.resize (ply_face_bytes * (kept.size() - seams));
  seam.clear();
  seam.reserve (seams);
  unsigned char* face = inner.data();
  for (const auto& triangle : kept) {
    std::array<std::int32_t, 3> v;
    for (int c = 0; c < 3; ++c)
      v[c] = static_cast<std::int32_t> (piece.cloud_index[triangle[c]]);
    if (isSeam (triangle))
      seam.push_back (v);
    else
      face = writeFace (face, v);
  }
}

void
fan_mesh_tools::PieceTriangles::assignInner (
    const std::vector<std::array<std::int32_t, 3>>& triangles)
{
  inner.resize (ply_face_bytes * triangles.size());
  seam.clear();
  unsigned char* face = inner.data();
  for (const auto& v : triangles)
    face = writeFace (face, v);
}

bool
fan_mesh_tools::StreamedMeshWriter::open (const std::filesystem::path& path,
                                          std::size_t points,
                                          bool double_positions)
{
  file_.reset (std::fopen (path.c_str(), "w+b"));
  points_ = points;
  double_positions_ = double_positions;
  const std::string header = headerFor (std::numeric_limits<std::size_t>::max(), 0);
  header_length_ = header.size();
  return (file_ &&
          std::fwrite (header.data(), 1, header.size(), file_.get()) == header.size());
}

bool
fan_mesh_tools::StreamedMeshWriter::writePoints (
    const std::vector<Eigen::Vector3f>& block,
    const std::vector<Eigen::Vector3d>& exact)
{
  if (double_positions_)
    return (
        exact.size() == block.size() &&
        writeItems (exact.data(), sizeof (Eigen::Vector3d), exact.size(), file_.get()));
  return (
      writeItems (block.data(), sizeof (Eigen::Vector3f), block.size(), file_.get()));
}

bool
fan_mesh_tools::StreamedMeshWriter::pieceDone (std::size_t position,
                                               PieceTriangles&& triangles,
                                               OutOfCoreReport& report)
{
  done_.emplace (position, std::move (triangles));
  bool good = true;
  for (auto next = done_.find (next_); next != done_.end();
       next = done_.find (++next_)) {
    if (written_)
      written_ (next_, next->second, faces_);
    good = writeTriangles (next->second, report) && good;
    done_.erase (next);
  }
  return (good);
}

bool
fan_mesh_tools::StreamedMeshWriter::turnFaces (std::size_t first, std::size_t count)
{
  const std::size_t point_bytes =
      (double_positions_ ? 3 * sizeof (double) : 3 * sizeof (float)) * points_;
  constexpr std::size_t block = 65536;
  std::vector<unsigned char> faces;
  for (std::size_t done = 0; done < count; done += block) {
    const std::size_t n = std::min (block, count - done);
    const long at = static_cast<long> (header_length_ + point_bytes +
                                       (first + done) * ply_face_bytes);
    faces.resize (n * ply_face_bytes);
    if (std::fseek (file_.get(), at, SEEK_SET) != 0 ||
        std::fread (faces.data(), ply_face_bytes, n, file_.get()) != n)
      return (false);
    for (std::size_t f = 0; f < n; ++f) // swap the second and third vertex
      std::swap_ranges (&faces[f * ply_face_bytes + 5],
                        &faces[f * ply_face_bytes + 9],
                        &faces[f * ply_face_bytes + 9]);
    if (std::fseek (file_.get(), at, SEEK_SET) != 0 ||
        std::fwrite (faces.data(), ply_face_bytes, n, file_.get()) != n)
      return (false);
  }
  return (std::fseek (file_.get(), 0, SEEK_END) == 0);
}

bool
fan_mesh_tools::StreamedMeshWriter::close()
{
  const std::string header = headerFor (faces_, header_length_);
  bool good =
      std::fflush (file_.get()) == 0 && std::fseek (file_.get(), 0, SEEK_SET) == 0 &&
      std::fwrite (header.data(), 1, header.size(), file_.get()) == header.size();
  good = std::fclose (file_.release()) == 0 && good;
  return (good);
}

std::string
fan_mesh_tools::StreamedMeshWriter::headerFor (std::size_t faces,
                                               std::size_t length) const
{
  const std::string type = double_positions_ ? "double" : "float";
  const std::string comment = "comment pcl_fan_mesh_tiles",
                    rest = "\nelement vertex " + std::to_string (points_) +
                           "\nproperty " + type + " x\nproperty " + type +
                           " y\nproperty " + type +
                           " z\n"
                           "element face " +
                           std::to_string (faces) +
                           "\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string start = "ply\nformat binary_little_endian 1.0\n";
  const std::size_t unpadded = start.size() + comment.size() + rest.size();
  return (start + comment +
          std::string (length > unpadded ? length - unpadded : 0, ' ') + rest);
}

bool
fan_mesh_tools::StreamedMeshWriter::writeTriangles (const PieceTriangles& triangles,
                                                    OutOfCoreReport& report)
{
  bool good =
      writeItems (triangles.inner.data(), 1, triangles.inner.size(), file_.get());
  faces_ += triangles.inner.size() / ply_face_bytes;
  bytes_.clear();
  for (const std::array<std::int32_t, 3>& triangle : triangles.seam) {
    pcl::index_t v[3];
    for (int c = 0; c < 3; ++c)
      v[c] = compact_.emplace (triangle[c], static_cast<pcl::index_t> (compact_.size()))
                 .first->second;
    if (!seams_.insert (v[0], v[1], v[2])) {
      ++report.seam_duplicates_removed;
      continue;
    }
    bytes_.push_back (3);
    const auto* bytes = reinterpret_cast<const unsigned char*> (triangle.data());
    bytes_.insert (bytes_.end(), bytes, bytes + sizeof (triangle));
    ++faces_;
  }
  return (writeItems (bytes_.data(), 1, bytes_.size(), file_.get()) && good);
}
