/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh_tiles (out of core) against the in-memory FanMeshTiler, its memory, its
 * bad input.
 */

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/surface/fan_mesh_tiler.h>

#include <gtest/gtest.h>

#include "eval/mesh_metrics.h"
#include "eval/mesh_topology.h"
#include "eval/scan_simulator.h"
#include "fan_mesh_test_support.h"
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;
using namespace fan_mesh_test;

struct ToolRun {
  int exit_code = -1;
  long peak_rss_kb = 0; ///< of the tool's process alone (wait4)
  std::string out, err;
};

std::string
contentsOf (const fs::path& path)
{
  std::ifstream in (path);
  std::stringstream text;
  text << in.rdbuf();
  return (text.str());
}

/** Runs the tool (\a program: the tiles tool unless told) with \a args, its stdout and
 * stderr caught, its peak RSS measured; with \a terminate_after > 0, sent SIGTERM after
 * that many seconds. */
ToolRun
runTool (const std::vector<std::string>& args,
         const fs::path& folder,
         double terminate_after = 0.0,
         const std::string& program = FAN_MESH_TILES_TOOL)
{
  const fs::path out = folder / "tool.stdout", err = folder / "tool.stderr";
  std::vector<std::string> words{program};
  words.insert (words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& word : words)
    argv.push_back (word.data());
  argv.push_back (nullptr);
  ToolRun run;
  const pid_t child = fork();
  if (child == 0) {
    const int out_fd = open (out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = open (err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2 (out_fd, 1);
    dup2 (err_fd, 2);
    execv (argv[0], argv.data());
    _exit (127);
  }
  if (child > 0 && terminate_after > 0.0) {
    usleep (static_cast<useconds_t> (terminate_after * 1e6));
    kill (child, SIGTERM);
  }
  int status = 0;
  struct rusage usage {};
  if (child > 0 && wait4 (child, &status, 0, &usage) == child && WIFEXITED (status)) {
    run.exit_code = WEXITSTATUS (status);
    run.peak_rss_kb = usage.ru_maxrss;
  }
  run.out = contentsOf (out);
  run.err = contentsOf (err);
  fs::remove (out);
  fs::remove (err);
  return (run);
}

/** Runs the tool on \a input of \a folder into \a output there, with \a options (as
 * runTool, \a terminate_after too). */
ToolRun
meshIn (const fs::path& folder,
        const std::string& input,
        const std::string& output,
        const std::vector<std::string>& options,
        double terminate_after = 0.0)
{
  std::vector<std::string> args{(folder / input).string(), (folder / output).string()};
  args.insert (args.end(), options.begin(), options.end());
  return (runTool (args, folder, terminate_after));
}

/** Meshes \a input of \a folder into mesh.ply there (-memory_mb 16 -q), which must
 * succeed printing nothing, and reads the mesh into \a mesh. */
void
meshQuietly (const fs::path& folder,
             const std::string& input,
             fan_mesh_tools::TriangleSoup& mesh)
{
  const ToolRun run = meshIn (folder, input, "mesh.ply", {"-memory_mb", "16", "-q"});
  ASSERT_EQ (run.exit_code, 0) << run.err;
  EXPECT_TRUE (run.out.empty()) << "-q prints nothing: " << run.out;
  ASSERT_TRUE (readPlyMesh ((folder / "mesh.ply").string(), mesh));
}

/** The tile side and halo of the line "layout: tile T halo H ..." the tool printed. */
void
readLayout (const std::string& out, double& tile, double& halo)
{
  const std::size_t at = out.find ("layout: tile ");
  ASSERT_NE (at, std::string::npos) << out;
  ASSERT_EQ (std::sscanf (out.c_str() + at, "layout: tile %lf halo %lf", &tile, &halo),
             2);
}

/** \a cloud written to \a path as a binary PCD of double x, y, z, point i moved by
 * offset (i). \return the values written, in order. */
template <typename OffsetOf>
std::vector<double>
writeDoublePcd (const fs::path& path, const Cloud& cloud, const OffsetOf& offset)
{
  pcl::PCLPointCloud2 blob;
  blob.width = static_cast<pcl::uindex_t> (cloud.size());
  blob.height = 1;
  for (int a = 0; a < 3; ++a) {
    pcl::PCLPointField field;
    field.name = std::string (1, "xyz"[a]);
    field.offset = static_cast<pcl::uindex_t> (8 * a);
    field.datatype = pcl::PCLPointField::FLOAT64;
    field.count = 1;
    blob.fields.push_back (field);
  }
  blob.point_step = 24;
  blob.row_step = blob.point_step * blob.width;
  std::vector<double> values;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d at = offset (i);
    for (int a = 0; a < 3; ++a)
      values.push_back (static_cast<double> (cloud[i].data[a]) + at[a]);
  }
  blob.data.resize (values.size() * sizeof (double));
  std::memcpy (blob.data.data(), values.data(), blob.data.size());
  EXPECT_EQ (pcl::PCDWriter().writeBinary (path.string(), blob), 0);
  return (values);
}

/** Whether the binary PLY \a written's vertices are \a values, as double x, y, z. */
void
expectDoubleVertices (const std::string& written, const std::vector<double>& values)
{
  const std::size_t end = written.find ("end_header\n");
  ASSERT_NE (end, std::string::npos);
  EXPECT_NE (written.find ("property double x\nproperty double y\nproperty double z\n"),
             std::string::npos);
  ASSERT_GE (written.size(), end + 11 + values.size() * sizeof (double));
  EXPECT_EQ (std::memcmp (written.data() + end + 11,
                          values.data(),
                          values.size() * sizeof (double)),
             0)
      << "the output's vertices are the input's values";
}

/** A fresh folder for one test. */
fs::path
workFolder (const std::string& name)
{
  const fs::path folder = fs::path (FAN_MESH_BINARY_DIR) / "test" / "tiles_tool" / name;
  fs::remove_all (folder);
  fs::create_directories (folder);
  return (folder);
}

Cloud::Ptr
torusScan (std::size_t points)
{
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  return (Cloud::Ptr (new Cloud (fan_mesh_tools::scanToSize (
      *torus, fan_mesh_tools::viewsAround (*torus, 6), points))));
}

std::vector<std::string>
filesIn (const fs::path& folder)
{
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator (folder))
    names.push_back (entry.path().filename().string());
  std::sort (names.begin(), names.end());
  return (names);
}

