/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

// The installed tools render off screen under xvfb-run: pcl_fan_mesh -png and
// pcl_fan_mesh_compare -png write a PNG of the requested size that shows something
// (many colours, the mesh covering a good part of the white background). Skips when
// xvfb-run is absent.
#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

namespace {

const std::string kBin = FAN_MESH_INSTALLED_BIN_DIR;

struct PngFacts {
  int width = 0, height = 0;
  std::size_t colours = 0;
  double non_white_share = 0.0;
};

bool
hasXvfbRun ()
{
  return std::system ("command -v xvfb-run > /dev/null 2>&1") == 0;
}

PngFacts
readPng (const std::string& path)
{
  PngFacts facts;
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile (path.c_str()))
    return facts;
  reader->SetFileName (path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions (dims);
  facts.width = dims[0];
  facts.height = dims[1];
  const int components = image->GetNumberOfScalarComponents();
  std::set<unsigned> colours;
  std::size_t non_white = 0;
  const auto* pixel = static_cast<const unsigned char*> (image->GetScalarPointer());
  const std::size_t n = static_cast<std::size_t> (dims[0]) * dims[1];
  for (std::size_t i = 0; i < n && components >= 3; ++i, pixel += components) {
    colours.insert ((pixel[0] << 16) | (pixel[1] << 8) | pixel[2]);
    non_white += (pixel[0] < 250 || pixel[1] < 250 || pixel[2] < 250) ? 1 : 0;
  }
  facts.colours = colours.size();
  facts.non_white_share = n > 0 ? static_cast<double> (non_white) / n : 0.0;
  return facts;
}

class InstalledToolsRender : public ::testing::Test {
protected:
  void
  SetUp () override
  {
    if (!hasXvfbRun())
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
