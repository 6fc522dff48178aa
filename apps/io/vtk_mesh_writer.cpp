/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/vtk_mesh_writer.h"

#include <pcl/common/io.h>
#include <pcl/PCLPointField.h>

#include "io/atomic_file.h"
#include "io/field_values.h"
#include "io/point_fields.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

namespace {
const char*
vtkTypeOf (std::uint8_t datatype)
{
  return (fan_mesh_tools::typeNamesOf (datatype).vtk);
}

/** The field \a name of \a cloud with one value of a known type inside the point, or
 * null. */
const pcl::PCLPointField*
scalarField (const pcl::PCLPointCloud2& cloud, const std::string& name)
{
  for (const pcl::PCLPointField& field : cloud.fields)
    if (field.name == name && field.count <= 1 && vtkTypeOf (field.datatype) &&
        field.offset + pcl::getFieldSize (field.datatype) <= cloud.point_step)
      return (&field);
  return (nullptr);
}

/** Writes the file's sections in VTK's legacy layout: keywords as text, each data
 * block's values as text (a line per tuple) or big-endian bytes, followed by a line
 * break. */
class LegacyWriter {
public:
  LegacyWriter (std::ofstream& file, bool ascii) : file_ (file), ascii_ (ascii) {}

  void
  keyword (const std::string& line)
  {
    buffer_ += line;
    buffer_ += '\n';
  }

  /** One value of \a datatype stored at \a value; \a last ends the tuple. */
  void
  value (std::uint8_t datatype, const std::uint8_t* value, bool last)
  {
    if (ascii_) {
      fan_mesh_tools::appendValueText (datatype, value, buffer_);
      buffer_ += last ? '\n' : ' ';
    }
    else
      fan_mesh_tools::appendValueBytes (
          value, pcl::getFieldSize (datatype), true, buffer_);
    if (buffer_.size() > (1u << 20))
      flush();
  }

  /** \a v converted to \a datatype (float or double). */
  void
  real (std::uint8_t datatype, double v, bool last)
  {
    const auto single = static_cast<float> (v);
    value (datatype,
           datatype == pcl::PCLPointField::FLOAT64
               ? reinterpret_cast<const std::uint8_t*> (&v)
               : reinterpret_cast<const std::uint8_t*> (&single),
           last);
  }

  void
  index (std::int32_t v, bool last)
  {
    value (pcl::PCLPointField::INT32, reinterpret_cast<const std::uint8_t*> (&v), last);
  }

  /** The end of a binary data block. */
  void
  endBlock ()
  {
    if (!ascii_)
      buffer_ += '\n';
  }

