/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/mesh_io.h"

#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/surface/fan_mesh/cloud_positions.h>
#include <pcl/PCLPointField.h>

#include "io/obj_writer.h"
#include "io/ply_mesh_writer.h"
#include "io/quiet_pcl.h"
#include "io/stl_writer.h"
#include "io/vtk_mesh_writer.h"
#include "io/xyz_reader.h"
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <system_error>

bool
fan_mesh_tools::loadCloud (const std::string& path,
                           pcl::PCLPointCloud2& blob,
                           pcl::PointCloud<pcl::PointXYZ>& cloud,
                           std::string& error,
                           Eigen::Vector3d* origin)
{
  if (origin)
    origin->setZero();
  cloud.clear();
  blob = pcl::PCLPointCloud2();
  std::error_code ec;
  if (!std::filesystem::is_regular_file (path, ec) ||
      access (path.c_str(), R_OK) != 0) {
    error = "cannot read '" + path + "': no such readable file";
    return (false);
  }
  const std::string ext = extensionOf (path);
  if (ext != "pcd" && ext != "ply" && ext != "obj" && ext != "xyz" && ext != "txt") {
    error = "unsupported input extension '." + ext + "' (use .pcd, .ply, .obj or .xyz)";
    return (false);
  }
  if (!checkCloudFile (path, error))
    return (false);
  int result = -1;
  const QuietPcl quiet;
  // The sensor's pose: a PCD's VIEWPOINT, a PLY's camera element (PCL's readers leave
  // the identity when there is none).
  Eigen::Vector4f sensor_origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf sensor_orientation = Eigen::Quaternionf::Identity();
  try {
    if (ext == "pcd")
      result = pcl::io::loadPCDFile (path, blob, sensor_origin, sensor_orientation);
    else if (ext == "ply")
      result = pcl::io::loadPLYFile (path, blob, sensor_origin, sensor_orientation);
    else if (ext == "obj") {
      result = pcl::io::loadOBJFile (path, blob);
      if (result >= 0)
        keepObjVerticesDouble (path, blob);
    }
    else {
      result = loadXyzText (path, blob, error) ? 0 : -1;
    }
  }
  catch (const std::exception&
             e) // PCL's readers throw on some broken files (a length, an allocation)
  {
    result = -1;
    error = e.what();
  }
  if (result < 0) {
    error =
        "cannot parse '" + path + "' as " + ext + (error.empty() ? "" : ": " + error);
    return (false);
  }
  const std::size_t size = static_cast<std::size_t> (blob.width) * blob.height;
  const std::vector<Eigen::Vector3f> positions = pcl::fan_mesh::positionsOf (blob);
  const bool has_xyz = pcl::getFieldIndex (blob, "x") >= 0 &&
                       pcl::getFieldIndex (blob, "y") >= 0 &&
                       pcl::getFieldIndex (blob, "z") >= 0;
  const auto known_type = [&] (const char* name) {
    const int at = pcl::getFieldIndex (blob, name);
    return (at >= 0 && blob.fields[at].datatype >= pcl::PCLPointField::INT8 &&
            blob.fields[at].datatype <= pcl::PCLPointField::FLOAT64);
  };
  if (has_xyz && !(known_type ("x") && known_type ("y") && known_type ("z"))) {
    error = "'" + path + "' has x, y, z fields of an unknown type";
    return (false);
  }
  for (const char* axis : {"x", "y", "z"}) {
    const int at = pcl::getFieldIndex (blob, axis);
    if (at >= 0 && blob.fields[at].count != 1) {
      error = "'" + path + "' has a field " + axis + " of " +
              std::to_string (blob.fields[at].count) +
              " values a point (COUNT): x, y and z must hold one each";
      return (false);
    }
  }
  if (!has_xyz || positions.size() != size) {
    error = "'" + path + "' has no x, y, z fields" +
            (has_xyz ? " for each of its points" : "");
    return (false);
  }
  cloud.clear();
  cloud.reserve (size);
  for (const Eigen::Vector3f& p : positions)
    cloud.push_back (pcl::PointXYZ (p.x(), p.y(), p.z()));
  // Double axes relative to axisOrigin of their finite points' values, subtracted in
  // double.
  const pcl::PCLPointField* xyz[3] = {
      realField (blob, "x"), realField (blob, "y"), realField (blob, "z")};
  std::vector<double> values;
  if (origin && blob.data.size() >= size * blob.point_step)
    for (int a = 0; a < 3; ++a) {
      if (!xyz[a] || xyz[a]->datatype != pcl::PCLPointField::FLOAT64)
        continue;
      values.clear();
      for (std::size_t i = 0; i < size; ++i)
        if (pcl::isFinite (cloud[i]))
          values.push_back (realAt (blob, *xyz[a], i));
      if (values.empty())
        break;
      const double start = axisOrigin (values);
      (*origin)[a] = start;
      for (std::size_t i = 0; i < size; ++i)
        cloud[i].data[a] = static_cast<float> (realAt (blob, *xyz[a], i) - start);
    }
  // An organized cloud (a range image) keeps its layout.
  cloud.width = blob.width;
  cloud.height = blob.height;
  cloud.is_dense =
      std::all_of (cloud.begin(), cloud.end(), [] (const pcl::PointXYZ& p) {
        return (pcl::isFinite (p));
      });
  cloud.sensor_orientation_ = sensor_orientation;
  cloud.sensor_origin_ = sensor_origin;
  if (origin) // in the coordinates of the cloud, relative to the origin
    for (int a = 0; a < 3; ++a)
      cloud.sensor_origin_[a] =
          static_cast<float> (static_cast<double> (sensor_origin[a]) - (*origin)[a]);
  cloud.sensor_origin_[3] = 0.0f;
  return (true);
}

