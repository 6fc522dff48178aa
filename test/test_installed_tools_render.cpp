/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

// The installed tools render off screen under xvfb-run: pcl_fan_mesh -png and
// pcl_fan_mesh_compare -png write a PNG of the requested size that shows something
// (many colours, the mesh covering a good part of the white background). Skips when
// xvfb-run is absent.
#include <gtest/gtest.h>

#include "render_test_support.h"

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

using render_test::PngFacts;
using render_test::readPng;

const std::string kBin = FAN_MESH_INSTALLED_BIN_DIR;

class InstalledToolsRender : public ::testing::Test {
protected:
  void
  SetUp () override
  {
    if (!render_test::hasProgram ("xvfb-run"))
      GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb): no display to "
                      "render with";
    // A folder per test: ctest runs the tests side by side (-j), and each SetUp clears
    // its folder.
    dir_ = std::filesystem::path (FAN_MESH_BINARY_DIR) / "test" / "render" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all (dir_);
    std::filesystem::create_directories (dir_);
    cloud_ = (dir_ / "sphere.pcd").string();
    ASSERT_EQ (run (kBin + "/pcl_fan_mesh_scan sphere " + cloud_ +
                    " -points 20000 > /dev/null"),
               0);
  }

  static int
  run (const std::string& command)
  {
    return std::system (command.c_str());
  }

  std::filesystem::path dir_;
  std::string cloud_;
};

} // namespace

TEST_F (InstalledToolsRender, MeshToolWritesPngOfRequestedSizeShowingTheMesh)
{
  const std::string png = (dir_ / "sphere.png").string();
  ASSERT_EQ (run ("xvfb-run -a " + kBin + "/pcl_fan_mesh " + cloud_ + " " +
                  (dir_ / "sphere.ply").string() + " -q -png " + png +
                  " -png_size 320x240"),
             0);
  const PngFacts facts = readPng (png);
  EXPECT_EQ (facts.width, 320);
  EXPECT_EQ (facts.height, 240);
  EXPECT_GT (facts.colours, 16u) << "a shaded mesh has many shades";
  EXPECT_GT (facts.non_white_share, 0.15)
      << "the sphere fills a good part of the picture";
  EXPECT_LT (facts.non_white_share, 0.95) << "the background shows around it";
  for (const auto& entry : std::filesystem::directory_iterator (dir_))
    EXPECT_EQ (entry.path().filename().string().find (".tmp"), std::string::npos)
        << "temporary left: " << entry.path();
}

TEST_F (InstalledToolsRender, CompareToolRendersTwoMeshesSideBySide)
{
  const std::string png = (dir_ / "compare.png").string();
  ASSERT_EQ (run ("xvfb-run -a " + kBin + "/pcl_fan_mesh_compare " + cloud_ +
                  " -runs 1 -png " + png + " -png_size 640x240 > /dev/null"),
             0);
  const PngFacts facts = readPng (png);
  EXPECT_EQ (facts.width, 640);
  EXPECT_EQ (facts.height, 240);
  EXPECT_GT (facts.colours, 16u);
  EXPECT_GT (facts.non_white_share, 0.15);
  EXPECT_LT (facts.non_white_share, 0.95);
}