  void
  flush ()
  {
    file_.write (buffer_.data(), static_cast<std::streamsize> (buffer_.size()));
    buffer_.clear();
  }

private:
  std::ofstream& file_;
  bool ascii_;
  std::string buffer_;
};

bool
isReal (const pcl::PCLPointField* f)
{
  return (f && (f->datatype == pcl::PCLPointField::FLOAT32 ||
                f->datatype == pcl::PCLPointField::FLOAT64));
}

/** Where the file's parts come from in a cloud: x, y, z as the points; colour and
 * normals as the attributes PCL's VTK reader takes; every other field as a FIELD array.
 */
struct Layout {
  const pcl::PCLPointField* xyz[3] = {nullptr, nullptr, nullptr};
  const pcl::PCLPointField* colour = nullptr;
  const pcl::PCLPointField* normal[3] = {nullptr, nullptr, nullptr};
  bool has_normals = false;
  std::vector<const pcl::PCLPointField*> others;
};

/** The layout of \a cloud; false with \a error when it has no float or double x, y, z
 * or a field of an unknown type or outside the point. */
bool
layoutOf (const pcl::PCLPointCloud2& cloud, Layout& layout, std::string& error)
{
  for (int a = 0; a < 3; ++a)
    layout.xyz[a] = scalarField (cloud, std::string (1, static_cast<char> ('x' + a)));
  if (!isReal (layout.xyz[0]) || !isReal (layout.xyz[1]) || !isReal (layout.xyz[2])) {
    error = "the mesh has no float or double x, y, z for each point";
    return (false);
  }
  layout.colour = scalarField (cloud, "rgba");
  if (!layout.colour || pcl::getFieldSize (layout.colour->datatype) != 4)
    layout.colour = scalarField (cloud, "rgb");
  if (layout.colour && pcl::getFieldSize (layout.colour->datatype) != 4)
    layout.colour = nullptr;
  const char* normal_names[3] = {"normal_x", "normal_y", "normal_z"};
  for (int a = 0; a < 3; ++a)
    layout.normal[a] = scalarField (cloud, normal_names[a]);
  layout.has_normals = isReal (layout.normal[0]) && isReal (layout.normal[1]) &&
                       isReal (layout.normal[2]);
  for (const pcl::PCLPointField& field : cloud.fields) {
    const bool taken = field.name == "x" || field.name == "y" || field.name == "z" ||
                       &field == layout.colour ||
                       (layout.has_normals &&
                        (&field == layout.normal[0] || &field == layout.normal[1] ||
                         &field == layout.normal[2]));
    if (taken || field.name == "_" || field.name.empty())
      continue;
    const std::size_t count = field.count == 0 ? 1 : field.count;
    if (!vtkTypeOf (field.datatype) ||
        field.offset + count * pcl::getFieldSize (field.datatype) > cloud.point_step) {
      error =
          "field '" + field.name + "' has an unknown type or lies outside the point";
      return (false);
    }
    layout.others.push_back (&field);
  }
  return (true);
}

/** Whether text can hold every float and double value \a layout writes: VTK's legacy
 * reader stops at "nan" and "inf" (it reads values with operator>>), so a text file
 * with one would not load. */
bool
textHolds (const pcl::PCLPointCloud2& cloud, const Layout& layout, std::string& error)
{
  std::vector<const pcl::PCLPointField*> reals (layout.xyz, layout.xyz + 3);
  if (layout.has_normals)
    reals.insert (reals.end(), layout.normal, layout.normal + 3);
  for (const pcl::PCLPointField* field : layout.others)
    if (isReal (field))
      reals.push_back (field);
  const std::size_t n = static_cast<std::size_t> (cloud.width) * cloud.height;
  for (const pcl::PCLPointField* field : reals) {
    const std::size_t count = field->count == 0 ? 1 : field->count,
                      size = pcl::getFieldSize (field->datatype);
    for (std::size_t c = 0; c < count; ++c) {
      pcl::PCLPointField component = *field;
      component.offset = static_cast<pcl::uindex_t> (field->offset + c * size);
      for (std::size_t i = 0; i < n && (i + 1) * cloud.point_step <= cloud.data.size();
           ++i)
        if (!std::isfinite (fan_mesh_tools::realAt (cloud, component, i))) {
          error = "point " + std::to_string (i) + " has a non-finite '" + field->name +
                  "', which text VTK cannot hold (VTK's reader stops at it): write "
                  "binary VTK (no -ascii) or PLY";
          return (false);
        }
    }
  }
  return (true);
}

/** \a name as VTK's legacy files spell it: bytes outside '!' to '~', and '%', as %XX.
 */
std::string
encodedName (const std::string& name)
{
  std::string out;
  for (const char c : name) {
    const auto byte = static_cast<unsigned char> (c);
    if (byte <= ' ' || byte > '~' || byte == '%') {
      char code[4];
      std::snprintf (code, sizeof (code), "%%%02X", byte);
      out += code;
    }
    else
      out += c;
  }
  return (out);
}
} // namespace

bool
fan_mesh_tools::checkVtkFields (const pcl::PCLPointCloud2& cloud,
                                bool ascii,
                                std::string& error)
{
  Layout layout;
  return (layoutOf (cloud, layout, error) &&
          (!ascii || textHolds (cloud, layout, error)));
}