/** A 300k-point torus scan in \a folder meshed within 24 MB, with \a options, into
 * torus.ply there (\a run), its peak RSS checked against the budget on top of the
 * process's own footprint (the tool on a 2k-point scan, with the same options). */
void
meshWithinBudget (const fs::path& folder,
                  const std::vector<std::string>& options,
                  Cloud::Ptr& cloud,
                  ToolRun& run)
{
  const Cloud::Ptr tiny = torusScan (2000);
  cloud = torusScan (300000);
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "tiny.pcd").string(), *tiny), 0);
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "torus.pcd").string(), *cloud), 0);
  std::vector<std::string> with_budget{"-memory_mb", "24"};
  with_budget.insert (with_budget.end(), options.begin(), options.end());
  const ToolRun baseline = meshIn (folder, "tiny.pcd", "tiny.ply", with_budget);
  ASSERT_EQ (baseline.exit_code, 0) << baseline.err;
  run = meshIn (folder, "torus.pcd", "torus.ply", with_budget);
  ASSERT_EQ (run.exit_code, 0) << run.err;
  std::cout << run.out << "peak RSS: tiny cloud " << baseline.peak_rss_kb / 1024.0
            << " MB, " << cloud->size() << " points " << run.peak_rss_kb / 1024.0
            << " MB (budget 24 MB)\n";
  EXPECT_LE (run.peak_rss_kb, baseline.peak_rss_kb + 24 * 1024);
}

/** The number of pieces of the line "points N, pieces P, ..." the tool printed. */
std::size_t
piecesOf (const std::string& out)
{
  std::size_t pieces = 0;
  const std::size_t at = out.find (", pieces ");
  if (at != std::string::npos)
    std::sscanf (out.c_str() + at + 2, "pieces %zu", &pieces);
  return (pieces);
}
} // namespace

