/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/cloud_headers.h"

#include <algorithm>
#include <sstream>

namespace {
/** A header line may be this long (comments included), a header this long in all. */
constexpr std::size_t max_header_line = std::size_t (1) << 20;
constexpr std::uintmax_t max_header = std::uintmax_t (64) << 20;

/** The lines of a header, read up to a limit: a binary file that is no PCD or PLY, or a
 * header without an end, is not read to its end. */
class HeaderLines {
public:
  explicit HeaderLines (std::istream& in) : in_ (in) {}

  /** The next line without its end of line (\n or \r\n); false at the end of the file,
   * past the header's limit or when the line runs past its limit (tooLong ()). */
  bool
  next (std::string& line)
  {
    line.clear();
    if (offset_ >= max_header)
      return (false);
    for (int c; (c = in_.get()) != std::char_traits<char>::eof();) {
      ++offset_;
      if (c == '\n') {
        if (!line.empty() && line.back() == '\r')
          line.pop_back();
        ++count_;
        return (true);
      }
      if (line.size() >= max_header_line) {
        too_long_ = true;
        return (false);
      }
      line.push_back (static_cast<char> (c));
    }
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    count_ += !line.empty();
    return (!line.empty());
  }

  /** Whether reading stopped at a line longer than the limit. */
  bool
  tooLong () const
  {
    return (too_long_);
  }

  /** The error of a header whose end was not found: \a missing, or the line that was
   * too long. */
  std::string
  endMissing (const std::string& missing) const
  {
    return (too_long_ ? "a header line is longer than 1 MiB" : missing);
  }

  std::size_t
  count () const
  {
    return (count_);
  }

  std::uintmax_t
  offset () const
  {
    return (offset_);
  }

private:
  std::istream& in_;
  std::size_t count_ = 0;
  std::uintmax_t offset_ = 0;
  bool too_long_ = false;
};

std::vector<std::string>
wordsOf (const std::string& line)
{
  std::istringstream in (line);
  std::vector<std::string> words;
  for (std::string word; in >> word;)
    words.push_back (word);
  return (words);
}
} // namespace

bool
fan_mesh_tools::wholeNumber (const std::string& text, std::size_t& value)
{
  if (text.empty() || text.size() > 19 ||
      text.find_first_not_of ("0123456789") != std::string::npos)
    return (false);
  value = std::stoull (text);
  return (true);
}

std::size_t
fan_mesh_tools::plyTypeSize (const std::string& type)
{
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8")
    return (1);
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
    return (2);
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" ||
      type == "float" || type == "float32")
    return (4);
  if (type == "double" || type == "float64")
    return (8);
  return (0);
}

