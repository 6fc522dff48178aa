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
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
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

/** Whether the data after a PCD's DATA line (the rest of \a in, left where it was) do
 * not begin with a header line: PCL 1.13's header reader does not stop at DATA but
 * reads on while the lines are empty, comments or begin with a header keyword (a
 * prefix: "WIDTHx 3" is a WIDTH). Binary data whose first line is "COLUMNS ..." gave a
 * cloud of other fields than its SIZE and TYPE lines have, and PCL's binary reader read
 * out of its mapping (found by fuzz_load_pcd). */
bool
checkPcdDataStart (std::istream& in, std::string& error)
{
  const std::streampos start = in.tellg();
  std::string line, found;
  while (std::getline (in, line)) {
    if (line.empty())
      continue;
    const std::size_t first = line.find_first_not_of (" \t\r\n\v\f");
    const std::string word =
        first == std::string::npos
            ? std::string()
            : line.substr (first, line.find_first_of ("\t\r ", first) - first);
    if (!word.empty() && word[0] == '#')
      continue;
    for (const char* keyword : {"VERSION",
                                "FIELDS",
                                "COLUMNS",
                                "SIZE",
                                "TYPE",
                                "COUNT",
                                "WIDTH",
                                "HEIGHT",
                                "VIEWPOINT",
                                "POINTS",
                                "DATA"})
      if (word.compare (0, std::strlen (keyword), keyword) == 0)
        found = keyword;
    break;
  }
  in.clear();
  in.seekg (start);
  if (found.empty())
    return (true);
  error = "its data begin with a header line " + found +
          " (PCL's reader reads its header on into the data)";
  return (false);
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
  return (checkPcdDataStart (in, error) &&
          (pcd.data != "ascii" ||
           checkTextNumbers (in, points, pcd.values, pcd.lines, "points", error)));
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

/** The bytes a value of the PLY type \a type takes (0 for a type PCL does not know). */
std::size_t
plyTypeSize (const std::string& type)
{
  static const std::vector<std::pair<std::string, std::size_t>> sizes = {
      {"char", 1},
      {"int8", 1},
      {"uchar", 1},
      {"uint8", 1},
      {"short", 2},
      {"int16", 2},
      {"ushort", 2},
      {"uint16", 2},
      {"int", 4},
      {"int32", 4},
      {"uint", 4},
      {"uint32", 4},
      {"float", 4},
      {"float32", 4},
      {"double", 8},
      {"float64", 8}};
  for (const auto& size : sizes)
    if (size.first == type)
      return (size.second);
  return (0);
}

/** Where PCL 1.13's reader writes the scalar properties of one vertex: the bytes it
 * gives a point (\a room), the end of its furthest write (\a end) and where its rgb
 * field is after the vertex (\a rgb, where it was before it on entry). */
struct PlyVertexWrites {
  std::size_t room = 0, end = 0, rgb = 0;
};

/** Follows PCL 1.13's bookkeeping over the scalar properties of \a vertex, one
 * vertex. Its uchar colours are packed into one 4-byte rgb field: a 'red' (or
 * 'diffuse_red') makes the field and marks where it is read, a 'blue' writes the field
 * there and moves on by 4 bytes, 'green' takes no room; an 'alpha' writes it there too
 * when there is a field named 'rgb' to rename 'rgba' (and is skipped when there is
 * none). */
void
followPlyVertex (const fan_mesh_tools::PlyHeader::Element& vertex,
                 PlyVertexWrites& writes)
{
  std::size_t at = 0, rgb_fields = 0;
  for (const fan_mesh_tools::PlyHeader::Property& property : vertex.properties) {
    std::istringstream words (property.line);
    std::string keyword, type, name; // as PCL's parser reads them: the third word
    words >> keyword >> type >> name;
    const std::size_t size = plyTypeSize (type);
    if (property.list || size == 0 || name.empty())
      return; // PCL's parser stops at it (lists are refused before)
    const bool uchar = type == "uchar" || type == "uint8";
    if (uchar && (name == "red" || name == "diffuse_red")) {
      writes.room += 4;
      writes.rgb = at;
      ++rgb_fields;
    }
    else if (uchar && (name == "blue" || name == "diffuse_blue")) {
      writes.end = std::max (writes.end, writes.rgb + 4);
      at += 4;
    }
    else if (uchar && name == "alpha") {
      if (rgb_fields > 0)
        writes.end = std::max (writes.end, writes.rgb + 4);
      rgb_fields -= rgb_fields > 0 ? 1 : 0;
    }
    else if (!(uchar && (name == "green" || name == "diffuse_green"))) {
      const std::size_t taken = uchar && name == "intensity" ? 4 : size;
      rgb_fields += name == "rgb" ? 1 : 0;
      writes.room += taken;
      at += taken;
      writes.end = std::max (writes.end, at);
    }
  }
}

/** Whether PCL 1.13's reader reads the vertices of \a vertex without writing past its
 * points (it asserts, aborting, when it does): a uchar 'blue' with no 'red' before it
 * of its own (found by fuzz_load_ply) writes an rgb field the points do not have. The
 * first vertex finds the rgb field at 0, the others where the previous one left it. */
bool
checkPlyVertexLayout (const fan_mesh_tools::PlyHeader::Element& vertex,
                      std::string& error)
{
  PlyVertexWrites first, last;
  followPlyVertex (vertex, first);
  last.rgb = first.rgb;
  followPlyVertex (vertex, last);
  if (vertex.count > 0 && (first.end > first.room * vertex.count ||
                           (vertex.count > 1 && last.end > last.room))) {
    error = "a vertex colour 'blue' has no 'red' of its own before it (PCL's reader "
            "writes past the points and aborts)";
    return (false);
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
  for (const fan_mesh_tools::PlyHeader::Element& element : ply.elements)
    if (element.name == "vertex" && !checkPlyVertexLayout (element, error))
      return (false);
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

/** Whether the material library an 'mtllib' line of the OBJ file \a path names (its
 * \a line, trimmed) is one PCL 1.13's reader can read: it opens the second word as a
 * path next to the file (the name cut at a NUL byte) and reads it until its end, which
 * a directory or a device never reaches (found by fuzz_load_obj: the reader hangs). A
 * library that is not there is only warned about. */
bool
checkObjMaterialLibrary (const std::string& path,
                         const std::string& line,
                         std::size_t line_number,
                         std::string& error)
{
  const std::size_t first =
      line.find_first_not_of ("\t\r ", line.find_first_of ("\t\r "));
  if (line.find_first_of ("\t\r ") == std::string::npos || first == std::string::npos)
    return (true); // PCL's reader throws (std::out_of_range) before it reads any
  std::string name = line.substr (first, line.find_first_of ("\t\r ", first) - first);
  name = name.substr (0, name.find ('\0'));
  const std::string folder = std::filesystem::path (path).parent_path().string();
  const std::string library = folder.empty()                    ? name
                              : !name.empty() && name[0] == '/' ? folder + name
                                                                : folder + "/" + name;
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status (library, ec);
  if (!std::filesystem::exists (status) || std::filesystem::is_regular_file (status))
    return (true);
  error = "line " + std::to_string (line_number) + ": the material library '" +
          name.substr (0, 40) + "' is not a file (PCL's OBJ reader reads it forever)";
  return (false);
}

/** Whether an OBJ file's vertex and normal lines are ones PCL's reader can take:
 * PCL 1.13 counts only the 'v' lines with a space after the v, then writes every 'v'
 * line (a tab after it too) into that many points, and reads three values of a 'v' or
 * 'vn' line with fewer. The lines are cut as PCL cuts them: trimmed, then split at
 * tabs, carriage returns and spaces. */
bool
checkObjLines (std::istream& in, const std::string& path, std::string& error)
{
  std::string line;
  std::size_t line_number = 0;
  bool vertex_seen = false;
  while (std::getline (in, line)) {
    ++line_number;
    const std::size_t first = line.find_first_not_of (" \t\r\n\v\f");
    // A line of blanks (not an empty one, which PCL 1.13's reader skips) is trimmed to
    // nothing and split into no words, and the reader reads its first words all the
    // same (found by fuzz_load_obj): before any line it crashes; after a vertex it
    // writes that vertex once more, past the points it counted (valgrind); after a long
    // word it reads freed memory (ASan). Every such line is refused.
    if (first == std::string::npos && !line.empty()) {
      error = "line " + std::to_string (line_number) +
              ": a line of blanks (PCL's OBJ reader reads words it does not have)";
      return (false);
    }
    if (first == std::string::npos)
      continue;
    const std::size_t last = line.find_last_not_of (" \t\r\n\v\f");
    const std::string trimmed = line.substr (first, last - first + 1);
    if (trimmed.compare (0, 6, "mtllib") == 0 &&
        !checkObjMaterialLibrary (path, trimmed, line_number, error))
      return (false);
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
                          : ext == "obj" ? checkObjLines (in, path, problem)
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
