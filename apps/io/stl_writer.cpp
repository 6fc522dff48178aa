/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/stl_writer.h"

#include <pcl/common/io.h>
#include <pcl/io/vtk_lib_io.h>

#include <vtkObject.h>

#include "io/atomic_file.h"
#include "io/point_fields.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace {
/** \a mesh with double x, y, z turned into float (PCL's STL writer reads them as
 * float); the other fields as they are. */
pcl::PolygonMesh
withFloatPositions (const pcl::PolygonMesh& mesh)
{
  const pcl::PCLPointCloud2& in = mesh.cloud;
  pcl::PolygonMesh out;
  out.header = mesh.header;
  out.polygons = mesh.polygons;
  pcl::PCLPointCloud2& blob = out.cloud;
  blob.header = in.header;
  blob.width = in.width;
  blob.height = in.height;
  blob.is_bigendian = in.is_bigendian;
  blob.is_dense = in.is_dense;
  std::vector<bool> narrowed;
  for (const pcl::PCLPointField& field : in.fields) {
    pcl::PCLPointField copy = field;
    const bool narrow = (field.name == "x" || field.name == "y" || field.name == "z") &&
                        field.datatype == pcl::PCLPointField::FLOAT64 &&
                        field.count == 1;
    copy.datatype = narrow ? static_cast<std::uint8_t> (pcl::PCLPointField::FLOAT32)
                           : field.datatype;
    copy.offset = blob.point_step;
    blob.point_step += static_cast<std::uint32_t> (
        pcl::getFieldSize (copy.datatype) * std::max<std::uint32_t> (copy.count, 1));
    blob.fields.push_back (copy);
    narrowed.push_back (narrow);
  }
  const std::size_t n = static_cast<std::size_t> (in.width) * in.height;
  blob.row_step = blob.point_step * blob.width;
  blob.data.assign (n * blob.point_step, 0);
  for (std::size_t i = 0; i < n && (i + 1) * in.point_step <= in.data.size(); ++i)
    for (std::size_t f = 0; f < in.fields.size(); ++f) {
      const std::uint8_t* from =
          in.data.data() + i * in.point_step + in.fields[f].offset;
      std::uint8_t* to = blob.data.data() + i * blob.point_step + blob.fields[f].offset;
      if (narrowed[f]) {
        const float value =
            static_cast<float> (fan_mesh_tools::realAt (in, in.fields[f], i));
        std::memcpy (to, &value, sizeof (value));
      }
      else
        std::memcpy (to,
                     from,
                     pcl::getFieldSize (in.fields[f].datatype) *
                         std::max<std::uint32_t> (in.fields[f].count, 1));
    }
  return (out);
}

/** Silences VTK's own error output (its writers log failures to stderr) while a writer
 * runs. */
class QuietVtk {
public:
  QuietVtk() : shown_ (vtkObject::GetGlobalWarningDisplay() != 0)
  {
    vtkObject::GlobalWarningDisplayOff();
  }
  ~QuietVtk() { vtkObject::SetGlobalWarningDisplay (shown_ ? 1 : 0); }
  QuietVtk (const QuietVtk&) = delete;
  QuietVtk&
  operator= (const QuietVtk&) = delete;

private:
  bool shown_;
};
} // namespace

bool
fan_mesh_tools::writeStlMesh (const std::string& path,
                              const pcl::PolygonMesh& mesh,
                              bool ascii,
                              std::string& error)
{
  const QuietVtk quiet_vtk;
  const pcl::PCLPointField* x = realField (mesh.cloud, "x");
  const bool saved =
      x && x->datatype == pcl::PCLPointField::FLOAT64
          ? pcl::io::savePolygonFile (path, withFloatPositions (mesh), !ascii)
          : pcl::io::savePolygonFile (path, mesh, !ascii);
  if (!saved)
    error = writeFailure();
  return (saved);
}
