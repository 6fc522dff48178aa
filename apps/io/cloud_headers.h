/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The text headers of PCD and PLY cloud files, read once for all their users: the
 * checks before PCL's readers (header_checks) and the streamed reader of binary clouds
 * (cloud_stream).
 */

#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace fan_mesh_tools {
/** \brief \a text as a whole number (digits only: no sign, no spaces, at most 19 of
 * them), as a file header's count; false when it is none. */
bool
wholeNumber (const std::string& text, std::size_t& value);

/** \brief Bytes of a PLY scalar type ("float", "uint8" ...), 0 when it is none. */
std::size_t
plyTypeSize (const std::string& type);

/** \brief A PCD header, up to its DATA line. */
struct PcdHeader {
  /** \brief One field: FIELDS' name and TYPE's letter where those lines give them (""
   * where not). */
  struct Field {
    std::string name, type;
    std::size_t size = 0, count = 1;
    std::size_t offset = 0; ///< bytes before it in a point
  };

  std::vector<Field> fields; ///< one per SIZE value
  /// whether FIELDS and TYPE give each field (as many values as SIZE)
  bool named = false;
  std::size_t point_step = 0; ///< bytes of a point: the sum of size x count
  std::size_t values = 0;     ///< values of a point: the sum of the counts
  /// as given (HEIGHT 1 and POINTS 0 when absent)
  std::size_t width = 0, height = 1, points = 0;
  bool has_points = false; ///< whether a POINTS line is given
  std::string
      data; ///< DATA's word: "ascii", "binary", "binary_compressed" ... ("" when none)
  std::size_t lines = 0;          ///< header lines, DATA's included
  std::uintmax_t data_offset = 0; ///< bytes of the header, where the data begin

  /** \brief The points: POINTS, or WIDTH x HEIGHT without it. */
  inline std::size_t
  pointCount () const
  {
    return (has_points ? points : width * height);
  }
};

/** \brief Read the PCD header at the start of \a in, leaving \a in after its DATA line.
 * False with \a error when there is no DATA line, WIDTH, HEIGHT or POINTS is not a
 * whole number, a SIZE or COUNT is unusable (sizes 1 to 8 bytes, counts 1 to 65536;
 * COUNT defaults to 1 each), or SIZE and COUNT do not give the same number of fields.
 * FIELDS and TYPE are not checked (see named). */
bool
readPcdHeader (std::istream& in, PcdHeader& header, std::string& error);

/** \brief A PLY header, up to its end_header line. */
struct PlyHeader {
  struct Property {
    std::string line;       ///< the header line, for errors
    std::string type, name; ///< of a list: the type of its values
    bool list = false;
    /// "property TYPE NAME", or "property list COUNT_TYPE TYPE NAME"
    bool well_formed = false;
  };

  struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<Property> properties;
  };

  std::string format_line; ///< the format line ("" when none)
  std::vector<std::string>
      format; ///< its words after "format": the format and the version
  std::vector<Element> elements;
  std::size_t lines = 0;          ///< header lines, end_header's included
  std::uintmax_t data_offset = 0; ///< bytes of the header, where the data begin
};

/** \brief Read the PLY header at the start of \a in, leaving \a in after its end_header
 * line. False with \a error when there is no end_header line or an element's count is
 * not a whole number. Comments, obj_info lines and properties before the first element
 * are skipped. */
bool
readPlyHeader (std::istream& in, PlyHeader& header, std::string& error);
} // namespace fan_mesh_tools
