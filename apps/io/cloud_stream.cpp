/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/cloud_stream.h"

#include "io/cloud_headers.h"
#include "io/file_names.h"
#include "io/point_fields.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

namespace {
int
axisOf (const std::string& name)
{
  return (name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1);
}
} // namespace

bool
fan_mesh_tools::CloudStream::open (const std::string& path, std::string& error)
{
  *this = CloudStream();
  path_ = path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file (
          path, ec)) // a folder, a FIFO (whose open would block) ...
  {
    error =
        "cannot read '" + path + "': " +
        (std::filesystem::exists (path, ec) ? "not a regular file" : "no such file");
    return (false);
  }
  file_.reset (std::fopen (path.c_str(), "rb"));
  if (!file_) {
    error = "cannot open '" + path + "'";
    return (false);
  }
  const std::string ext = extensionOf (path);
  char magic[4] = {0, 0, 0, 0};
  const std::size_t magic_read = std::fread (magic, 1, 3, file_.get());
  const bool is_ply = magic_read == 3 && std::strncmp (magic, "ply", 3) == 0;
  std::rewind (file_.get());
  std::string problem;
  if (ext != "pcd" && ext != "ply")
    problem = "unsupported input extension '." + ext + "' (use a binary .pcd or .ply)";
  else if (magic_read == 0)
    problem = "the file is empty";
  else if (ext == "ply" && !is_ply)
    problem = "not a PLY file (it does not begin with 'ply')";
  if (!problem.empty() || !readHeader (is_ply, problem)) {
    error = "'" + path + "': " + problem;
    file_.reset();
    return (false);
  }
  // The data must hold every point: a truncated file fails here, not half-way through.
  std::fseek (file_.get(), 0, SEEK_END);
  const long end = std::ftell (file_.get());
  if (data_offset_ < 0 || end < data_offset_ ||
      static_cast<std::size_t> (end - data_offset_) / point_step_ < points_) {
    error = "'" + path + "': the file is shorter than its " + std::to_string (points_) +
            " points";
    file_.reset();
    return (false);
  }
  return (rewind (error) && findOrigin (error));
}

bool
fan_mesh_tools::CloudStream::findOrigin (std::string& error)
{
  // axisOrigin of a strided sample of each double axis' finite values.
  origin_.setZero();
  if (!is_double_[0] && !is_double_[1] && !is_double_[2])
    return (true);
  constexpr std::size_t samples = 65536;
  const std::size_t stride = std::max<std::size_t> (1, points_ / samples);
  std::vector<double> values[3];
  std::vector<Eigen::Vector3f> block;
  std::vector<Eigen::Vector3d> exact;
  for (std::size_t seen = 0; read (block, 65536, error, &exact) && !block.empty();)
    for (const Eigen::Vector3d& p : exact)
      if (seen++ % stride == 0)
        for (int a = 0; a < 3; ++a)
          if (is_double_[a] && std::isfinite (p[a]))
            values[a].push_back (p[a]);
  for (int a = 0; a < 3; ++a)
    origin_[a] = axisOrigin (values[a]);
  return (error.empty() && rewind (error));
}

bool
fan_mesh_tools::CloudStream::readHeader (bool is_ply, std::string& error)
{
  std::ifstream in (path_, std::ios::binary);
  std::uintmax_t data_offset = 0;
  if (is_ply) {
    PlyHeader header;
    if (!readPlyHeader (in, header, error) || !layOutPly (header, error))
      return (false);
    data_offset = header.data_offset;
  }
  else {
    PcdHeader header;
    if (!readPcdHeader (in, header, error) || !layOutPcd (header, error))
      return (false);
    data_offset = header.data_offset;
  }
  data_offset_ = static_cast<long> (data_offset);
  return (true);
}

