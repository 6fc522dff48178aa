/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/cloud_stream.h"
#include "io/cloud_headers.h"
#include "io/file_names.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

namespace
{
  /** Bytes of a PLY scalar type, 0 when unknown. */
  std::size_t
  plyTypeSize (const std::string& type)
  {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8")
      return (1);
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
      return (2);
    if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" || type == "float32")
      return (4);
    if (type == "double" || type == "float64")
      return (8);
    return (0);
  }

  int
  axisOf (const std::string& name)
  {
    return (name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1);
  }

  std::vector<std::string>
  wordsOf (const std::string& line)
  {
    std::istringstream in (line);
    std::vector<std::string> words;
    for (std::string word; in >> word;)
      words.push_back (word);
    return (words);
  }
  /** A header line may be this long (comments included). */
  constexpr std::size_t max_header_line = std::size_t (1) << 20;
} // namespace

bool
fan_mesh_tools::CloudStream::headerLine (std::string& line)
{
  line.clear ();
  for (int c; (c = std::fgetc (file_.get ())) != EOF;)
  {
    if (c == '\n')
      return (true);
    if (line.size () > max_header_line)
    {
      line_too_long_ = true;
      return (false);
    }
    if (c != '\r')
      line.push_back (static_cast<char> (c));
  }
  return (!line.empty ());
}

bool
fan_mesh_tools::CloudStream::open (const std::string& path, std::string& error)
{
  *this = CloudStream ();
  path_ = path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file (path, ec))  // a folder, a FIFO (whose open would block) ...
  {
    error = "cannot read '" + path + "': " + (std::filesystem::exists (path, ec) ? "not a regular file" : "no such file");
    return (false);
  }
  file_.reset (std::fopen (path.c_str (), "rb"));
  if (!file_)
  {
    error = "cannot open '" + path + "'";
    return (false);
  }
  const std::string ext = extensionOf (path);
  char magic[4] = {0, 0, 0, 0};
  const std::size_t magic_read = std::fread (magic, 1, 3, file_.get ());
  const bool is_ply = magic_read == 3 && std::strncmp (magic, "ply", 3) == 0;
  std::rewind (file_.get ());
  std::string problem;
  if (ext != "pcd" && ext != "ply")
    problem = "unsupported input extension '." + ext + "' (use a binary .pcd or .ply)";
  else if (magic_read == 0)
    problem = "the file is empty";
  else if (ext == "ply" && !is_ply)
    problem = "not a PLY file (it does not begin with 'ply')";
  if (!problem.empty () || !(is_ply ? parsePlyHeader (problem) : parsePcdHeader (problem)))
  {
    error = "'" + path + "': " + problem;
    file_.reset ();
    return (false);
  }
  data_offset_ = std::ftell (file_.get ());
  // The data must hold every point: a truncated file fails here, not half-way through.
  std::fseek (file_.get (), 0, SEEK_END);
  const long end = std::ftell (file_.get ());
  if (data_offset_ < 0 || end < data_offset_ ||
      static_cast<std::size_t> (end - data_offset_) / point_step_ < points_)
  {
    error = "'" + path + "': the file is shorter than its " + std::to_string (points_) + " points";
    file_.reset ();
    return (false);
  }
  return (rewind (error) && findOrigin (error));
}

bool
fan_mesh_tools::CloudStream::findOrigin (std::string& error)
{
  origin_.setZero ();
  bool pending[3] = {is_double_[0], is_double_[1], is_double_[2]};
  std::vector<Eigen::Vector3f> block;
  std::vector<Eigen::Vector3d> exact;
  while ((pending[0] || pending[1] || pending[2]) && read (block, 65536, error, &exact) && !block.empty ())
    for (const Eigen::Vector3d& p : exact)
      for (int a = 0; a < 3; ++a)
        if (pending[a] && std::isfinite (p[a]))
        {
          origin_[a] = std::floor (p[a]);
          pending[a] = false;
        }
  return (error.empty () && rewind (error));
}