bool
fan_mesh_tools::readPcdHeader (std::istream& in, PcdHeader& header, std::string& error)
{
  header = PcdHeader();
  HeaderLines lines (in);
  std::vector<std::string> names, sizes, types, counts;
  bool data_seen = false;
  int layout_line = -1; // FIELDS, SIZE, TYPE, COUNT: the last of them read
  bool width_seen = false, height_seen = false;
  for (std::string line; !data_seen && lines.next (line);) {
    const std::vector<std::string> words = wordsOf (line);
    if (words.empty())
      continue;
    const std::string& key = words[0];
    const std::vector<std::string> values (words.begin() + 1, words.end());
    // PCL's reader counts a line's values split at blanks, tabs and carriage returns,
    // but reads them as a stream, which splits at vertical tabs and form feeds too.
    if (key[0] != '#' && line.find_first_of ("\v\f") != std::string::npos) {
      error = "the header line has a vertical tab or a form feed: '" + line + "'";
      return (false);
    }
    // PCL's reader lays the fields out line by line (SIZE sets the offsets, COUNT
    // widens them by SIZE's values): in another order, or twice, it lays out fewer
    // bytes than it writes.
    const int layout = key == "FIELDS" || key == "COLUMNS" ? 0
                       : key == "SIZE"                     ? 1
                       : key == "TYPE"                     ? 2
                       : key == "COUNT"                    ? 3
                                                           : -1;
    if (layout >= 0 && layout <= layout_line) {
      error = "the header's FIELDS, SIZE, TYPE and COUNT lines must come once each, in "
              "that order: '" +
              line + "'";
      return (false);
    }
    // It sizes the data at POINTS, and the rows at WIDTH, by the layout so far.
    if (layout >= 0 && (width_seen || header.has_points)) {
      error = "the header's FIELDS, SIZE, TYPE and COUNT lines must come before WIDTH "
              "and POINTS: '" +
              line + "'";
      return (false);
    }
    layout_line = std::max (layout_line, layout);
    if (key == "FIELDS" || key == "COLUMNS")
      names = values;
    else if (key == "SIZE")
      sizes = values;
    else if (key == "TYPE")
      types = values;
    else if (key == "COUNT")
      counts = values;
    else if (key == "DATA") {
      header.data = values.empty() ? std::string() : values[0];
      data_seen = true;
    }
    else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      std::size_t& value = key == "WIDTH"    ? header.width
                           : key == "HEIGHT" ? header.height
                                             : header.points;
      if (values.size() != 1 || !wholeNumber (values[0], value)) {
        error = key + " is not a whole number: '" + line + "'";
        return (false);
      }
      // PCL's reader allocates the data at each POINTS line.
      const bool repeated = key == "WIDTH"    ? width_seen
                            : key == "HEIGHT" ? height_seen
                                              : header.has_points;
      if (repeated) {
        error = "the header gives " + key + " twice: '" + line + "'";
        return (false);
      }
      height_seen = height_seen || key == "HEIGHT";
      header.has_points = header.has_points || key == "POINTS";
      width_seen = width_seen || key == "WIDTH";
    }
    else if (key != "VERSION" && key != "VIEWPOINT" && key[0] != '#') {
      // PCL's reader ends the header at such a line, and would read the rest as data
      // by a header other than this one.
      error = "the header has a line PCL does not read before DATA: '" + line + "'";
      return (false);
    }
  }
  header.lines = lines.count();
  header.data_offset = lines.offset();
  if (!data_seen) {
    error = lines.endMissing ("not a PCD file (no DATA line)");
    return (false);
  }
  // PCL's reader takes WIDTH for POINTS when neither WIDTH nor HEIGHT is given.
  if (header.has_points && width_seen &&
      header.width * header.height != header.points) {
    error = "WIDTH x HEIGHT (" + std::to_string (header.width) + " x " +
            std::to_string (header.height) + ") is not POINTS (" +
            std::to_string (header.points) + ")";
    return (false);
  }
  if (header.data != "ascii" && header.data != "binary" &&
      header.data != "binary_compressed") {
    error = "DATA '" + header.data +
            "' is no format: use ascii, binary or binary_compressed";
    return (false);
  }
  if (counts.empty())
    counts.assign (sizes.size(), "1");
  for (std::size_t f = 0; f < sizes.size() && f < counts.size(); ++f) {
    PcdHeader::Field field;
    field.name = f < names.size() ? names[f] : std::string();
    field.type = f < types.size() ? types[f] : std::string();
    const std::string of =
        field.name.empty() ? std::string() : " of field '" + field.name + "'";
    if (!wholeNumber (sizes[f], field.size) || !wholeNumber (counts[f], field.count) ||
        field.size == 0 || field.size > 8 || field.count == 0 || field.count > 65536) {
      error = "unusable SIZE or COUNT" + of;
      return (false);
    }
    // The types the PCD format has (PCL's reader also takes "f", "FF" ... as F).
    const bool sized =
        field.type == "F" ? field.size == 4 || field.size == 8
        : field.type == "I" || field.type == "U"
            ? field.size == 1 || field.size == 2 || field.size == 4 || field.size == 8
            : false;
    // With no TYPE line PCL's reader takes every field for a 4-byte float, and its
    // ASCII reader writes 4 bytes into a field of SIZE 1 or 2, past the last point.
    if (types.empty() && field.size != 4) {
      error = "no TYPE line, so PCL reads every field as a 4-byte float, but SIZE is " +
              sizes[f] + of;
      return (false);
    }
    if (f < types.size() && !sized) {
      error = "unusable TYPE '" + field.type + "' of SIZE " + sizes[f] + of +
              " (F of 4 or 8 bytes, I or U of 1, 2, 4 or 8)";
      return (false);
    }
    field.offset = header.point_step;
    header.point_step += field.size * field.count;
    header.values += field.count;
    header.fields.push_back (field);
  }
  if (header.point_step == 0 || sizes.size() != counts.size()) {
    error = "not a PCD file (no usable SIZE and COUNT lines)";
    return (false);
  }
  header.named = names.size() == sizes.size() && types.size() == sizes.size();
  return (true);
}

bool
fan_mesh_tools::readPlyHeader (std::istream& in, PlyHeader& header, std::string& error)
{
  header = PlyHeader();
  HeaderLines lines (in);
  for (std::string line; lines.next (line);) {
    const std::vector<std::string> words = wordsOf (line);
    if (words.empty())
      continue;
    const std::string& keyword = words[0];
    if (keyword == "end_header") {
      header.lines = lines.count();
      header.data_offset = lines.offset();
      return (true);
    }
    if (keyword == "format") {
      header.format_line = line;
      header.format.assign (words.begin() + 1, words.end());
    }
    else if (keyword == "element") {
      PlyHeader::Element element;
      element.name = words.size() > 1 ? words[1] : std::string();
      const std::string count = words.size() > 2 ? words[2] : std::string();
      if (!wholeNumber (count, element.count)) {
        error = "element '" + element.name + "' has an unusable count '" + count + "'";
        return (false);
      }
      header.elements.push_back (element);
    }
    else if (keyword == "property" && !header.elements.empty()) {
      PlyHeader::Property property;
      property.line = line;
      property.list = words.size() > 1 && words[1] == "list";
      property.well_formed = words.size() == (property.list ? 5u : 3u);
      property.type = words.size() > (property.list ? 3u : 1u)
                          ? words[property.list ? 3 : 1]
                          : std::string();
      property.name = words.back();
      header.elements.back().properties.push_back (property);
    }
  }
  error = lines.endMissing ("not a PLY file (no end_header)");
  return (false);
}
