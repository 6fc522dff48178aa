/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * What the tests of the file layer (io) share: scratch files, and a text cloud written
 * and loaded.
 */
#pragma once

#include <gtest/gtest.h>

#include "io/mesh_io.h"

#include <filesystem>
#include <fstream>
#include <string>

namespace mesh_io_test {
/** The path of \a name in the tests' scratch folder (created). */
inline std::string
scratch (const std::string& name)
{
  const auto folder = std::filesystem::temp_directory_path() / "fan_mesh_io_test";
  std::filesystem::create_directories (folder);
  return ((folder / name).string());
}

/** \a text as the file \a path. */
inline void
write (const std::string& path, const std::string& text)
{
  std::ofstream (path) << text;
}

/** Whether \a text, written to the scratch file \a name, loads (loadCloud) into \a blob
 * and \a cloud, relative to *origin when given; the error when it does not. */
inline ::testing::AssertionResult
loadsText (const std::string& name,
           const std::string& text,
           pcl::PCLPointCloud2& blob,
           pcl::PointCloud<pcl::PointXYZ>& cloud,
           Eigen::Vector3d* origin = nullptr)
{
  write (scratch (name), text);
  std::string error;
  if (fan_mesh_tools::loadCloud (scratch (name), blob, cloud, error, origin))
    return (::testing::AssertionSuccess());
  return (::testing::AssertionFailure() << error);
}
} // namespace mesh_io_test
