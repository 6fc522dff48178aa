/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/point_fields.h"

#include <pcl/surface/fan_mesh/cloud_positions.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

const pcl::PCLPointField*
fan_mesh_tools::realField (const pcl::PCLPointCloud2& blob, const std::string& name)
{
  for (const pcl::PCLPointField& field : blob.fields)
    if (field.name == name && (field.datatype == pcl::PCLPointField::FLOAT32 ||
                               field.datatype == pcl::PCLPointField::FLOAT64))
      return (&field);
  return (nullptr);
}

double
fan_mesh_tools::realAt (const pcl::PCLPointCloud2& blob,
                        const pcl::PCLPointField& field,
                        std::size_t point)
{
  return (
      pcl::fan_mesh::fieldValue (blob.data.data() + point * blob.point_step, field));
}

double
fan_mesh_tools::axisOrigin (std::vector<double>& values)
{
  if (values.empty())
    return (0.0);
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element (values.begin(), middle, values.end());
  return (std::floor (*middle));
}

bool
fan_mesh_tools::movePositions (pcl::PCLPointCloud2& blob,
                               const pcl::PointCloud<pcl::PointXYZ>& from,
                               const pcl::PointCloud<pcl::PointXYZ>& to)
{
  const std::size_t n = static_cast<std::size_t> (blob.width) * blob.height;
  if (n != from.size() || n != to.size() || blob.data.size() < n * blob.point_step)
    return false;
  for (int axis = 0; axis < 3; ++axis) {
    const pcl::PCLPointField* field = realField (blob, std::string (1, "xyz"[axis]));
    if (!field)
      return false;
    for (std::size_t i = 0; i < n; ++i) {
      const float shift = to[i].data[axis] - from[i].data[axis];
      if (!std::isfinite (shift) || shift == 0.0f)
        continue;
      std::uint8_t* at = blob.data.data() + i * blob.point_step + field->offset;
      if (field->datatype == pcl::PCLPointField::FLOAT32) {
        const float value =
            to[i].data[axis]; // the float field is what the points were read from
        std::memcpy (at, &value, sizeof (value));
      }
      else {
        const double value = realAt (blob, *field, i) + shift;
        std::memcpy (at, &value, sizeof (value));
      }
    }
  }
  return true;
}
