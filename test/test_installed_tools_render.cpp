/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

// The installed tools render off screen under xvfb-run: pcl_fan_mesh -png and
// pcl_fan_mesh_compare -png write a PNG of the requested size that shows something
// (many colours, the mesh covering a good part of the white background), in the
// cloud's colours when it has them, from the sensor of a sensor frame (right side up),
// with the camera -cam gives and the edges -edges asks for. Skips when xvfb-run is
// absent.
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "render_test_support.h"
#include <sys/wait.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

using render_test::Picture;
using render_test::PngFacts;
using render_test::readPicture;
using render_test::readPng;

const std::string kBin = FAN_MESH_INSTALLED_BIN_DIR;

/** Orange as the coloured scans carry it, (200, 60, 20), under any shading. */
bool
orange (const std::array<int, 3>& p)
{
  return p[0] > 2 * p[1] && 2 * p[1] > 3 * p[2];
}

/** Darker than the shaded surfaces facing the light: the edges' (82, 89, 107). */
bool
dark (const std::array<int, 3>& p)
{
  return p[0] + p[1] + p[2] < 330;
}

std::string
contentsOf (const std::string& path)
{
  std::ifstream file (path);
  return std::string (std::istreambuf_iterator<char> (file),
                      std::istreambuf_iterator<char>());
}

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

  /** The exit code of \a command (-1 when it did not exit). */
  static int
  exitCode (const std::string& command)
  {
    const int status = std::system (command.c_str());
    return WIFEXITED (status) ? WEXITSTATUS (status) : -1;
  }

  /** \a scan (a pcl_fan_mesh_scan PCD of x, y, z) written to \a path with every
   * point's colour (r, g, b). */
  static void
  colourScan (const std::string& scan,
              const std::string& path,
              std::uint8_t r,
              std::uint8_t g,
              std::uint8_t b)
  {
    pcl::PointCloud<pcl::PointXYZ> xyz;
    ASSERT_EQ (pcl::io::loadPCDFile (scan, xyz), 0);
    pcl::PointCloud<pcl::PointXYZRGB> coloured;
    for (const pcl::PointXYZ& p : xyz) {
      pcl::PointXYZRGB q (r, g, b);
      q.getVector3fMap() = p.getVector3fMap();
      coloured.push_back (q);
    }
    ASSERT_EQ (pcl::io::savePCDFileBinary (path, coloured), 0);
  }

  /** A sensor frame as a depth camera takes it: an organized 80 x 60 image of a wall 2
   * m away (tilted a little), in the camera's frame (x right, y down, z forward), the
   * upper left quarter red, the upper right green, the lower half blue; its VIEWPOINT
   * is \a orientation. */
  static void
  writeSensorFrame (const std::string& path, const Eigen::Quaternionf& orientation)
  {
    pcl::PointCloud<pcl::PointXYZRGB> frame (80, 60);
    for (int v = 0; v < 60; ++v)
      for (int u = 0; u < 80; ++u) {
        pcl::PointXYZRGB& p = frame.at (u, v);
        const float z = 2.0f + 0.002f * static_cast<float> (u + v);
        p.x = (static_cast<float> (u) - 39.5f) / 80.0f * z;
        p.y = (static_cast<float> (v) - 29.5f) / 80.0f * z;
        p.z = z;
        p.r = v < 30 && u < 40 ? 220 : 30;
        p.g = v < 30 && u >= 40 ? 200 : 30;
        p.b = v >= 30 ? 220 : 30;
      }
    frame.is_dense = true;
    frame.sensor_orientation_ = orientation;
    ASSERT_EQ (pcl::io::savePCDFileBinary (path, frame), 0);
  }

  /** The exit status of the installed pcl_fan_mesh meshing \a cloud into
   * dir_/\a mesh.ply and rendering it into \a png under xvfb-run, with \a options. */
  int
  renderMesh (const std::string& cloud,
              const std::string& mesh,
              const std::string& png,
              const std::string& options) const
  {
    return (run ("xvfb-run -a " + kBin + "/pcl_fan_mesh " + cloud + " " +
                 (dir_ / (mesh + ".ply")).string() + " -q -png " + png + " " +
                 options));
  }

  /** The exit status of the installed pcl_fan_mesh_compare rendering \a cloud's FM
   * manifold and GP3 meshes side by side into the 640x240 \a png under xvfb-run. */
  int
  renderCompare (const std::string& cloud, const std::string& png) const
  {
    return (run ("xvfb-run -a " + kBin + "/pcl_fan_mesh_compare " + cloud +
                 " -runs 1 -png " + png + " -png_size 640x240 > /dev/null"));
  }

  std::filesystem::path dir_;
  std::string cloud_;
};

} // namespace