bool
fan_mesh_tools::writeVtkMesh (const std::string& path,
                              const pcl::PolygonMesh& mesh,
                              bool ascii,
                              std::string& error)
{
  const pcl::PCLPointCloud2& cloud = mesh.cloud;
  const std::size_t n = static_cast<std::size_t> (cloud.width) * cloud.height;
  Layout layout;
  if (!layoutOf (cloud, layout, error))
    return (false);
  if (cloud.data.size() < n * cloud.point_step ||
      n > static_cast<std::size_t> (std::numeric_limits<std::int32_t>::max())) {
    error = "the mesh's cloud holds less data than its size says, or too many points";
    return (false);
  }
  std::size_t polygon_values = 0;
  for (const pcl::Vertices& polygon : mesh.polygons) {
    polygon_values += polygon.vertices.size() + 1;
    for (const auto v : polygon.vertices)
      if (static_cast<std::size_t> (v) >= n) {
        error = "a polygon names a vertex the cloud does not hold";
        return (false);
      }
  }
  if (polygon_values >
      static_cast<std::size_t> (std::numeric_limits<std::int32_t>::max())) {
    error = "the mesh has too many polygons for a VTK file";
    return (false);
  }
  if (ascii && !textHolds (cloud, layout, error))
    return (false);

  std::ofstream file (path, std::ios::binary);
  LegacyWriter out (file, ascii);
  const auto pointAt = [&] (std::size_t i) {
    return (cloud.data.data() + i * cloud.point_step);
  };
  const auto realType = [] (const pcl::PCLPointField* const f[3]) {
    const bool doubles = f[0]->datatype == pcl::PCLPointField::FLOAT64 ||
                         f[1]->datatype == pcl::PCLPointField::FLOAT64 ||
                         f[2]->datatype == pcl::PCLPointField::FLOAT64;
    return (doubles ? pcl::PCLPointField::FLOAT64 : pcl::PCLPointField::FLOAT32);
  };
  const auto writeTriples = [&] (const pcl::PCLPointField* const f[3]) {
    const std::uint8_t type = realType (f);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        out.real (type, fan_mesh_tools::realAt (cloud, *f[a], i), a == 2);
    out.endBlock();
  };
  out.keyword (std::string ("# vtk DataFile Version 3.0\npcl_fan_mesh\n") +
               (ascii ? "ASCII" : "BINARY") + "\nDATASET POLYDATA");
  out.keyword ("POINTS " + std::to_string (n) + ' ' +
               vtkTypeOf (realType (layout.xyz)));
  writeTriples (layout.xyz);
  if (!mesh.polygons.empty()) {
    out.keyword ("POLYGONS " + std::to_string (mesh.polygons.size()) + ' ' +
                 std::to_string (polygon_values));
    for (const pcl::Vertices& polygon : mesh.polygons) {
      out.index (static_cast<std::int32_t> (polygon.vertices.size()),
                 polygon.vertices.empty());
      for (std::size_t c = 0; c < polygon.vertices.size(); ++c)
        out.index (static_cast<std::int32_t> (polygon.vertices[c]),
                   c + 1 == polygon.vertices.size());
    }
    out.endBlock();
  }
  if (n > 0 && (layout.colour || layout.has_normals || !layout.others.empty()))
    out.keyword ("POINT_DATA " + std::to_string (n));
  if (n > 0 && layout.colour) {
    // Text colour scalars are fractions of 255, binary ones bytes; red, green, blue
    // (alpha) in a packed rgb(a): bits 16, 8, 0 (24).
    const int channels = layout.colour->name == "rgba" ? 4 : 3;
    out.keyword ("COLOR_SCALARS Colors " + std::to_string (channels));
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t packed;
      std::memcpy (&packed, pointAt (i) + layout.colour->offset, sizeof (packed));
      for (int c = 0; c < channels; ++c) {
        const auto byte =
            static_cast<std::uint8_t> ((packed >> (c == 3 ? 24 : 16 - 8 * c)) & 0xff);
        if (ascii)
          out.real (pcl::PCLPointField::FLOAT32, byte / 255.0, c + 1 == channels);
        else
          out.value (pcl::PCLPointField::UINT8, &byte, c + 1 == channels);
      }
    }
    out.endBlock();
  }
  if (n > 0 && layout.has_normals) {
    out.keyword (std::string ("NORMALS Normals ") +
                 vtkTypeOf (realType (layout.normal)));
    writeTriples (layout.normal);
  }
  if (n > 0 && !layout.others.empty()) {
    out.keyword ("FIELD FieldData " + std::to_string (layout.others.size()));
    for (const pcl::PCLPointField* field : layout.others) {
      const std::size_t count = field->count == 0 ? 1 : field->count;
      const std::size_t size = pcl::getFieldSize (field->datatype);
      out.keyword (encodedName (field->name) + ' ' + std::to_string (count) + ' ' +
                   std::to_string (n) + ' ' + vtkTypeOf (field->datatype));
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < count; ++c)
          out.value (
              field->datatype, pointAt (i) + field->offset + c * size, c + 1 == count);
      out.endBlock();
    }
  }
  out.flush();
  file.close();
  if (!file) {
    error = writeFailure();
    return (false);
  }
  return (true);
}