TEST (FanMeshTilesTool, FansWithinTheBudgetAsTheInMemoryTiler)
{
  const fs::path folder = workFolder ("budget");
  Cloud::Ptr cloud;
  ToolRun run;
  ASSERT_NO_FATAL_FAILURE (meshWithinBudget (folder, {"-output", "fans"}, cloud, run));

  // The same layout in memory gives the same triangles.
  double tile = 0.0, halo = 0.0;
  ASSERT_NO_FATAL_FAILURE (readLayout (run.out, tile, halo));
  pcl::FanMeshTiler<pcl::PointXYZ> tiler;
  tiler.getReconstruction()->setOutputMode (
      pcl::FanMeshReconstruction<pcl::PointXYZ>::OutputMode::fans); // as the tool's
                                                                    // pieces
  tiler.setInputCloud (cloud);
  tiler.setTileSize (tile);
  tiler.setHalo (halo);
  pcl::PolygonMesh in_memory;
  tiler.reconstruct (in_memory);
  EXPECT_GE (tiler.getStatistics().pieces, 16u);

  fan_mesh_tools::TriangleSoup streamed;
  ASSERT_TRUE (readPlyMesh ((folder / "torus.ply").string(), streamed));
  ASSERT_EQ (streamed.vertices.size(), cloud->size());
  for (std::size_t i = 0; i < cloud->size(); i += 997)
    EXPECT_EQ (streamed.vertices[i], (*cloud)[i].getVector3fMap());
  const auto streamed_set = triangleSet (streamed),
             in_memory_set = triangleSet (in_memory.polygons);
  EXPECT_EQ (streamed_set.size(), streamed.triangles.size())
      << "a duplicate triangle survived";
  EXPECT_EQ (streamed_set, in_memory_set);
  EXPECT_EQ (
      filesIn (folder),
      (std::vector<std::string>{"tiny.pcd", "tiny.ply", "torus.pcd", "torus.ply"}));
}

/** The signed volume of \a mesh's triangles (positive when a closed mesh faces out). */
double
signedVolume (const fan_mesh_tools::TriangleSoup& mesh)
{
  double volume = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    volume += a.dot (b.cross (c)) / 6.0;
  }
  return (volume);
}

TEST (FanMeshTilesTool, ManifoldAcrossPiecesWithinTheBudget)
{
  // The default output: one manifold mesh across a hundred pieces, facing out as the
  // in-memory mesh does, with as many boundary loops.
  const fs::path folder = workFolder ("manifold");
  Cloud::Ptr cloud;
  ToolRun run;
  ASSERT_NO_FATAL_FAILURE (meshWithinBudget (folder, {}, cloud, run));
  EXPECT_GE (piecesOf (run.out), 50u) << run.out;
  EXPECT_NE (run.out.find (" 0 orientation conflicts"), std::string::npos) << run.out;

  fan_mesh_tools::TriangleSoup tiled;
  ASSERT_TRUE (readPlyMesh ((folder / "torus.ply").string(), tiled));
  const fan_mesh_tools::MeshTopology topology = fan_mesh_tools::measureTopology (tiled);
  expectManifold (topology);
  EXPECT_EQ (topology.components, 1u);
  EXPECT_GT (signedVolume (tiled), 0.0) << "a closed surface faces out";
  EXPECT_EQ (triangleSet (tiled).size(), tiled.triangles.size());

  // Against the whole cloud meshed in memory: as many triangles and loops, the same
  // area.
  pcl::FanMeshReconstruction<pcl::PointXYZ> whole;
  whole.setInputCloud (cloud);
  pcl::PolygonMesh in_memory;
  whole.reconstruct (in_memory);
  const fan_mesh_tools::MeshTopology reference =
      fan_mesh_tools::measureTopology (fan_mesh_tools::toTriangleSoup (in_memory));
  EXPECT_NEAR (static_cast<double> (tiled.triangles.size()),
               static_cast<double> (in_memory.polygons.size()),
               0.002 * static_cast<double> (in_memory.polygons.size()));
  EXPECT_NEAR (topology.area, reference.area, 0.002 * reference.area);
  EXPECT_LE (topology.boundary_loops, reference.boundary_loops + 2);
  std::cout << "tiled: " << tiled.triangles.size() << " triangles, "
            << topology.boundary_loops << " loops; in memory "
            << in_memory.polygons.size() << ", " << reference.boundary_loops << "\n";
  RecordProperty ("triangles", std::to_string (tiled.triangles.size()));
  RecordProperty ("boundary_loops", std::to_string (topology.boundary_loops));
  RecordProperty ("in_memory_boundary_loops",
                  std::to_string (reference.boundary_loops));
}