bool
fan_mesh_tools::CloudStream::parsePcdHeader (std::string& error)
{
  std::vector<std::string> fields, sizes, types, counts;
  std::size_t width = 0, height = 1, points = 0;
  bool has_points = false;
  for (std::string line; headerLine (line);)
  {
    const std::vector<std::string> words = wordsOf (line);
    if (words.empty () || words[0][0] == '#')
      continue;
    const std::vector<std::string> values (words.begin () + 1, words.end ());
    try
    {
      if (words[0] == "FIELDS") fields = values;
      else if (words[0] == "SIZE") sizes = values;
      else if (words[0] == "TYPE") types = values;
      else if (words[0] == "COUNT") counts = values;
      else if (words[0] == "WIDTH" || words[0] == "HEIGHT" || words[0] == "POINTS")
      {
        std::size_t& value = words[0] == "WIDTH" ? width : words[0] == "HEIGHT" ? height : points;
        if (values.size () != 1 || !wholeNumber (values[0], value))
        {
          error = words[0] + " is not a whole number: '" + line + "'";
          return (false);
        }
        has_points = has_points || words[0] == "POINTS";
      }
      else if (words[0] == "DATA")
      {
        if (values.size () != 1 || values[0] != "binary")
        {
          error = "not a binary PCD (DATA " + (values.empty () ? std::string () : values[0]) + "): only DATA binary is streamed";
          return (false);
        }
        if (counts.empty ())
          counts.assign (fields.size (), "1");
        if (fields.empty () || sizes.size () != fields.size () || types.size () != fields.size () || counts.size () != fields.size ())
        {
          error = "FIELDS, SIZE, TYPE and COUNT do not match";
          return (false);
        }
        bool found[3] = {false, false, false};
        for (std::size_t f = 0; f < fields.size (); ++f)
        {
          std::size_t size = 0, count = 0;
          if (!wholeNumber (sizes[f], size) || !wholeNumber (counts[f], count))
          {
            error = "unusable field '" + fields[f] + "'";
            return (false);
          }
          const int axis = axisOf (fields[f]);
          if (axis >= 0 && count == 1 && types[f] == "F" && (size == 4 || size == 8))
          {
            offset_[axis] = point_step_;
            is_double_[axis] = size == 8;
            found[axis] = true;
          }
          if (size == 0 || size > 8 || count > 65536)
          {
            error = "unusable field '" + fields[f] + "'";
            return (false);
          }
          point_step_ += size * count;
        }
        if (!found[0] || !found[1] || !found[2])
        {
          error = "no float x, y and z fields";
          return (false);
        }
        points_ = has_points ? points : width * height;
        if (points_ != width * height)
        {
          error = "POINTS is not WIDTH x HEIGHT";
          return (false);
        }
        return (true);
      }
    }
    catch (const std::exception&)
    {
      error = "unreadable header line '" + line + "'";
      return (false);
    }
  }
  error = line_too_long_ ? "a header line is longer than 1 MiB" : "not a PCD file (no DATA line)";
  return (false);
}

bool
fan_mesh_tools::CloudStream::parsePlyHeader (std::string& error)
{
  std::string line;
  bool in_vertex = false, seen_element = false, seen_format = false, found[3] = {false, false, false};
  while (headerLine (line))
  {
    const std::vector<std::string> words = wordsOf (line);
    if (words.empty () || words[0] == "comment" || words[0] == "obj_info" || words[0] == "ply")
      continue;
    if (words[0] == "format" && (words.size () != 3 || words[1] != "binary_little_endian" || words[2] != "1.0"))
    {
      error = "not a binary little-endian PLY 1.0 (" + line + ")";
      return (false);
    }
    seen_format = seen_format || words[0] == "format";
    if (words[0] == "element" && words.size () == 3)
    {
      if (!seen_element && words[1] != "vertex")
      {
        error = "the first element is '" + words[1] + "', not 'vertex'";
        return (false);
      }
      in_vertex = !seen_element;
      if (in_vertex && !wholeNumber (words[2], points_))
      {
        error = "the vertex count is not a whole number: '" + line + "'";
        return (false);
      }
      seen_element = true;
    }
    else if (words[0] == "property" && in_vertex)
    {
      const std::size_t size = words.size () == 3 ? plyTypeSize (words[1]) : 0;
      if (size == 0)
      {
        error = "unusable vertex property '" + line + "'";
        return (false);
      }
      const int axis = axisOf (words[2]);
      if (axis >= 0 && found[axis])
      {
        error = "vertex property '" + words[2] + "' given twice";
        return (false);
      }
      if (axis >= 0 && (words[1] == "float" || words[1] == "float32" || words[1] == "double" || words[1] == "float64"))
      {
        offset_[axis] = point_step_;
        is_double_[axis] = size == 8;
        found[axis] = true;
      }
      point_step_ += size;
    }
    else if (words[0] == "end_header")
    {
      if (!seen_format)
      {
        error = "no format line";
        return (false);
      }
      if (!found[0] || !found[1] || !found[2])
      {
        error = "no float x, y and z vertex properties";
        return (false);
      }
      return (true);
    }
  }
  error = line_too_long_ ? "a header line is longer than 1 MiB" : "not a PLY file (no end_header)";
  return (false);
}

bool
fan_mesh_tools::CloudStream::rewind (std::string& error)
{
  next_ = 0;
  if (!file_ || std::fseek (file_.get (), data_offset_, SEEK_SET) != 0)
  {
    error = "cannot seek in '" + path_ + "'";
    return (false);
  }
  return (true);
}

bool
fan_mesh_tools::CloudStream::read (std::vector<Eigen::Vector3f>& block, std::size_t max_points, std::string& error,
                                   std::vector<Eigen::Vector3d>* exact)
{
  const std::size_t count = std::min (max_points, points_ - next_);
  block.resize (count);
  if (exact)
    exact->resize (count);
  if (count == 0)
    return (true);
  buffer_.resize (count * point_step_);
  if (!file_ || std::fread (buffer_.data (), point_step_, count, file_.get ()) != count)
  {
    error = "cannot read the points of '" + path_ + "'";
    return (false);
  }
  for (std::size_t i = 0; i < count; ++i)
  {
    const unsigned char* point = buffer_.data () + i * point_step_;
    for (int a = 0; a < 3; ++a)
    {
      if (is_double_[a])
      {
        double v;
        std::memcpy (&v, point + offset_[a], sizeof (v));
        block[i][a] = static_cast<float> (v - origin_[a]);
        if (exact)
          (*exact)[i][a] = v;
      }
      else
      {
        std::memcpy (&block[i][a], point + offset_[a], sizeof (float));
        if (exact)
          (*exact)[i][a] = block[i][a];
      }
    }
  }
  next_ += count;
  return (true);
}