TEST_F (InstalledToolsRender, MeshToolWritesPngOfRequestedSizeShowingTheMesh)
{
  const std::string png = (dir_ / "sphere.png").string();
  ASSERT_EQ (renderMesh (cloud_, "sphere", png, "-png_size 320x240"), 0);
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
  ASSERT_EQ (renderCompare (cloud_, png), 0);
  const PngFacts facts = readPng (png);
  EXPECT_EQ (facts.width, 640);
  EXPECT_EQ (facts.height, 240);
  EXPECT_GT (facts.colours, 16u);
  EXPECT_GT (facts.non_white_share, 0.15);
  EXPECT_LT (facts.non_white_share, 0.95);
}

TEST_F (InstalledToolsRender, ColouredCloudIsDrawnInItsColours)
{
  const std::string coloured = (dir_ / "orange.pcd").string();
  colourScan (cloud_, coloured, 200, 60, 20);
  const std::string png = (dir_ / "orange.png").string(),
                    grey = (dir_ / "grey.png").string();
  ASSERT_EQ (renderMesh (coloured, "orange", png, "-png_size 320x240"), 0);
  ASSERT_EQ (renderMesh (cloud_, "grey", grey, "-png_size 320x240"), 0);
  const Picture picture = readPicture (png);
  ASSERT_EQ (picture.width, 320);
  EXPECT_GT (picture.share (orange), 0.95)
      << "the sphere is drawn in its points' orange, shaded";
  EXPECT_GT (picture.centroid (orange)[2], 0.15 * 320 * 240);
  EXPECT_LT (readPicture (grey).share (orange), 0.01)
      << "without colour the mesh is grey-blue";

  // The compare tool colours both of its meshes from the file.
  const std::string compare = (dir_ / "compare.png").string();
  ASSERT_EQ (renderCompare (coloured, compare), 0);
  const Picture sides = readPicture (compare);
  ASSERT_EQ (sides.width, 640);
  EXPECT_GT (sides.share (orange, 0, 320), 0.9) << "FM manifold";
  EXPECT_GT (sides.share (orange, 320, 640), 0.9) << "GP3";
}

TEST_F (InstalledToolsRender, SensorFrameIsSeenFromTheSensorRightSideUp)
{
  const auto red = [] (const std::array<int, 3>& p) {
    return p[0] > 2 * p[1] && p[0] > 2 * p[2];
  };
  const auto green = [] (const std::array<int, 3>& p) {
    return p[1] > 2 * p[0] && p[1] > 2 * p[2];
  };
  const auto blue = [] (const std::array<int, 3>& p) {
    return p[2] > 2 * p[0] && p[2] > 2 * p[1];
  };
  // PCL's OpenNI frames turn the pose 180 degrees about x (kinect_frame.pcd); a frame
  // with the identity VIEWPOINT is in the sensor's frame as well (kinect_objects.pcd).
  for (const auto& [name, orientation] :
       {std::make_pair ("turned", Eigen::Quaternionf (0.0f, 1.0f, 0.0f, 0.0f)),
        std::make_pair ("identity", Eigen::Quaternionf::Identity())}) {
    SCOPED_TRACE (name);
    const std::string frame = (dir_ / (std::string (name) + ".pcd")).string(),
                      png = (dir_ / (std::string (name) + ".png")).string();
    writeSensorFrame (frame, orientation);
    ASSERT_EQ (renderMesh (frame, name, png, "-png_size 320x240"), 0);
    const Picture picture = readPicture (png);
    ASSERT_EQ (picture.width, 320);
    const std::array<double, 3> r = picture.centroid (red),
                                g = picture.centroid (green),
                                b = picture.centroid (blue);
    ASSERT_GT (r[2], 1000.0);
    ASSERT_GT (g[2], 1000.0);
    ASSERT_GT (b[2], 2000.0);
    EXPECT_LT (r[0], 150.0) << "the left of the image on the left";
    EXPECT_GT (g[0], 170.0) << "the right on the right (not mirrored)";
    EXPECT_LT (r[1], 110.0) << "the top at the top (right side up)";
    EXPECT_LT (g[1], 110.0);
    EXPECT_GT (b[1], 130.0) << "the lower half at the bottom";
    // From the sensor, the wall fills the picture's middle (the view angle fits it).
    EXPECT_GT (r[2] + g[2] + b[2], 0.6 * 320 * 240);
  }
}

