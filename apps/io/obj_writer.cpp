/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/obj_writer.h"

#include "io/atomic_file.h"
#include "io/point_fields.h"

#include <fstream>

bool
fan_mesh_tools::writeObjMesh (const std::string& path,
                              const pcl::PolygonMesh& mesh,
                              std::string& error)
{
  const pcl::PCLPointCloud2& blob = mesh.cloud;
  const pcl::PCLPointField* xyz[3] = {
      realField (blob, "x"), realField (blob, "y"), realField (blob, "z")};
  const std::size_t n = static_cast<std::size_t> (blob.width) * blob.height;
  if (!xyz[0] || !xyz[1] || !xyz[2] || blob.data.size() < n * blob.point_step) {
    error = "the mesh has no float or double x, y, z for each point";
    return (false);
  }
  const bool doubles = xyz[0]->datatype == pcl::PCLPointField::FLOAT64 ||
                       xyz[1]->datatype == pcl::PCLPointField::FLOAT64 ||
                       xyz[2]->datatype == pcl::PCLPointField::FLOAT64;
  std::ofstream out (path);
  out.precision (doubles ? 17 : 9);
  out << "# pcl_fan_mesh: " << n << " vertices, " << mesh.polygons.size() << " faces\n";
  for (std::size_t i = 0; i < n && out; ++i)
    out << "v " << realAt (blob, *xyz[0], i) << ' ' << realAt (blob, *xyz[1], i) << ' '
        << realAt (blob, *xyz[2], i) << '\n';
  for (std::size_t f = 0; f < mesh.polygons.size() && out; ++f) {
    out << 'f';
    for (const pcl::index_t v : mesh.polygons[f].vertices)
      out << ' ' << v + 1;
    out << '\n';
  }
  out.close();
  if (!out)
    error = writeFailure();
  return (static_cast<bool> (out));
}
