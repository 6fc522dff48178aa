/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/header_checks.h"

#include <pcl/io/pcd_io.h>

#include "io/cloud_headers.h"
#include "io/file_names.h"
#include "io/printable_text.h"
#include "io/quiet_pcl.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace {
/** Whether the next \a lines non-blank text lines of \a in (the data after a header)
 * each hold \a values numbers (any number of them when \a values is 0): PCL's text
 * readers take a value that is not a number as 0, or stop the line there, without a
 * word. \a line_number is the number of the line before them, for the error. */
bool
checkTextNumbers (std::istream& in,
                  std::uintmax_t lines,
                  std::size_t values,
                  std::size_t line_number,
                  const std::string& what,
                  std::string& error)
{
  std::string line;
  for (std::uintmax_t done = 0; done < lines;) {
    if (!std::getline (in, line)) {
      error = "the file ends after " + std::to_string (done) + " of its " +
              std::to_string (lines) + " " + what;
      return (false);
    }
    ++line_number;
    std::size_t found = 0;
    for (std::size_t at = 0;
         (at = line.find_first_not_of (" \t\r", at)) != std::string::npos;
         ++found) {
      const std::size_t end = std::min (line.find_first_of (" \t\r", at), line.size());
      char* stop = nullptr;
      std::strtod (line.c_str() + at,
                   &stop); // stops at the blank that ends the token, if not before
      if (stop != line.c_str() + end) {
        error = "line " + std::to_string (line_number) + ": '" +
                line.substr (at, std::min<std::size_t> (end - at, 40)) +
                "' is not a number";
        return (false);
      }
      at = end;
    }
    if (found == 0)
      continue;
    if (values > 0 && found != values) {
      error = "line " + std::to_string (line_number) + " holds " +
              std::to_string (found) + " values where the header's fields give " +
              std::to_string (values);
      return (false);
    }
    ++done;
  }
  return (true);
}

/** Whether the counts of \a pcd, the header read from \a in, fit the file: PCL's header
 * reader allocates for the points it is told of. Text data (the rest of \a in) are
 * checked value by value too. */
bool
checkPcdCounts (const fan_mesh_tools::PcdHeader& pcd,
                std::istream& in,
                std::uintmax_t file_size,
                std::string& error)
{
  const std::uintmax_t points = pcd.pointCount(), step = pcd.point_step;
  // Bytes the points take at the least: binary in full, ASCII two a value, compressed
  // 1/100.
  const std::uintmax_t least = pcd.data == "binary"  ? points * step
                               : pcd.data == "ascii" ? points * 2
                                                     : points * step / 100;
  if ((pcd.width != 0 && points / pcd.width > pcd.height + 1) || least > file_size) {
    error = "the file is shorter than its " + std::to_string (points) + " points";
    return (false);
  }
  return (pcd.data != "ascii" ||
          checkTextNumbers (in, points, pcd.values, pcd.lines, "points", error));
}

/** Whether a PCD file's header, as PCL's reader sees it, is one it can take without
 * crashing or allocating more than the file holds (PCL 1.13 crashes on a file without
 * FIELDS). */
bool
checkPcdHeader (const std::string& path, std::uintmax_t file_size, std::string& error)
{
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  if (reader.readHeader (
          path, header, origin, orientation, version, data_type, data_index) < 0 ||
      header.fields.empty() || header.point_step == 0) {
    error = "not a PCD file (no usable FIELDS, SIZE, TYPE and COUNT lines)";
    return (false);
  }
  const std::uintmax_t points =
      static_cast<std::uintmax_t> (header.width) * header.height;
  const std::uintmax_t bytes = points * header.point_step;
  if (data_type == 1 && (data_index > file_size || bytes > file_size - data_index)) {
    error = "the file is shorter than its " + std::to_string (points) + " points";
    return (false);
  }
  if (data_type == 2) // binary_compressed: two sizes, then the compressed data
  {
    std::uint32_t sizes[2] = {0, 0};
    std::ifstream in (path, std::ios::binary);
    in.seekg (data_index);
    if (!in.read (reinterpret_cast<char*> (sizes), sizeof (sizes)) ||
        sizes[1] != bytes ||
        sizes[0] > file_size - std::min<std::uintmax_t> (file_size,
                                                         data_index + sizeof (sizes))) {
      error =
          "its compressed data do not fit its " + std::to_string (points) + " points";
      return (false);
    }
  }
  return (true);
}

/** Whether the element counts of \a ply, the header read from \a in, are ones PCL's
 * reader can take (PCL 1.13 allocates whatever count the header states, and asserts on
 * some): none larger than the file. The first element of a text file (the rest of \a
 * in) is checked value by value too. */
