/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/xyz_reader.h"

#include <Eigen/Core>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace {
/** Whether float would round \a points by more than a millionth of their extent (a
 * cloud far from its origin: UTM coordinates ...), or cannot hold one of them (beyond
 * 3.4e38); such values are kept as double. Non-finite points do not count. */
bool
needsDouble (const std::vector<Eigen::Vector3d>& points)
{
  Eigen::Vector3d lower = Eigen::Vector3d::Constant (
                      std::numeric_limits<double>::infinity()),
                  upper = -lower;
  double largest = 0.0;
  for (const Eigen::Vector3d& p : points)
    if (p.allFinite()) {
      lower = lower.cwiseMin (p);
      upper = upper.cwiseMax (p);
      largest = std::max (largest, p.cwiseAbs().maxCoeff());
    }
  const double extent = upper.x() >= lower.x() ? (upper - lower).maxCoeff() : 0.0;
  // Beyond float's range (1e39), or far from the origin for the cloud's extent.
  return (largest > std::numeric_limits<float>::max() ||
          (extent > 0.0 && largest * std::ldexp (1.0, -24) > 1e-6 * extent));
}

/** A cloud of \a points with x, y, z (double or float) in front, followed by the fields
 * other than x, y, z of \a rest (a cloud of as many points) when given, with their
 * bytes. */
pcl::PCLPointCloud2
xyzInFront (const std::vector<Eigen::Vector3d>& points,
            bool as_double,
            const pcl::PCLPointCloud2* rest)
{
  const std::size_t size = as_double ? sizeof (double) : sizeof (float);
  pcl::PCLPointCloud2 blob;
  for (int a = 0; a < 3; ++a) {
    pcl::PCLPointField field;
    field.name = std::string (1, "xyz"[a]);
    field.offset = static_cast<pcl::uindex_t> (a * size);
    field.datatype =
        as_double ? pcl::PCLPointField::FLOAT64 : pcl::PCLPointField::FLOAT32;
    field.count = 1;
    blob.fields.push_back (field);
  }
  const auto xyz_bytes = static_cast<pcl::uindex_t> (3 * size);
  blob.point_step = xyz_bytes;
  if (rest) {
    for (pcl::PCLPointField field : rest->fields)
      if (field.name != "x" && field.name != "y" && field.name != "z") {
        field.offset += xyz_bytes;
        blob.fields.push_back (field);
      }
    blob.point_step += rest->point_step;
    blob.header = rest->header;
  }
  blob.width = static_cast<pcl::uindex_t> (points.size());
  blob.height = 1;
  blob.row_step = blob.point_step * blob.width;
  blob.is_dense =
      std::all_of (points.begin(), points.end(), [] (const Eigen::Vector3d& p) {
        return (p.allFinite());
      });
  blob.data.resize (points.size() * blob.point_step);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint8_t* point = blob.data.data() + i * blob.point_step;
    for (int a = 0; a < 3; ++a) {
      if (as_double)
        std::memcpy (point + a * size, &points[i][a], sizeof (double));
      else {
        const auto value = static_cast<float> (points[i][a]);
        std::memcpy (point + a * size, &value, sizeof (float));
      }
    }
    if (rest)
      std::memcpy (point + xyz_bytes,
                   rest->data.data() + i * rest->point_step,
                   rest->point_step);
  }
  return (blob);
}

/** The x, y, z of each line of \a path that starts with \a keyword (empty: any line but
 * blank ones and # comments), in double; false, with \a error, when such a line does
 * not go on with three numbers. */
bool
readTextPoints (const std::string& path,
                const std::string& keyword,
                std::vector<Eigen::Vector3d>& points,
                std::string& error)
{
  std::ifstream in (path);
  std::string line;
  std::size_t line_number = 0;
  points.clear();
  while (std::getline (in, line)) {
    ++line_number;
    // Indented lines count (PCL's OBJ reader trims its lines), blank ones do not.
    const std::size_t first = line.find_first_not_of (" \t\r\v\f");
    const std::string text =
        first == std::string::npos ? std::string() : line.substr (first);
    const bool wanted =
        keyword.empty()
            ? !text.empty() && text[0] != '#'
            : text.size() > keyword.size() &&
                  text.compare (0, keyword.size(), keyword) == 0 &&
                  std::isspace (static_cast<unsigned char> (text[keyword.size()]));
    if (!wanted)
      continue;
    // Each of the first three fields is a whole number as strtod reads it ("nan" and
    // "inf" too, as PCD, PLY and OBJ text take them; "0.5x" is none).
    std::istringstream fields (text.substr (keyword.size()));
    Eigen::Vector3d p;
    bool numbers = true;
    std::string field;
    for (int a = 0; a < 3 && numbers; ++a) {
      char* end = nullptr;
      numbers = static_cast<bool> (fields >> field);
      if (numbers)
        p[a] = std::strtod (field.c_str(), &end);
      numbers = numbers && end == field.c_str() + field.size();
    }
    if (!numbers) {
      error = "line " + std::to_string (line_number) + " does not " +
              (keyword.empty() ? "start" : "go on") + " with three numbers";
      return (false);
    }
    points.push_back (p);
  }
  return (true);
}
} // namespace

bool
fan_mesh_tools::loadXyzText (const std::string& path,
                             pcl::PCLPointCloud2& blob,
                             std::string& error)
{
  std::vector<Eigen::Vector3d> points;
  if (!readTextPoints (path, "", points, error))
    return (false);
  blob = xyzInFront (points, needsDouble (points), nullptr);
  return (true);
}

void
fan_mesh_tools::keepObjVerticesDouble (const std::string& path,
                                       pcl::PCLPointCloud2& blob)
{
  std::vector<Eigen::Vector3d> points;
  std::string error;
  if (readTextPoints (path, "v", points, error) &&
      points.size() == static_cast<std::size_t> (blob.width) * blob.height &&
      blob.data.size() >= points.size() * blob.point_step && needsDouble (points))
    blob = xyzInFront (points, true, &blob);
}
