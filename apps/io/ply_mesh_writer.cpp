/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/ply_mesh_writer.h"

#include <pcl/common/io.h>
#include <pcl/PCLPointField.h>

#include "io/atomic_file.h"
#include "io/field_values.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

namespace {
/** One PLY vertex property: where its value lies in a point and how to write it. */
struct Property {
  std::string name;
  std::string ply_type;
  std::uint8_t datatype; // pcl::PCLPointField type of the stored value
  std::size_t offset;    // in the point
  int colour_shift =
      -1; // >= 0: one byte (red 16, green 8, blue 0, alpha 24) of a packed rgb(a)
};

/** The properties of \a cloud's fields; false when a field has an unknown type or lies
 * outside the point. */
bool
propertiesOf (const pcl::PCLPointCloud2& cloud,
              std::vector<Property>& properties,
              std::string& error)
{
  for (const pcl::PCLPointField& field : cloud.fields) {
    if (field.name == "_")
      continue;
    const char* type = fan_mesh_tools::typeNamesOf (field.datatype).ply;
    const std::size_t count = field.count == 0 ? 1 : field.count;
    const std::size_t size = type ? pcl::getFieldSize (field.datatype) : 0;
    if (field.datatype == pcl::PCLPointField::INT64 ||
        field.datatype == pcl::PCLPointField::UINT64) {
      error = "field '" + field.name +
              "' holds 64-bit integers, which PLY has no type for (a .vtk output keeps "
              "them)";
      return (false);
    }
    if (!type || field.offset + count * size > cloud.point_step) {
      error =
          "field '" + field.name + "' has an unknown type or lies outside the point";
      return (false);
    }
    if ((field.name == "rgb" || field.name == "rgba") && count == 1 && size == 4) {
      for (const auto& [name, shift] : {std::make_pair ("red", 16),
                                        std::make_pair ("green", 8),
                                        std::make_pair ("blue", 0)})
        properties.push_back (
            {name, "uchar", pcl::PCLPointField::UINT32, field.offset, shift});
      if (field.name == "rgba")
        properties.push_back (
            {"alpha", "uchar", pcl::PCLPointField::UINT32, field.offset, 24});
      continue;
    }
    std::string name = field.name;
    if (name == "normal_x" || name == "normal_y" || name == "normal_z")
      name = "n" + name.substr (7);
    for (std::size_t c = 0; c < count; ++c)
      properties.push_back ({count == 1 ? name : name + "_" + std::to_string (c),
                             type,
                             field.datatype,
                             field.offset + c * size});
  }
  return (true);
}

/** Appends one property of a point: its raw bytes, or its text and a space. */
void
appendProperty (const Property& p,
                const std::uint8_t* point,
                bool ascii,
                std::string& out)
{
  if (p.colour_shift >= 0) {
    std::uint32_t packed;
    std::memcpy (&packed, point + p.offset, sizeof (packed));
    const auto byte = static_cast<std::uint8_t> ((packed >> p.colour_shift) & 0xff);
    if (ascii)
      out += std::to_string (byte) + ' ';
    else
      out.push_back (static_cast<char> (byte));
    return;
  }
  if (!ascii) {
    fan_mesh_tools::appendValueBytes (
        point + p.offset, pcl::getFieldSize (p.datatype), false, out);
    return;
  }
  fan_mesh_tools::appendValueText (p.datatype, point + p.offset, out);
  out += ' ';
}

void
appendFace (const pcl::Vertices& polygon, bool ascii, std::string& out)
{
  if (ascii) {
    out += std::to_string (polygon.vertices.size());
    for (const auto v : polygon.vertices)
      out += ' ' + std::to_string (v);
    out += '\n';
    return;
  }
  out.push_back (static_cast<char> (polygon.vertices.size()));
  for (const auto v : polygon.vertices) {
    const auto index = static_cast<std::int32_t> (v);
    out.append (reinterpret_cast<const char*> (&index), sizeof (index));
  }
}
} // namespace

bool
fan_mesh_tools::checkPlyFields (const pcl::PCLPointCloud2& cloud, std::string& error)
{
  std::vector<Property> properties;
  return (propertiesOf (cloud, properties, error));
}

bool
fan_mesh_tools::writePlyMesh (const std::string& path,
                              const pcl::PolygonMesh& mesh,
                              bool ascii,
                              std::string& error)
{
  const pcl::PCLPointCloud2& cloud = mesh.cloud;
  const std::size_t n = static_cast<std::size_t> (cloud.width) * cloud.height;
  std::vector<Property> properties;
  if (!propertiesOf (cloud, properties, error))
    return (false);
  if (properties.empty()) {
    error = "the mesh's cloud has no field";
    return (false);
  }
  if (cloud.data.size() < n * cloud.point_step ||
      n > static_cast<std::size_t> (std::numeric_limits<std::int32_t>::max())) {
    error = "the mesh's cloud holds less data than its size says, or too many points";
    return (false);
  }
  for (const pcl::Vertices& polygon : mesh.polygons)
    for (const auto v : polygon.vertices)
      if (static_cast<std::size_t> (v) >= n || polygon.vertices.size() > 255) {
        error = "a polygon names a vertex the cloud does not hold, or has more than "
                "255 corners";
        return (false);
      }

  std::ofstream file (path, std::ios::binary);
  file << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian")
       << " 1.0\ncomment pcl_fan_mesh\n"
       << "element vertex " << n << '\n';
  for (const Property& p : properties)
    file << "property " << p.ply_type << ' ' << p.name << '\n';
  file << "element face " << mesh.polygons.size()
       << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string buffer;
  const auto flush = [&] (bool always) {
    if (always || buffer.size() > (1u << 20)) {
      file.write (buffer.data(), static_cast<std::streamsize> (buffer.size()));
      buffer.clear();
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* point = cloud.data.data() + i * cloud.point_step;
    for (const Property& p : properties)
      appendProperty (p, point, ascii, buffer);
    if (ascii)
      buffer.back() = '\n';
    flush (false);
  }
  for (const pcl::Vertices& polygon : mesh.polygons) {
    appendFace (polygon, ascii, buffer);
    flush (false);
  }
  flush (true);
  file.close();
  if (!file) {
    error = writeFailure();
    return (false);
  }
  return (true);
}