TEST_F (InstalledToolsRender, CameraOptionSetsTheViewAndBadOnesAreRefused)
{
  const std::string mesh = (dir_ / "sphere.ply").string();
  const auto render = [&] (const std::string& cam, const std::string& png) {
    return exitCode ("xvfb-run -a " + kBin + "/pcl_fan_mesh " + cloud_ + " " + mesh +
                     " -q -png " + png + " -png_size 320x240 -cam '" + cam + "'");
  };
  const std::string near_png = (dir_ / "near.png").string(),
                    far_png = (dir_ / "far.png").string(),
                    narrow_png = (dir_ / "narrow.png").string(),
                    file_png = (dir_ / "file.png").string();
  // The unit sphere from 6 and from 12 along z: half as wide, a quarter of the pixels.
  ASSERT_EQ (render ("0,0,0/0,0,6/0,1,0", near_png), 0);
  ASSERT_EQ (render ("0,0,0/0,0,12/0,1,0", far_png), 0);
  const auto drawn = [] (const Picture& picture) {
    return picture.centroid (
        [] (const std::array<int, 3>& p) { return !Picture::white (p); })[2];
  };
  const double near = drawn (readPicture (near_png)),
               far = drawn (readPicture (far_png));
  EXPECT_NEAR (far / near, 0.25, 0.05);
  EXPECT_NEAR (readPicture (far_png).centroid (
                   [] (const std::array<int, 3>& p) { return !Picture::white (p); })[0],
               160.0,
               3.0)
      << "the focal point at the centre";
  // pcl_viewer's camera line: fovy 15 degrees in radians, half of the short form's 30:
  // the sphere from 12 as wide as from 6 at 30.
  const std::string line = "0.1,100/0,0,0/0,0,12/0,1,0/0.261799/640,480/0,0";
  ASSERT_EQ (render (line, narrow_png), 0);
  EXPECT_NEAR (drawn (readPicture (narrow_png)) / near, 1.0, 0.1);
  // ... and the same line in a .cam file, as pcl_viewer writes one.
  const std::string cam_file = (dir_ / "view.cam").string();
  std::ofstream (cam_file) << "\n" << line << "\n";
  ASSERT_EQ (render (cam_file, file_png), 0);
  EXPECT_EQ (contentsOf (file_png), contentsOf (narrow_png));

  // Bad cameras: one error line, exit 1, before the meshing, no output.
  for (const std::string& bad : std::vector<std::string>{
           "1,2,3",                                    // neither form
           "0,0,0/0,0,6/0,1,0x",                       // not a number
           "0,0,0/0,0,6",                              // a group missing
           "0,0,0/0,0,0/0,1,0",                        // position on the focal point
           "0,0,0/0,0,6/0,0,1",                        // up along the view
           "0,0,0/0,0,6/0,0,0",                        // no up
           "0.1,100/0,0,0/0,0,6/0,1,0/30/640,480/0,0", // fovy in degrees
           "5,1/0,0,0/0,0,6/0,1,0/0.5/640,480/0,0",    // near beyond far
           (dir_ / "absent.cam").string()}) {
    SCOPED_TRACE (bad);
    const std::string png = (dir_ / "bad.png").string(),
                      out = (dir_ / "bad.ply").string(),
                      err = (dir_ / "bad.err").string();
    for (const std::string tool : {"pcl_fan_mesh " + cloud_ + " " + out + " -q",
                                   "pcl_fan_mesh_compare " + cloud_ + " -runs 1"}) {
      EXPECT_EQ (exitCode ("xvfb-run -a " + kBin + "/" + tool + " -png " + png +
                           " -cam '" + bad + "' > /dev/null 2> " + err),
                 1);
      const std::string message = contentsOf (err);
      EXPECT_EQ (message.rfind ("error: -cam", 0), 0u) << message;
      EXPECT_EQ (message.find ('\n'), message.size() - 1) << "one line: " << message;
      EXPECT_FALSE (std::filesystem::exists (png));
      EXPECT_FALSE (std::filesystem::exists (out));
    }
  }
}

TEST_F (InstalledToolsRender, EdgesAreDrawnOnlyWhereTrianglesAreLargeOnScreen)
{
  // The 20000-point sphere at 320x240: triangles of about 2 pixels, where edges would
  // cover the shading; a 400-point one at 640x480: large triangles, edges drawn.
  const std::string coarse = (dir_ / "coarse.pcd").string();
  ASSERT_EQ (
      run (kBin + "/pcl_fan_mesh_scan sphere " + coarse + " -points 400 > /dev/null"),
      0);
  std::map<std::string, double> dark_share;
  for (const std::string cloud : {"dense", "coarse"})
    for (const std::string edges : {"on", "off", "auto"}) {
      const std::string png = (dir_ / (cloud + "_" + edges + ".png")).string();
      ASSERT_EQ (
          renderMesh (cloud == "dense" ? cloud_ : coarse,
                      "out",
                      png,
                      (cloud == "dense" ? "-png_size 320x240" : "-png_size 640x480") +
                          std::string (" -edges ") + edges),
          0);
      dark_share[cloud + " " + edges] = readPicture (png).share (dark);
    }
  EXPECT_GT (dark_share["dense on"], dark_share["dense off"] + 0.3)
      << "drawn on a dense mesh, the edges darken the picture";
  EXPECT_EQ (dark_share["dense auto"], dark_share["dense off"]) << "auto: not drawn";
  EXPECT_GT (dark_share["coarse on"], dark_share["coarse off"] + 0.03);
  EXPECT_EQ (dark_share["coarse auto"], dark_share["coarse on"]) << "auto: drawn";
  EXPECT_EQ (exitCode (kBin + "/pcl_fan_mesh " + cloud_ + " " +
                       (dir_ / "bad.ply").string() +
                       " -q -edges sometimes 2> /dev/null"),
             1);
  EXPECT_FALSE (std::filesystem::exists (dir_ / "bad.ply"));
}
