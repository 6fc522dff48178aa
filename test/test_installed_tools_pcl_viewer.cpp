/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

// What pcl_viewer (Debian's pcl-tools, PCL 1.13) shows of the meshes the installed
// pcl_fan_mesh writes, under xvfb-run: screenshots of its window (ImageMagick import,
// the window found with xdotool; test/pcl_viewer/screenshot_pcl_viewer.sh) and the
// share of the window that is not the black background.
//
// pcl_viewer frames its camera on the first .pcd it opens, never on a .vtk: a .vtk
// opened alone is seen from PCLVisualizer's default camera (at the origin, looking
// along +z), whoever wrote it (PCL's own pcl_ply2vtk too), so the scanned torus,
// centred on the origin, shows a black window until 'r' resets the camera. The tests
// show that the reset frames our file as it frames PCL's own file of the same mesh
// (float and double points), and that opening the mesh with its cloud frames it at
// once. The camera pcl_fan_mesh -viewer_cam writes frames it on open, with pcl_viewer's
// -cam. pcl_viewer does not open PLY at all ("No .PCD or .VTK file given"): the last
// test checks that, as doc/cli.md says it. Skips when pcl_viewer, xvfb-run, import or
// xdotool is absent.
#include <pcl/io/pcd_io.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "render_test_support.h"
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>

namespace {

const std::string kBin = FAN_MESH_INSTALLED_BIN_DIR;
const std::string kScreenshot =
    std::string (FAN_MESH_SOURCE_DIR) + "/test/pcl_viewer/screenshot_pcl_viewer.sh";

/** The share of the window that must be lit for a mesh to count as shown: the framed
 * torus lights about 23 % of it, the unframed one under 1 % (the window's text). */
constexpr double kShown = 0.05;

class PclViewerShowsWrittenMesh : public ::testing::Test {
protected:
  void
  SetUp () override
  {
    for (const char* program : {"pcl_viewer", "xvfb-run", "import", "xdotool"})
      if (!render_test::hasProgram (program))
        GTEST_SKIP() << program
                     << " is not installed (apt-get install pcl-tools xvfb imagemagick "
                        "xdotool): cannot look at pcl_viewer's window";
    // A folder per test: ctest runs the tests side by side (-j).
    dir_ = std::filesystem::path (FAN_MESH_BINARY_DIR) / "test" / "pcl_viewer" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all (dir_);
    std::filesystem::create_directories (dir_);
    cloud_ = path ("torus.pcd");
    ASSERT_EQ (run (kBin + "/pcl_fan_mesh_scan torus " + cloud_ +
                    " -points 60000 -views 6 > /dev/null"),
               0);
  }

  std::string
  path (const std::string& name) const
  {
    return ((dir_ / name).string());
  }

  /** The exit status of \a command run by the shell (-1 when it did not exit). */
  static int
  run (const std::string& command)
  {
    const int status = std::system (command.c_str());
    return (WIFEXITED (status) ? WEXITSTATUS (status) : -1);
  }

  /** The window of pcl_viewer opening \a files on a fresh 1280x1024 X server, \a key
   * (or "none") pressed until kShown of it is lit or 20 s have passed. Tries three X
   * servers when no window shows: xvfb-run -a can hand a display to two runs at once.
   */
  render_test::PngFacts
  screenshot (const std::string& name,
              const std::string& key,
              std::initializer_list<std::string> files) const
  {
    std::string command = "xvfb-run -a -s '-screen 0 1280x1024x24' bash " +
                          kScreenshot + ' ' + path (name) + ' ' + key + ' ' +
                          std::to_string (kShown);
    for (const std::string& file : files)
      command += ' ' + file;
    int status = 2;
    for (int attempt = 0; attempt < 3 && status == 2; ++attempt)
      status = run (command);
    EXPECT_EQ (status, 0) << "screenshot of pcl_viewer failed: " << command;
    return (render_test::readPng (path (name)));
  }

  /** pcl_fan_mesh's mesh of the torus as \a name (.vtk or .ply, binary). */
  std::string
  mesh (const std::string& name, const std::string& cloud) const
  {
    const std::string out = path (name);
    EXPECT_EQ (run (kBin + "/pcl_fan_mesh " + cloud + ' ' + out + " -q"), 0);
    return (out);
  }