TEST (FanMeshTilesTool, OpenSurfaceFacesTheOriginAcrossEverySeam)
{
  // A wavy sheet 1 above the origin, cut into dozens of pieces: one component, every
  // triangle facing down to the origin (the file's origin is the viewpoint), whatever
  // piece gave it.
  const fs::path folder = workFolder ("open_sheet");
  Cloud::Ptr sheet (new Cloud);
  std::uint32_t state = 12345;
  const auto jitter = [&] {
    state = state * 1664525u + 1013904223u;
    return (static_cast<float> (state >> 8) / 16777216.0f - 0.5f);
  };
  const int side = 400;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const float x = (static_cast<float> (i) + 0.4f * jitter()) / side,
                  y = (static_cast<float> (j) + 0.4f * jitter()) / side;
      sheet->push_back (pcl::PointXYZ (
          x, y, 1.0f + 0.05f * std::sin (6.0f * x) * std::cos (5.0f * y)));
    }
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "sheet.pcd").string(), *sheet), 0);
  const ToolRun run = meshIn (folder, "sheet.pcd", "sheet.ply", {"-memory_mb", "16"});
  ASSERT_EQ (run.exit_code, 0) << run.err;
  EXPECT_GE (piecesOf (run.out), 16u) << run.out;
  fan_mesh_tools::TriangleSoup mesh;
  ASSERT_TRUE (readPlyMesh ((folder / "sheet.ply").string(), mesh));
  const fan_mesh_tools::MeshTopology topology = fan_mesh_tools::measureTopology (mesh);
  expectManifold (topology);
  EXPECT_EQ (topology.components, 1u);
  EXPECT_EQ (topology.boundary_loops, 1u) << "the sheet's border, no hole at a seam";
  std::size_t facing_up = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f a = mesh.vertices[t[0]];
    facing_up += (mesh.vertices[t[1]] - a).cross (mesh.vertices[t[2]] - a).z() > 0.0f;
  }
  EXPECT_EQ (facing_up, 0u) << "of " << mesh.triangles.size() << " triangles";
  EXPECT_GT (mesh.triangles.size(), 1.95 * sheet->size());
}

