/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/header_checks.h"
#include "io/cloud_headers.h"
#include "io/file_names.h"
#include "io/quiet_pcl.h"

#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace
{
  /** Whether the next \a lines non-blank text lines of \a in (the data after a header) each hold
    * \a values numbers (any number of them when \a values is 0): PCL's text readers take a value
    * that is not a number as 0, or stop the line there, without a word. \a line_number is the
    * number of the line before them, for the error. */
  bool
  checkTextNumbers (std::istream& in, std::uintmax_t lines, std::size_t values, std::size_t line_number,
                    const std::string& what, std::string& error)
  {
    std::string line;
    for (std::uintmax_t done = 0; done < lines;)
    {
      if (!std::getline (in, line))
      {
        error = "the file ends after " + std::to_string (done) + " of its " + std::to_string (lines) + " " + what;
        return (false);
      }
      ++line_number;
      std::size_t found = 0;
      for (std::size_t at = 0; (at = line.find_first_not_of (" \t\r", at)) != std::string::npos; ++found)
      {
        const std::size_t end = std::min (line.find_first_of (" \t\r", at), line.size ());
        char* stop = nullptr;
        std::strtod (line.c_str () + at, &stop);  // stops at the blank that ends the token, if not before
        if (stop != line.c_str () + end)
        {
          error = "line " + std::to_string (line_number) + ": '" + line.substr (at, std::min<std::size_t> (end - at, 40)) + "' is not a number";
          return (false);
        }
        at = end;
      }
      if (found == 0)
        continue;
      if (values > 0 && found != values)
      {
        error = "line " + std::to_string (line_number) + " holds " + std::to_string (found) + " values where the header's fields give " +
                std::to_string (values);
        return (false);
      }
      ++done;
    }
    return (true);
  }

  /** Whether a PCD file's header is one PCL's reader can take without crashing or allocating more
    * than the file holds (PCL 1.13 crashes on a file without FIELDS and believes any point count). */
  bool
  checkPcdHeader (const std::string& path, std::uintmax_t file_size, std::string& error)
  {
    // First the counts, read here: PCL's header reader allocates for the points it is told of.
    {
      std::ifstream in (path, std::ios::binary);
      std::string line, data;
      std::vector<std::string> sizes, counts;
      std::size_t width = 0, height = 1, points = 0, header_lines = 0;
      bool has_points = false;
      for (std::size_t read = 0; data.empty () && std::getline (in, line) && read < (std::size_t (64) << 20); read += line.size () + 1)
      {
        ++header_lines;
        std::istringstream words (line);
        std::string key;
        words >> key;
        std::vector<std::string> values;
        for (std::string value; words >> value;)
          values.push_back (value);
        if (key == "SIZE")
          sizes = values;
        else if (key == "COUNT")
          counts = values;
        else if (key == "DATA")
          data = values.empty () ? "?" : values[0];
        else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS")
        {
          if (values.size () != 1 || !fan_mesh_tools::wholeNumber (values[0], key == "WIDTH" ? width : key == "HEIGHT" ? height : points))
          {
            error = key + " is not a whole number";
            return (false);
          }
          has_points = has_points || key == "POINTS";
        }
      }
      if (data.empty ())
      {
        error = "not a PCD file (no DATA line)";
        return (false);
      }
      if (counts.empty ())
        counts.assign (sizes.size (), "1");
      std::uintmax_t step = 0;
      std::size_t values = 0;
      for (std::size_t f = 0; f < sizes.size () && f < counts.size (); ++f)
      {
        std::size_t size = 0, count = 0;
        if (!fan_mesh_tools::wholeNumber (sizes[f], size) || !fan_mesh_tools::wholeNumber (counts[f], count) || size == 0 || size > 8 || count == 0 || count > 65536)
        {
          error = "unusable SIZE or COUNT";
          return (false);
        }
        step += size * count;
        values += count;
      }
      if (step == 0 || sizes.size () != counts.size ())
      {
        error = "not a PCD file (no usable SIZE and COUNT lines)";
        return (false);
      }
      if (!has_points)
        points = width * height;
      // Bytes the points take at the least: binary in full, ASCII two a value, compressed 1/100.
      const std::uintmax_t least = data == "binary" ? points * step : data == "ascii" ? points * 2 : points * step / 100;
      if ((width != 0 && points / width > height + 1) || least > file_size)
      {
        error = "the file is shorter than its " + std::to_string (points) + " points";
        return (false);
      }
      if (data == "ascii" && !checkTextNumbers (in, points, values, header_lines, "points", error))
        return (false);
    }
    pcl::PCDReader reader;
    pcl::PCLPointCloud2 header;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned int data_index = 0;
    if (reader.readHeader (path, header, origin, orientation, version, data_type, data_index) < 0 || header.fields.empty () ||
        header.point_step == 0)
    {
      error = "not a PCD file (no usable FIELDS, SIZE, TYPE and COUNT lines)";
      return (false);
    }
    const std::uintmax_t points = static_cast<std::uintmax_t> (header.width) * header.height;
    const std::uintmax_t bytes = points * header.point_step;
    if (data_type == 1 && (data_index > file_size || bytes > file_size - data_index))
    {
      error = "the file is shorter than its " + std::to_string (points) + " points";
      return (false);
    }
    if (data_type == 2)  // binary_compressed: two sizes, then the compressed data
    {
      std::uint32_t sizes[2] = {0, 0};
      std::ifstream in (path, std::ios::binary);
      in.seekg (data_index);
      if (!in.read (reinterpret_cast<char*> (sizes), sizeof (sizes)) || sizes[1] != bytes ||
          sizes[0] > file_size - std::min<std::uintmax_t> (file_size, data_index + sizeof (sizes)))
      {
        error = "its compressed data do not fit its " + std::to_string (points) + " points";
        return (false);
      }
    }
    return (true);
  }

  /** Whether a PLY file's element counts are ones PCL's reader can take (PCL 1.13 allocates whatever
    * count the header states, and asserts on some): each a whole number no larger than the file. */
  bool
  checkPlyHeader (const std::string& path, std::uintmax_t file_size, std::string& error)
  {
    std::ifstream in (path, std::ios::binary);
    std::string line;
    // The text format's first element (the vertices, as a rule) is checked value by value too.
    bool ascii = false, first_has_list = false;
    std::string first_element;
    std::size_t first_count = 0, first_properties = 0, header_lines = 0, elements_seen = 0;
    for (std::size_t read = 0; std::getline (in, line) && read < (std::size_t (64) << 20); read += line.size () + 1)
    {
      ++header_lines;
      while (!line.empty () && (line.back () == '\r' || line.back () == ' ' || line.back () == '\t'))
        line.pop_back ();
      if (line == "end_header")
        return (!ascii || first_element.empty () ||
                checkTextNumbers (in, first_count, first_has_list ? 0 : first_properties, header_lines, first_element + " elements", error));
      std::istringstream words (line);
      std::string keyword, name, count;
      if (!(words >> keyword))
        continue;
      if (keyword == "format")
      {
        words >> name;
        ascii = name == "ascii";
        continue;
      }
      if (keyword == "property")
      {
        words >> name;
        const bool in_first = elements_seen == 1;
        first_properties += in_first;
        first_has_list = first_has_list || (in_first && name == "list");
        continue;
      }
      if (keyword != "element")
        continue;
      words >> name >> count;
      std::size_t elements = 0;
      if (!fan_mesh_tools::wholeNumber (count, elements) || elements > file_size)
      {
        error = "element '" + name + "' has an unusable count '" + count + "'";
        return (false);
      }
      if (++elements_seen == 1)
      {
        first_element = name;
        first_count = elements;
      }
    }
    error = "not a PLY file (no end_header)";
    return (false);
  }

  /** Whether an OBJ file's vertex and normal lines are ones PCL's reader can take: PCL 1.13 counts
    * only the 'v' lines with a space after the v, then writes every 'v' line (a tab after it too)
    * into that many points, and reads three values of a 'v' or 'vn' line with fewer. The lines are
    * cut as PCL cuts them: trimmed, then split at tabs, carriage returns and spaces. */
  bool
  checkObjLines (const std::string& path, std::string& error)
  {
    std::ifstream in (path, std::ios::binary);
    std::string line;
    std::size_t line_number = 0;
    while (std::getline (in, line))
    {
      ++line_number;
      const std::size_t first = line.find_first_not_of (" \t\r\n\v\f");
      if (first == std::string::npos)
        continue;
      const std::size_t last = line.find_last_not_of (" \t\r\n\v\f");
      const std::string trimmed = line.substr (first, last - first + 1);
      const std::string keyword = trimmed.substr (0, trimmed.find_first_of ("\t\r "));
      if (keyword != "v" && keyword != "vn")
        continue;
      std::size_t values = 0;
      for (std::size_t at = keyword.size (); (at = trimmed.find_first_not_of ("\t\r ", at)) != std::string::npos;
           at = trimmed.find_first_of ("\t\r ", at))
        ++values;
      if (values < 3)
        error = "line " + std::to_string (line_number) + ": a " + (keyword == "v" ? "vertex" : "normal") +
                " with fewer than three values";
      else if (keyword == "v" && trimmed[1] != ' ')
        error = "line " + std::to_string (line_number) + ": PCL's OBJ reader takes a vertex only with a space after 'v'";
      if (!error.empty ())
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
    problem = "cannot read '" + path + "': " + ec.message ();
  else if (size == 0)
    problem = "'" + path + "' is empty";  // PCL's PCD reader would crash on it
  else
  {
    const std::string ext = extensionOf (path);
    const QuietPcl quiet;
    try
    {
      if ((ext == "pcd" && !checkPcdHeader (path, size, problem)) || (ext == "ply" && !checkPlyHeader (path, size, problem)) ||
          (ext == "obj" && !checkObjLines (path, problem)))
        problem = "cannot parse '" + path + "' as " + ext + ": " + problem;
    }
    catch (const std::exception& e)  // PCL's header reader throws on some (a negative count)
    {
      problem = "cannot parse '" + path + "' as " + ext + ": its header is inconsistent (" + e.what () + ")";
    }
  }
  if (problem.empty ())
    return (true);
  error = problem;
  return (false);
}