bool
fan_mesh_tools::loadCloud (const std::string& path,
                           pcl::PointCloud<pcl::PointXYZ>& cloud,
                           std::string& error)
{
  pcl::PCLPointCloud2 blob;
  return (loadCloud (path, blob, cloud, error));
}

bool
fan_mesh_tools::loadMesh (const std::string& path,
                          pcl::PolygonMesh& mesh,
                          std::string& error)
{
  std::error_code ec;
  if (!std::filesystem::is_regular_file (path, ec)) {
    error = "'" + path + "' is not a file";
    return (false);
  }
  if (!checkCloudFile (path, error))
    return (false);
  try {
    QuietPcl quiet;
    if (pcl::io::loadPLYFile (path, mesh) >= 0)
      return (true);
  }
  catch (const std::exception&) // PCL's reader throws on some broken files
  {
  }
  error = "cannot read '" + path + "' as a PLY mesh";
  return (false);
}

bool
fan_mesh_tools::saveMesh (const std::string& path,
                          const pcl::PolygonMesh& mesh,
                          bool ascii,
                          std::string& error)
{
  const std::string ext = extensionOf (path);
  if (ext != "ply" && ext != "vtk" && ext != "obj" && ext != "stl") {
    error =
        "unsupported output extension '." + ext + "' (use .ply, .vtk, .obj or .stl)";
    return (false);
  }
  const QuietPcl quiet;
  return (writeAtomically (
      path,
      [&] (const std::string& temporary, std::string& detail) {
        if (ext == "ply")
          return (writePlyMesh (temporary, mesh, ascii, detail));
        if (ext == "obj")
          return (writeObjMesh (temporary, mesh, detail));
        if (ext == "vtk")
          return (writeVtkMesh (temporary, mesh, ascii, detail));
        return (writeStlMesh (temporary, mesh, ascii, detail));
      },
      error));
}

bool
fan_mesh_tools::checkMeshFields (const std::string& path,
                                 const pcl::PCLPointCloud2& cloud,
                                 bool ascii,
                                 std::string& error)
{
  const std::string ext = extensionOf (path);
  std::string detail;
  const bool writable = ext == "ply"   ? checkPlyFields (cloud, detail)
                        : ext == "vtk" ? checkVtkFields (cloud, ascii, detail)
                                       : true;
  if (!writable)
    error = "cannot write '" + path + "': " + detail;
  return (writable);
}