bool
fan_mesh_tools::CloudStream::layOutPcd (const PcdHeader& header, std::string& error)
{
  if (header.data != "binary") {
    error = "not a binary PCD (DATA " + header.data + "): only DATA binary is streamed";
    return (false);
  }
  if (!header.named) {
    error = "FIELDS, SIZE, TYPE and COUNT do not match";
    return (false);
  }
  bool found[3] = {false, false, false};
  for (const PcdHeader::Field& field : header.fields) {
    const int axis = axisOf (field.name);
    if (axis >= 0 && field.count == 1 && field.type == "F" &&
        (field.size == 4 || field.size == 8)) {
      offset_[axis] = field.offset;
      is_double_[axis] = field.size == 8;
      found[axis] = true;
    }
  }
  point_step_ = header.point_step;
  if (!found[0] || !found[1] || !found[2]) {
    error = "no float x, y and z fields";
    return (false);
  }
  points_ = header.pointCount();
  if (points_ != header.width * header.height) {
    error = "POINTS is not WIDTH x HEIGHT";
    return (false);
  }
  return (true);
}

bool
fan_mesh_tools::CloudStream::layOutPly (const PlyHeader& header, std::string& error)
{
  if (header.format_line.empty()) {
    error = "no format line";
    return (false);
  }
  if (header.format != std::vector<std::string>{"binary_little_endian", "1.0"}) {
    error = "not a binary little-endian PLY 1.0 (" + header.format_line + ")";
    return (false);
  }
  if (!header.elements.empty() && header.elements[0].name != "vertex") {
    error = "the first element is '" + header.elements[0].name + "', not 'vertex'";
    return (false);
  }
  bool found[3] = {false, false, false};
  const std::vector<PlyHeader::Property> no_properties;
  for (const PlyHeader::Property& property :
       header.elements.empty() ? no_properties : header.elements[0].properties) {
    const std::size_t size =
        property.well_formed && !property.list ? plyTypeSize (property.type) : 0;
    if (size == 0) {
      error = "unusable vertex property '" + property.line + "'";
      return (false);
    }
    const int axis = axisOf (property.name);
    if (axis >= 0 && found[axis]) {
      error = "vertex property '" + property.name + "' given twice";
      return (false);
    }
    if (axis >= 0 && (property.type == "float" || property.type == "float32" ||
                      property.type == "double" || property.type == "float64")) {
      offset_[axis] = point_step_;
      is_double_[axis] = size == 8;
      found[axis] = true;
    }
    point_step_ += size;
  }
  if (!found[0] || !found[1] || !found[2]) {
    error = "no float x, y and z vertex properties";
    return (false);
  }
  points_ = header.elements[0].count;
  return (true);
}

bool
fan_mesh_tools::CloudStream::rewind (std::string& error)
{
  next_ = 0;
  if (!file_ || std::fseek (file_.get(), data_offset_, SEEK_SET) != 0) {
    error = "cannot seek in '" + path_ + "'";
    return (false);
  }
  return (true);
}

bool
fan_mesh_tools::CloudStream::read (std::vector<Eigen::Vector3f>& block,
                                   std::size_t max_points,
                                   std::string& error,
                                   std::vector<Eigen::Vector3d>* exact)
{
  const std::size_t count = std::min (max_points, points_ - next_);
  block.resize (count);
  if (exact)
    exact->resize (count);
  if (count == 0)
    return (true);
  buffer_.resize (count * point_step_);
  if (!file_ || std::fread (buffer_.data(), point_step_, count, file_.get()) != count) {
    error = "cannot read the points of '" + path_ + "'";
    return (false);
  }
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* point = buffer_.data() + i * point_step_;
    for (int a = 0; a < 3; ++a) {
      if (is_double_[a]) {
        double v;
        std::memcpy (&v, point + offset_[a], sizeof (v));
        block[i][a] = static_cast<float> (v - origin_[a]);
        if (exact)
          (*exact)[i][a] = v;
      }
      else {
        std::memcpy (&block[i][a], point + offset_[a], sizeof (float));
        if (exact)
          (*exact)[i][a] = block[i][a];
      }
    }
  }
  next_ += count;
  return (true);
}
