/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "mesh_io.h"
#include "ply_mesh_writer.h"

#include <pcl/surface/fan_mesh/cloud_positions.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/io/vtk_lib_io.h>
#include <pcl/common/point_tests.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace
{
  /** Silences PCL's console while a reader or writer runs: the tools report failures in one line of
    * their own, and PCL's readers print several (or warnings about fields they skip). */
  class QuietPcl
  {
    public:
      QuietPcl () : level_ (pcl::console::getVerbosityLevel ()) { pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS); }
      ~QuietPcl () { pcl::console::setVerbosityLevel (level_); }
      QuietPcl (const QuietPcl&) = delete;
      QuietPcl& operator= (const QuietPcl&) = delete;

    private:
      pcl::console::VERBOSITY_LEVEL level_;
  };

  bool
  loadXyzText (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error)
  {
    std::ifstream in (path);
    std::string line;
    std::size_t line_number = 0;
    while (std::getline (in, line))
    {
      ++line_number;
      if (line.empty () || line[0] == '#')
        continue;
      std::istringstream fields (line);
      pcl::PointXYZ p;
      if (!(fields >> p.x >> p.y >> p.z))
      {
        error = "line " + std::to_string (line_number) + " does not start with three numbers";
        return (false);
      }
      cloud.push_back (p);
    }
    return (true);
  }
} // namespace

std::string
fan_mesh_tools::extensionOf (const std::string& path)
{
  std::string ext = std::filesystem::path (path).extension ().string ();
  if (!ext.empty ())
    ext.erase (0, 1);
  std::transform (ext.begin (), ext.end (), ext.begin (), [] (unsigned char c) { return (std::tolower (c)); });
  return (ext);
}

bool
fan_mesh_tools::loadCloud (const std::string& path, pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointXYZ>& cloud,
                           std::string& error)
{
  cloud.clear ();
  blob = pcl::PCLPointCloud2 ();
  std::error_code ec;
  if (!std::filesystem::is_regular_file (path, ec) || access (path.c_str (), R_OK) != 0)
  {
    error = "cannot read '" + path + "': no such readable file";
    return (false);
  }
  if (std::filesystem::file_size (path, ec) == 0 && !ec)
  {
    error = "'" + path + "' is empty";  // PCL's PCD reader would crash on it
    return (false);
  }
  const std::string ext = extensionOf (path);
  int result = -1;
  const QuietPcl quiet;
  if (ext == "pcd")
    result = pcl::io::loadPCDFile (path, blob);
  else if (ext == "ply")
    result = pcl::io::loadPLYFile (path, blob);
  else if (ext == "obj")
    result = pcl::io::loadOBJFile (path, blob);
  else if (ext == "xyz" || ext == "txt")
  {
    result = loadXyzText (path, cloud, error) ? 0 : -1;
    pcl::toPCLPointCloud2 (cloud, blob);
  }
  else
  {
    error = "unsupported input extension '." + ext + "' (use .pcd, .ply, .obj or .xyz)";
    return (false);
  }
  if (result < 0)
  {
    error = "cannot parse '" + path + "' as " + ext + (error.empty () ? "" : ": " + error);
    return (false);
  }
  const std::size_t size = static_cast<std::size_t> (blob.width) * blob.height;
  const std::vector<Eigen::Vector3f> positions = pcl::fan_mesh::positionsOf (blob);
  const bool has_xyz = pcl::getFieldIndex (blob, "x") >= 0 && pcl::getFieldIndex (blob, "y") >= 0 &&
                       pcl::getFieldIndex (blob, "z") >= 0;
  if (!has_xyz || positions.size () != size)
  {
    error = "'" + path + "' has no x, y, z fields" + (has_xyz ? " for each of its points" : "");
    return (false);
  }
  cloud.clear ();
  cloud.reserve (size);
  for (const Eigen::Vector3f& p : positions)
    cloud.push_back (pcl::PointXYZ (p.x (), p.y (), p.z ()));
  cloud.is_dense = std::all_of (cloud.begin (), cloud.end (), [] (const pcl::PointXYZ& p) { return (pcl::isFinite (p)); });
  return (true);
}

