/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/common/io.h>
#include <pcl/surface/fan_mesh/cloud_positions.h>

#include <cstdint>
#include <cstring>
#include <string>

double
pcl::fan_mesh::fieldValue (const std::uint8_t* point, const pcl::PCLPointField& field)
{
  const auto get = [point, &field] (auto value) {
    std::memcpy (&value, point + field.offset, sizeof (value));
    return (static_cast<double> (value));
  };
  switch (field.datatype) {
  case pcl::PCLPointField::FLOAT64:
    return (get (double()));
  case pcl::PCLPointField::INT8:
    return (get (std::int8_t()));
  case pcl::PCLPointField::UINT8:
    return (get (std::uint8_t()));
  case pcl::PCLPointField::INT16:
    return (get (std::int16_t()));
  case pcl::PCLPointField::UINT16:
    return (get (std::uint16_t()));
  case pcl::PCLPointField::INT32:
    return (get (std::int32_t()));
  case pcl::PCLPointField::UINT32:
    return (get (std::uint32_t()));
  case pcl::PCLPointField::INT64:
    return (get (std::int64_t()));
  case pcl::PCLPointField::UINT64:
    return (get (std::uint64_t()));
  case pcl::PCLPointField::BOOL:
    return (get (std::uint8_t()) != 0.0 ? 1.0 : 0.0);
  default:
    return (get (float()));
  }
}

std::vector<Eigen::Vector3f>
pcl::fan_mesh::positionsOf (const pcl::PCLPointCloud2& cloud,
                            const Eigen::Vector3d& origin)
{
  const pcl::PCLPointField* xyz[3] = {nullptr, nullptr, nullptr};
  // A field counts only when its type is known and its value lies within the point:
  // a header may give a type with no SIZE, or a SIZE that is not its type's (found by
  // fuzz_load_pcd: a float of SIZE 1 read 3 bytes past the last point).
  for (const auto& f : cloud.fields)
    for (int a = 0; a < 3; ++a)
      if (f.name == std::string (1, static_cast<char> ('x' + a)) && f.count >= 1) {
        const std::size_t size = pcl::getFieldSize (f.datatype);
        xyz[a] =
            size > 0 && static_cast<std::size_t> (f.offset) + size <= cloud.point_step
                ? &f
                : nullptr;
      }
  std::vector<Eigen::Vector3f> positions;
  if (!xyz[0] || !xyz[1] || !xyz[2] ||
      cloud.data.size() < static_cast<std::size_t> (cloud.row_step) * cloud.height ||
      static_cast<std::size_t> (cloud.point_step) * cloud.width > cloud.row_step)
    return (positions);
  positions.reserve (static_cast<std::size_t> (cloud.width) * cloud.height);
  for (std::size_t row = 0; row < cloud.height; ++row)
    for (std::size_t col = 0; col < cloud.width; ++col) {
      const std::uint8_t* point =
          cloud.data.data() + row * cloud.row_step + col * cloud.point_step;
      positions.emplace_back (
          static_cast<float> (fieldValue (point, *xyz[0]) - origin[0]),
          static_cast<float> (fieldValue (point, *xyz[1]) - origin[1]),
          static_cast<float> (fieldValue (point, *xyz[2]) - origin[2]));
    }
  return (positions);
}