bool
checkPlyCounts (const fan_mesh_tools::PlyHeader& ply,
                std::istream& in,
                std::uintmax_t file_size,
                std::string& error)
{
  for (const fan_mesh_tools::PlyHeader::Element& element : ply.elements)
    if (element.count > file_size) {
      error = "element '" + element.name + "' has an unusable count '" +
              std::to_string (element.count) + "'";
      return (false);
    }
  // PCL 1.13 sizes a list property of the vertices by the first vertex's list and
  // asserts (aborts) when a later list is longer: such files are refused.
  for (const fan_mesh_tools::PlyHeader::Element& element : ply.elements)
    for (const fan_mesh_tools::PlyHeader::Property& property : element.properties)
      if (element.name == "vertex" && property.list) {
        error = "the vertex property '" + property.name +
                "' is a list (PCL's reader aborts on lists of unequal lengths)";
        return (false);
      }
  if (ply.format.empty() || ply.format[0] != "ascii" || ply.elements.empty())
    return (true);
  const fan_mesh_tools::PlyHeader::Element& first = ply.elements[0];
  const bool has_list = std::any_of (
      first.properties.begin(),
      first.properties.end(),
      [] (const fan_mesh_tools::PlyHeader::Property& p) { return (p.list); });
  return (checkTextNumbers (in,
                            first.count,
                            has_list ? 0 : first.properties.size(),
                            ply.lines,
                            first.name + " elements",
                            error));
}

/** Whether an OBJ file's vertex and normal lines are ones PCL's reader can take:
 * PCL 1.13 counts only the 'v' lines with a space after the v, then writes every 'v'
 * line (a tab after it too) into that many points, and reads three values of a 'v' or
 * 'vn' line with fewer. The lines are cut as PCL cuts them: trimmed, then split at
 * tabs, carriage returns and spaces. */
bool
checkObjLines (std::istream& in, std::string& error)
{
  std::string line;
  std::size_t line_number = 0;
  bool vertex_seen = false;
  while (std::getline (in, line)) {
    ++line_number;
    const std::size_t first = line.find_first_not_of (" \t\r\n\v\f");
    if (first == std::string::npos && !line.empty() && !vertex_seen) {
      // Found by fuzz_load_obj: PCL 1.13's reader crashes (a null string) on it.
      error = "line " + std::to_string (line_number) +
              ": a line of blanks before the first vertex (PCL's OBJ reader crashes)";
      return (false);
    }
    if (first == std::string::npos)
      continue;
    const std::size_t last = line.find_last_not_of (" \t\r\n\v\f");
    const std::string trimmed = line.substr (first, last - first + 1);
    const std::string keyword = trimmed.substr (0, trimmed.find_first_of ("\t\r "));
    if (keyword != "v" && keyword != "vn")
      continue;
    vertex_seen = vertex_seen || keyword == "v";
    std::size_t values = 0;
    for (std::size_t at = keyword.size();
         (at = trimmed.find_first_not_of ("\t\r ", at)) != std::string::npos;
         at = trimmed.find_first_of ("\t\r ", at))
      ++values;
    if (values < 3)
      error = "line " + std::to_string (line_number) + ": a " +
              (keyword == "v" ? "vertex" : "normal") + " with fewer than three values";
    else if (keyword == "v" && trimmed[1] != ' ')
      error = "line " + std::to_string (line_number) +
              ": PCL's OBJ reader takes a vertex only with a space after 'v'";
    if (!error.empty())
      return (false);
  }
  return (true);
}
} // namespace

bool
fan_mesh_tools::checkCloudFile (const std::string& path, std::string& error)
{
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size (path, ec);
  std::string problem;
  if (ec)
    problem = "cannot read '" + path + "': " + ec.message();
  else if (size == 0)
    problem = "'" + path + "' is empty"; // PCL's PCD reader would crash on it
  else {
    const std::string ext = extensionOf (path);
    const QuietPcl quiet;
    std::ifstream in (path, std::ios::binary);
    PcdHeader pcd;
    PlyHeader ply;
    try {
      const bool usable = ext == "pcd" ? readPcdHeader (in, pcd, problem) &&
                                             checkPcdCounts (pcd, in, size, problem) &&
                                             checkPcdHeader (path, size, problem)
                          : ext == "ply" ? readPlyHeader (in, ply, problem) &&
                                               checkPlyCounts (ply, in, size, problem)
                          : ext == "obj" ? checkObjLines (in, problem)
                                         : true;
      if (!usable)
        problem = "cannot parse '" + path + "' as " + ext + ": " + problem;
    }
    catch (const std::exception&) // PCL's header reader throws on some (a negative
                                  // count, a DATA line without its format)
    {
      problem = "cannot parse '" + path + "' as " + ext +
                ": its header is inconsistent (a line PCL's reader cannot take)";
    }
  }
  if (problem.empty())
    return (true);
  error = printableText (problem);
  return (false);
}