  std::filesystem::path dir_;
  std::string cloud_;
};

/** The window of a framed mesh: the mesh shows, and so does the background around it.
 */
void
expectFramed (const render_test::PngFacts& window, const std::string& what)
{
  EXPECT_EQ (window.width, 640) << what << ": half the screen, pcl_viewer's window";
  EXPECT_EQ (window.height, 512) << what;
  EXPECT_GT (window.non_black_share, kShown) << what << ": the mesh shows";
  EXPECT_LT (window.non_black_share, 0.9)
      << what << ": the background shows around it (not seen from inside)";
}

/** \a cloud (float x, y, z) as \a path with double x, y, z moved by \a offset: a cloud
 * in UTM-like coordinates, whose decimals only double holds. */
void
writeDoubleCloud (const std::string& cloud,
                  const std::string& path,
                  const double offset[3])
{
  pcl::PointCloud<pcl::PointXYZ> points;
  ASSERT_EQ (pcl::io::loadPCDFile (cloud, points), 0);
  pcl::PCLPointCloud2 blob;
  for (int a = 0; a < 3; ++a) {
    pcl::PCLPointField field;
    field.name = std::string (1, static_cast<char> ('x' + a));
    field.offset = static_cast<pcl::uindex_t> (a * sizeof (double));
    field.datatype = pcl::PCLPointField::FLOAT64;
    field.count = 1;
    blob.fields.push_back (field);
  }
  blob.width = static_cast<pcl::uindex_t> (points.size());
  blob.height = 1;
  blob.point_step = 3 * sizeof (double);
  blob.row_step = blob.point_step * blob.width;
  blob.is_dense = true;
  blob.data.resize (blob.row_step);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double xyz[3] = {
        points[i].x + offset[0], points[i].y + offset[1], points[i].z + offset[2]};
    std::memcpy (blob.data.data() + i * blob.point_step, xyz, sizeof (xyz));
  }
  ASSERT_EQ (pcl::PCDWriter().writeBinary (path, blob), 0);
}

} // namespace

TEST_F (PclViewerShowsWrittenMesh, VtkWithTheCameraPclFanMeshWritesIsFramedOnOpen)
{
  // -viewer_cam writes the camera of -png for pcl_viewer's -cam: no key is pressed.
  const std::string vtk = path ("torus.vtk"), cam = path ("torus.cam");
  ASSERT_EQ (run (kBin + "/pcl_fan_mesh " + cloud_ + ' ' + vtk + " -viewer_cam " + cam +
                  " -png_size 640x512 -q"),
             0);
  const render_test::PngFacts window =
      screenshot ("with_camera.png", "none", {vtk, "-cam", cam});
  expectFramed (window, "our .vtk opened with -cam of its -viewer_cam file");
  const render_test::PngFacts alone = screenshot ("alone.png", "none", {vtk});
  EXPECT_LT (alone.non_black_share, kShown)
      << "without the camera, pcl_viewer looks from inside the torus: if this changes, "
         "doc/cli.md's account of pcl_viewer's camera is out of date";
}

TEST_F (PclViewerShowsWrittenMesh, VtkFramedByCameraResetAsPclsOwnVtkOfTheMesh)
{
  const std::string vtk = mesh ("torus.vtk", cloud_);
  const render_test::PngFacts ours = screenshot ("ours.png", "r", {vtk});
  expectFramed (ours, "our .vtk after 'r'");
  if (!render_test::hasProgram ("pcl_ply2vtk"))
    GTEST_SKIP() << "pcl_ply2vtk is not installed: no PCL-written .vtk to compare with";
  const std::string pcl_vtk = path ("torus_pcl.vtk");
  ASSERT_EQ (run ("pcl_ply2vtk " + mesh ("torus.ply", cloud_) + ' ' + pcl_vtk +
                  " > /dev/null"),
             0);
  const render_test::PngFacts pcls = screenshot ("pcl.png", "r", {pcl_vtk});
  expectFramed (pcls, "pcl_ply2vtk's .vtk after 'r'");
  EXPECT_NEAR (ours.non_black_share, pcls.non_black_share, 0.05 * pcls.non_black_share)
      << "the same mesh shows the same from our file and from PCL's";
}

TEST_F (PclViewerShowsWrittenMesh, VtkOfDoublePointsFramedByCameraReset)
{
  const double utm[3] = {500000.0, 5400000.0, 300.0};
  const std::string cloud = path ("torus_utm.pcd");
  ASSERT_NO_FATAL_FAILURE (writeDoubleCloud (cloud_, cloud, utm));
  const std::string vtk = mesh ("torus_utm.vtk", cloud);
  std::ifstream file (vtk, std::ios::binary);
  std::string line;
  while (std::getline (file, line) && line.rfind ("POINTS ", 0) != 0)
    ;
  EXPECT_EQ (line.substr (line.rfind (' ') + 1), "double")
      << "the cloud's double x, y, z are written as double: " << line;
  expectFramed (screenshot ("utm.png", "r", {vtk}), "our double .vtk after 'r'");
}

TEST_F (PclViewerShowsWrittenMesh, VtkOpenedWithItsCloudFramedAtOnce)
{
  const std::string vtk = mesh ("torus.vtk", cloud_);
  expectFramed (screenshot ("with_cloud.png", "none", {cloud_, vtk}),
                "pcl_viewer cloud.pcd mesh.vtk, no key");
}

TEST_F (PclViewerShowsWrittenMesh, PlyRefusedByPclViewer)
{
  const std::string ply = mesh ("torus.ply", cloud_);
  const std::string log = path ("ply.log");
  EXPECT_NE (run ("pcl_viewer " + ply + " > " + log + " 2>&1"), 0);
  std::ifstream file (log);
  const std::string said (std::istreambuf_iterator<char> (file), {});
  EXPECT_NE (said.find ("No .PCD or .VTK file given"), std::string::npos) << said;
}