TEST (FanMeshTilesTool, BadInputFailsWithOneLineAndLeavesNothing)
{
  const fs::path folder = workFolder ("bad");
  const Cloud::Ptr cloud = torusScan (2000);
  ASSERT_EQ (pcl::io::savePCDFileASCII ((folder / "ascii.pcd").string(), *cloud), 0);
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "binary.pcd").string(), *cloud), 0);
  fs::copy_file (folder / "binary.pcd", folder / "truncated.pcd");
  fs::resize_file (folder / "truncated.pcd",
                   fs::file_size (folder / "binary.pcd") - 100);
  std::ofstream (folder / "garbage.ply") << "ply\nformat ascii 1.0\nend_header\n";
  std::ofstream (folder / "text.ply") << "not a ply\n";
  std::ofstream (folder / "zero.pcd");
  std::ofstream (folder / "zero.ply");
  fs::copy_file (folder / "binary.pcd", folder / "cloud.las");
  ASSERT_EQ (mkfifo ((folder / "fifo.pcd").c_str(), 0600), 0); // opening it would block
  std::ofstream (folder / "twice.ply")
      << "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
         "property float x\nproperty float y\nproperty float z\nend_header\n"
      << std::string (16, '\0');
  std::ofstream (folder / "no_format.ply")
      << "ply\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
         "end_header\n"
      << std::string (12, '\0');
  std::ofstream (folder / "negative.pcd")
      << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH -5\nHEIGHT 1\nPOINTS -5\nDATA binary\n"
      << std::string (60, '\0');
  const std::vector<std::string> inputs{"missing.pcd",
                                        "ascii.pcd",
                                        "truncated.pcd",
                                        "garbage.ply",
                                        "text.ply",
                                        "zero.pcd",
                                        "zero.ply",
                                        "cloud.las",
                                        "fifo.pcd",
                                        "twice.ply",
                                        "no_format.ply",
                                        "negative.pcd"};
  for (const std::string& input : inputs) {
    const ToolRun run = meshIn (folder, input, "out.ply", {"-memory_mb", "16"});
    EXPECT_EQ (run.exit_code, 1) << input;
    EXPECT_EQ (std::count (run.err.begin(), run.err.end(), '\n'), 1)
        << input << ": " << run.err;
  }
  // Malformed values, a tile smaller than its halo (runaway piece files), a budget
  // beyond the machine, an unknown option.
  for (const std::vector<std::string>& option : {std::vector<std::string>{"-k", "abc"},
                                                 {"-memory_mb", "1e400"},
                                                 {"-threads"},
                                                 {"-tile", "0.001"},
                                                 {"-memory_mb", "9999999"},
                                                 {"-foo"}}) {
    const ToolRun run = meshIn (folder, "binary.pcd", "out.ply", option);
    EXPECT_EQ (run.exit_code, 1) << option[0];
    EXPECT_EQ (std::count (run.err.begin(), run.err.end(), '\n'), 1)
        << option[0] << ": " << run.err;
  }
  // A halo as wide as the cloud: every piece holds all of it, more than a piece's share
  // of 4 MB.
  ASSERT_EQ (
      pcl::io::savePCDFileBinary ((folder / "larger.pcd").string(), *torusScan (6000)),
      0);
  const ToolRun small =
      meshIn (folder, "larger.pcd", "out.ply", {"-memory_mb", "4", "-halo", "5"});
  fs::remove (folder / "larger.pcd");
  EXPECT_EQ (small.exit_code, 1);
  EXPECT_NE (small.err.find ("the memory budget is too small"), std::string::npos)
      << small.err;
  EXPECT_EQ (std::count (small.err.begin(), small.err.end(), '\n'), 1) << small.err;
  // The output over the input: refused, the input intact.
  ASSERT_EQ (pcl::io::savePLYFileBinary ((folder / "binary.ply").string(), *cloud), 0);
  const auto before = fs::file_size (folder / "binary.ply");
  const ToolRun over = meshIn (folder, "binary.ply", "binary.ply", {});
  EXPECT_EQ (over.exit_code, 1);
  EXPECT_NE (over.err.find ("overwrite"), std::string::npos) << over.err;
  EXPECT_EQ (fs::file_size (folder / "binary.ply"), before);
  const ToolRun tiny_budget =
      meshIn (folder, "binary.pcd", "out.ply", {"-memory_mb", "1"});
  EXPECT_EQ (tiny_budget.exit_code, 1);
  EXPECT_EQ (filesIn (folder),
             (std::vector<std::string>{"ascii.pcd",
                                       "binary.pcd",
                                       "binary.ply",
                                       "cloud.las",
                                       "fifo.pcd",
                                       "garbage.ply",
                                       "negative.pcd",
                                       "no_format.ply",
                                       "text.ply",
                                       "truncated.pcd",
                                       "twice.ply",
                                       "zero.pcd",
                                       "zero.ply"}));
}

TEST (FanMeshTilesTool, TerminatedRunLeavesNothing)
{
  const fs::path folder = workFolder ("terminated");
  ASSERT_EQ (
      pcl::io::savePCDFileBinary ((folder / "torus.pcd").string(), *torusScan (300000)),
      0);
  // A small budget: many pieces, seconds of work; SIGTERM in the middle of it.
  const ToolRun run =
      meshIn (folder, "torus.pcd", "out.ply", {"-memory_mb", "24", "-q"}, 0.5);
  if (run.exit_code == 0)
    GTEST_SKIP() << "the run ended before the signal";
  EXPECT_EQ (run.exit_code, 1);
  EXPECT_NE (run.err.find ("interrupted"), std::string::npos) << run.err;
  EXPECT_EQ (filesIn (folder), (std::vector<std::string>{"torus.pcd"}));
}

TEST (FanMeshTilesTool, BinaryPlyInputMeshesAsPcd)
{
  const fs::path folder = workFolder ("ply");
  const Cloud::Ptr cloud = torusScan (30000);
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "torus.pcd").string(), *cloud), 0);
  ASSERT_EQ (pcl::io::savePLYFileBinary ((folder / "torus.ply").string(), *cloud), 0);
  std::set<std::array<pcl::index_t, 3>> sets[2];
  const std::string inputs[2] = {"torus.pcd", "torus.ply"};
  for (int i = 0; i < 2; ++i) {
    fan_mesh_tools::TriangleSoup mesh;
    ASSERT_NO_FATAL_FAILURE (meshQuietly (folder, inputs[i], mesh));
    sets[i] = triangleSet (mesh);
  }
  EXPECT_GT (sets[0].size(), 1.95 * cloud->size());
  EXPECT_EQ (sets[0], sets[1]);
}