bool
fan_mesh_tools::loadCloud (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error)
{
  pcl::PCLPointCloud2 blob;
  return (loadCloud (path, blob, cloud, error));
}

bool
fan_mesh_tools::saveMesh (const std::string& path, const pcl::PolygonMesh& mesh, bool ascii, std::string& error)
{
  const std::string ext = extensionOf (path);
  if (ext != "ply" && ext != "vtk" && ext != "obj" && ext != "stl")
  {
    error = "unsupported output extension '." + ext + "' (use .ply, .vtk, .obj or .stl)";
    return (false);
  }
  const QuietPcl quiet;
  return (writeAtomically (path, [&] (const std::string& temporary, std::string& detail) {
    if (ext == "ply")
      return (writePlyMesh (temporary, mesh, ascii, detail));
    if (ext == "obj")
      return (pcl::io::saveOBJFile (temporary, mesh) >= 0);
    return (pcl::io::savePolygonFile (temporary, mesh, !ascii));
  }, error));
}

bool
fan_mesh_tools::checkWritableFolder (const std::string& path, std::string& error)
{
  const std::filesystem::path target (path);
  const std::filesystem::path folder = target.has_parent_path () ? target.parent_path () : ".";
  std::error_code ec;
  if (std::filesystem::is_directory (folder, ec) && access (folder.c_str (), W_OK) == 0)
    return (true);
  error = "cannot write '" + path + "': folder '" + folder.string () + "' is missing or not writable";
  return (false);
}

bool
fan_mesh_tools::writeAtomically (const std::string& path,
                                 const std::function<bool (const std::string& temporary, std::string& detail)>& write,
                                 std::string& error)
{
  if (!checkWritableFolder (path, error))
    return (false);
  const std::filesystem::path target (path);
  const std::filesystem::path folder = target.has_parent_path () ? target.parent_path () : ".";
  const std::string ext = extensionOf (path);  // lower case, as the writers compare it
  const std::filesystem::path temporary =
      folder / ("." + target.stem ().string () + ".tmp" + std::to_string (getpid ()) + (ext.empty () ? "" : "." + ext));
  std::error_code ec;
  std::string detail;
  if (!write (temporary.string (), detail) || !std::filesystem::exists (temporary, ec))
  {
    std::filesystem::remove (temporary, ec);
    error = "cannot write '" + path + "'" + (detail.empty () ? "" : ": " + detail);
    return (false);
  }
  std::filesystem::rename (temporary, target, ec);
  if (ec)
  {
    std::filesystem::remove (temporary, ec);
    error = "cannot write '" + path + "': " + ec.message ();
    return (false);
  }
  return (true);
}

bool
fan_mesh_tools::movePositions (pcl::PCLPointCloud2& blob, const pcl::PointCloud<pcl::PointXYZ>& from,
                               const pcl::PointCloud<pcl::PointXYZ>& to)
{
  const std::size_t n = static_cast<std::size_t> (blob.width) * blob.height;
  if (n != from.size () || n != to.size () || blob.data.size () < n * blob.point_step)
    return false;
  for (int axis = 0; axis < 3; ++axis)
  {
    const std::string name (1, "xyz"[axis]);
    const auto field = std::find_if (blob.fields.begin (), blob.fields.end (),
                                     [&] (const pcl::PCLPointField& f) { return f.name == name; });
    if (field == blob.fields.end () ||
        (field->datatype != pcl::PCLPointField::FLOAT32 && field->datatype != pcl::PCLPointField::FLOAT64))
      return false;
    for (std::size_t i = 0; i < n; ++i)
    {
      const float shift = to[i].data[axis] - from[i].data[axis];
      if (!std::isfinite (shift) || shift == 0.0f)
        continue;
      std::uint8_t* at = blob.data.data () + i * blob.point_step + field->offset;
      if (field->datatype == pcl::PCLPointField::FLOAT32)
      {
        float value;
        std::memcpy (&value, at, sizeof (value));
        value = to[i].data[axis];  // the float field is what the points were read from
        std::memcpy (at, &value, sizeof (value));
      }
      else
      {
        double value;
        std::memcpy (&value, at, sizeof (value));
        value += shift;
        std::memcpy (at, &value, sizeof (value));
      }
    }
  }
  return true;
}
