/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * libFuzzer target: fan_mesh_tools::loadCloud on one format, the extension given by the
 * compile definition FAN_MESH_FUZZ_EXTENSION ("pcd", "ply", "obj" or "xyz"; one target
 * per format, fuzz/CMakeLists.txt). The input is the file's bytes. Whatever they are,
 * the load must not crash, leak or trip a sanitizer, must fail with a reason or succeed
 * with a cloud that has the layout of its blob.
 */

#include <pcl/common/point_tests.h>

#include "io/mesh_io.h"
#include "temporary_input.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#ifndef FAN_MESH_FUZZ_EXTENSION
#error                                                                                 \
    "FAN_MESH_FUZZ_EXTENSION must name the format (\"pcd\", \"ply\", \"obj\", \"xyz\")"
#endif

namespace {
/** \brief What a successful load promises: one point per point of the blob, the blob's
 * layout, is_dense exactly when every point is finite, a finite origin and sensor. */
void
checkLoadedCloud (const pcl::PCLPointCloud2& blob,
                  const pcl::PointCloud<pcl::PointXYZ>& cloud,
                  const Eigen::Vector3d& origin)
{
  using fan_mesh_fuzz::fail;
  const std::size_t size = static_cast<std::size_t> (blob.width) * blob.height;
  if (cloud.size() != size || cloud.width != blob.width || cloud.height != blob.height)
    fail ("the cloud's size or layout is not its blob's");
  const bool finite = std::all_of (
      cloud.begin(), cloud.end(), [] (const auto& p) { return (pcl::isFinite (p)); });
  if (cloud.is_dense != finite)
    fail ("is_dense does not say whether every point is finite");
  if (!origin.allFinite())
    fail ("the origin of the double axes is not finite");
  if (cloud.sensor_origin_[3] != 0.0f)
    fail ("the sensor origin's fourth coordinate is not 0");
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  using fan_mesh_fuzz::fail;
  const fan_mesh_fuzz::TemporaryInput input (data, size, FAN_MESH_FUZZ_EXTENSION);
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const bool loaded =
      fan_mesh_tools::loadCloud (input.path(), blob, cloud, error, &origin);
  if (loaded)
    checkLoadedCloud (blob, cloud, origin);
  else if (error.empty())
    fail ("loadCloud failed without saying why");
  // The xyz-only overload loads the same file the same way.
  pcl::PointCloud<pcl::PointXYZ> xyz;
  std::string xyz_error;
  if (fan_mesh_tools::loadCloud (input.path(), xyz, xyz_error) != loaded)
    fail ("the two loadCloud overloads disagree on whether the file loads");
  if (loaded && xyz.size() != cloud.size())
    fail ("the two loadCloud overloads give clouds of different sizes");
  return (0);
}