TEST (FanMeshTilesTool, UtmDoubleInputMeshesAsAtTheOriginAndKeepsItsValues)
{
  // A scan with double x, y, z at UTM-like coordinates: as float, points 0.5 m apart
  // would be one. Streamed relative to an origin it meshes like the same scan near the
  // origin, and the output keeps the file's values as double.
  const fs::path folder = workFolder ("utm");
  const Cloud::Ptr cloud = torusScan (30000);
  const Eigen::Vector3d offset (500000.0, 5000000.0, 100.0);
  const std::vector<double> values = writeDoublePcd (
      folder / "utm.pcd", *cloud, [&] (std::size_t) { return (offset); });
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "near.pcd").string(), *cloud), 0);
  std::size_t triangles[2] = {0, 0};
  const std::string inputs[2] = {"near.pcd", "utm.pcd"};
  for (int i = 0; i < 2; ++i) {
    fan_mesh_tools::TriangleSoup mesh;
    ASSERT_NO_FATAL_FAILURE (meshQuietly (folder, inputs[i], mesh));
    triangles[i] = mesh.triangles.size();
  }
  EXPECT_GT (triangles[0], 1.95 * cloud->size());
  // The same scan, shifted by whole units: float rounds its relative positions a little
  // differently.
  EXPECT_NEAR (static_cast<double> (triangles[1]),
               static_cast<double> (triangles[0]),
               0.01 * static_cast<double> (triangles[0]));
  expectDoubleVertices (contentsOf (folder / "mesh.ply"), values);
}

TEST (FanMeshTilesTool, CloudsReachingFarFromTheirOriginMeshEachPieceAtItsTileCentre)
{
  // Two torus scans 4,000 km apart in double coordinates: relative to one origin, float
  // would round the far one's points to 0.5, far beyond their spacing. Each piece is
  // meshed relative to its own tile's centre, so each scan meshes as it does alone near
  // the origin, and the output keeps the file's values.
  const fs::path folder = workFolder ("far_reach");
  const Cloud::Ptr scan = torusScan (20000);
  Cloud both = *scan;
  both += *scan;
  const Eigen::Vector3d first (500000.0, 5000000.0, 100.0),
      second (4500000.0, 5000000.0, 100.0);
  const std::vector<double> values =
      writeDoublePcd (folder / "far.pcd", both, [&] (std::size_t i) {
        return (i < scan->size() ? first : second);
      });
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "near.pcd").string(), *scan), 0);
  fan_mesh_tools::TriangleSoup alone;
  ASSERT_NO_FATAL_FAILURE (meshQuietly (folder, "near.pcd", alone));
  // (Tiles are at least a millionth of the cloud's extent, 4 here: a piece holds a
  // scan.)
  const ToolRun run = meshIn (folder, "far.pcd", "mesh.ply", {"-memory_mb", "64"});
  ASSERT_EQ (run.exit_code, 0) << run.err;
  EXPECT_NE (run.out.find ("each piece at its own tile's centre"), std::string::npos)
      << run.out;
  fan_mesh_tools::TriangleSoup mesh;
  ASSERT_TRUE (readPlyMesh ((folder / "mesh.ply").string(), mesh));
  const double expected = static_cast<double> (alone.triangles.size());
  std::size_t of_second = 0; // triangles of the second scan
  for (const auto& t : mesh.triangles)
    of_second += *std::min_element (t.begin(), t.end()) >= scan->size();
  EXPECT_NEAR (
      static_cast<double> (mesh.triangles.size()), 2.0 * expected, 0.02 * expected);
  EXPECT_NEAR (static_cast<double> (of_second), expected, 0.01 * expected);
  expectDoubleVertices (contentsOf (folder / "mesh.ply"), values);
  // pcl_fan_mesh meshes the whole cloud relative to one origin, and says so.
  const ToolRun one =
      runTool ({(folder / "far.pcd").string(), (folder / "one.ply").string()},
               folder,
               0.0,
               FAN_MESH_TOOL);
  EXPECT_EQ (one.exit_code, 0) << one.err;
  EXPECT_NE (
      one.err.find ("warning: '" + (folder / "far.pcd").string() +
                    "' reaches 4e+06 from its origin along x, where float rounds"),
      std::string::npos)
      << one.err;
  EXPECT_NE (one.err.find ("pcl_fan_mesh_tiles"), std::string::npos) << one.err;
  RecordProperty ("triangles", std::to_string (mesh.triangles.size()));
  RecordProperty ("second_scan_triangles", std::to_string (of_second));
  RecordProperty ("alone", std::to_string (alone.triangles.size()));
}

TEST (FanMeshTilesTool, SameFileForAnyThreadCount)
{
  // The layout follows from the budget alone; 3 and 4 threads also mesh pieces with 2
  // threads each.
  const fs::path folder = workFolder ("threads");
  const Cloud::Ptr cloud = torusScan (60000);
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "torus.pcd").string(), *cloud), 0);
  std::string contents[4], layouts[4];
  for (int i = 0; i < 4; ++i) {
    const std::string out = "mesh" + std::to_string (i) + ".ply";
    const ToolRun run =
        meshIn (folder,
                "torus.pcd",
                out,
                {"-memory_mb", "16", "-threads", std::to_string (i + 1)});
    ASSERT_EQ (run.exit_code, 0) << run.err;
    const std::size_t at = run.out.find ("layout:");
    ASSERT_NE (at, std::string::npos) << run.out;
    layouts[i] = run.out.substr (at, run.out.find ('\n', at) - at);
    EXPECT_GE (piecesOf (run.out), 4u) << "the test needs several pieces";
    contents[i] = contentsOf (folder / out);
  }
  EXPECT_GT (contents[0].size(), 13 * 2 * cloud->size());
  for (int i = 1; i < 4; ++i) {
    EXPECT_EQ (layouts[i], layouts[0]) << i + 1 << " threads";
    EXPECT_TRUE (contents[i] == contents[0])
        << i + 1 << " threads wrote another file than 1";
  }
}

TEST (FanMeshTilesTool, SmallHaloLaysTheLargestTilesThatFit)
{
  // A halo this small would start the tile search at tiles of half of it: far more
  // tiles than a grid holds. The search starts at the smallest side the grid can hold
  // instead.
  const fs::path folder = workFolder ("small_halo");
  const Cloud::Ptr cloud = torusScan (60000);
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "torus.pcd").string(), *cloud), 0);
  const ToolRun run =
      meshIn (folder, "torus.pcd", "mesh.ply", {"-memory_mb", "16", "-halo", "0.0005"});
  ASSERT_EQ (run.exit_code, 0) << run.err;
  double tile = 0.0, halo = 0.0;
  ASSERT_NO_FATAL_FAILURE (readLayout (run.out, tile, halo));
  EXPECT_DOUBLE_EQ (halo, 0.0005);
  EXPECT_GT (tile, 0.1)
      << "the tiles are as large as the budget allows, not as small as the halo";
  pcl::PolygonMesh mesh;
  ASSERT_EQ (pcl::io::loadPLYFile ((folder / "mesh.ply").string(), mesh), 0);
  EXPECT_GT (mesh.polygons.size(), 1.9 * cloud->size());
}

TEST (FanMeshTilesTool, AStrayPointChangesNeitherTheLayoutNorATriangle)
{
  // One point at 1e9 beside a torus: the tiles still cover the torus (the point falls
  // in an outer tile and is meshed apart), within the same budget.
  const fs::path folder = workFolder ("stray_point");
  const Cloud::Ptr cloud = torusScan (60000);
  Cloud::Ptr stray (new Cloud (*cloud));
  stray->push_back (pcl::PointXYZ (1e9f, 1e9f, 1e9f));
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "torus.pcd").string(), *cloud), 0);
  ASSERT_EQ (pcl::io::savePCDFileBinary ((folder / "stray.pcd").string(), *stray), 0);
  double tiles[2], halos[2];
  fan_mesh_tools::TriangleSoup meshes[2];
  const char* inputs[2] = {"torus.pcd", "stray.pcd"};
  for (int i = 0; i < 2; ++i) {
    const ToolRun run = meshIn (folder, inputs[i], "mesh.ply", {"-memory_mb", "16"});
    ASSERT_EQ (run.exit_code, 0) << run.err;
    readLayout (run.out, tiles[i], halos[i]);
    ASSERT_TRUE (readPlyMesh ((folder / "mesh.ply").string(), meshes[i]));
  }
  EXPECT_EQ (tiles[1], tiles[0]);
  EXPECT_EQ (halos[1], halos[0]);
  ASSERT_GT (meshes[0].triangles.size(), cloud->size());
  EXPECT_EQ (meshes[1].triangles, meshes[0].triangles);
}
