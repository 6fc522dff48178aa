/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Mesh saving of the tools: the writers that keep every digit and field (OBJ, STL,
 * VTK), the checks before the meshing, atomic writing and its temporary files.
 */

#include <pcl/common/io.h>
#include <pcl/io/vtk_lib_io.h>
#include <pcl/conversions.h>

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt64Array.h>
#include <vtkTypeUInt64Array.h>

#include "io/mesh_io.h"
#include "mesh_io_test_support.h"
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

namespace {
using mesh_io_test::loadsText;
using mesh_io_test::scratch;
using mesh_io_test::write;

/** The cloud of \a text (written to the scratch file \a name and loaded) with the
 * triangle (0, 1, 2). */
pcl::PolygonMesh
triangleOf (const std::string& name, const std::string& text)
{
  pcl::PolygonMesh mesh;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  EXPECT_TRUE (loadsText (name, text, mesh.cloud, cloud));
  pcl::Vertices t;
  t.vertices = {0, 1, 2};
  mesh.polygons.push_back (t);
  return (mesh);
}
/** \a mesh saved (saveMesh) as the VTK file \a path, text or binary, and read back by
 * VTK. */
vtkSmartPointer<vtkPolyData>
savedAsVtk (const pcl::PolygonMesh& mesh, const std::string& path, bool ascii)
{
  std::string error;
  EXPECT_TRUE (fan_mesh_tools::saveMesh (path, mesh, ascii, error)) << error;
  vtkNew<vtkPolyDataReader> reader;
  reader->SetFileName (path.c_str());
  reader->Update();
  return (reader->GetOutput());
}
/** The triangle (0, 1, 2) on \a points, each point also holding the fields \a extra (a
 * name and a type, one value each), whose bytes are \a values, one point after the
 * other. */
pcl::PolygonMesh
triangleWithFields (const pcl::PointCloud<pcl::PointXYZ>& points,
                    const std::vector<std::pair<std::string, std::uint8_t>>& extra,
                    const std::vector<std::uint8_t>& values)
{
  pcl::PCLPointCloud2 xyz, fields;
  pcl::toPCLPointCloud2 (points, xyz);
  fields.width = xyz.width;
  fields.height = xyz.height;
  for (const auto& [name, type] : extra) {
    pcl::PCLPointField field;
    field.name = name;
    field.datatype = type;
    field.offset = fields.point_step;
    field.count = 1;
    fields.fields.push_back (field);
    fields.point_step += static_cast<pcl::uindex_t> (pcl::getFieldSize (type));
  }
  fields.row_step = fields.point_step * fields.width;
  fields.data = values;
  EXPECT_EQ (values.size(), points.size() * fields.point_step);
  pcl::PolygonMesh mesh;
  EXPECT_TRUE (pcl::concatenateFields (xyz, fields, mesh.cloud));
  pcl::Vertices t;
  t.vertices = {0, 1, 2};
  mesh.polygons.push_back (t);
  return (mesh);
}
} // namespace

TEST (MeshIo, ObjAndStlKeepDoublePositions)
{
  // Double x, y, z (a PLY of doubles): OBJ writes every digit, STL (a float format) the
  // float.
  const pcl::PolygonMesh mesh =
      triangleOf ("doubles.ply",
                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty double "
                  "x\nproperty double y\nproperty double z\n"
                  "end_header\n5000000.25 4000000.125 10.5\n5000001.75 4000000.5 "
                  "11\n5000000.5 4000001.5 12\n");
  ASSERT_EQ (mesh.cloud.width * mesh.cloud.height, 3u);
  std::string error;
  const std::string obj = scratch ("doubles.obj"), stl = scratch ("doubles.stl");
  ASSERT_TRUE (fan_mesh_tools::saveMesh (obj, mesh, false, error)) << error;
  std::ifstream obj_in (obj);
  std::string line, first_vertex;
  while (std::getline (obj_in, line) && first_vertex.empty())
    if (line.rfind ("v ", 0) == 0)
      first_vertex = line;
  EXPECT_EQ (first_vertex, "v 5000000.25 4000000.125 10.5");
  ASSERT_TRUE (fan_mesh_tools::saveMesh (stl, mesh, true, error)) << error; // ASCII STL
  std::ifstream stl_in (stl);
  double x = 0.0, y = 0.0, z = 0.0;
  while (stl_in >> line)
    if (line == "vertex" && stl_in >> x >> y >> z)
      break;
  EXPECT_NEAR (x, 5000000.25, 0.5);
  EXPECT_NEAR (y, 4000000.125, 0.5);
  EXPECT_NEAR (z, 10.5, 1e-3);
}

TEST (MeshIo, VtkKeepsEveryDigitAndEveryField)
{
  // UTM-like double x, y, float z with a digit float rounds in text to 6 digits,
  // colour, normals, an intensity and a label: text and binary VTK give them back
  // exactly, PCL's reader the mesh.
  const pcl::PolygonMesh mesh =
      triangleOf ("fields.pcd",
                  "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb normal_x normal_y "
                  "normal_z intensity label\n"
                  "SIZE 8 8 4 4 4 4 4 4 4\nTYPE F F F U F F F F U\nCOUNT 1 1 1 1 1 1 1 "
                  "1 1\nWIDTH 3\nHEIGHT 1\n"
                  "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                  "5000000.25 4000000.125 10.123456 16711935 0 0 1 0.125 7\n"
                  "5000001.75 4000000.5 11.5 65280 0 0.6 0.8 1.5 8\n"
                  "5000000.5 4000001.5 12.25 255 1 0 0 2.75 4000000000\n");
  ASSERT_EQ (mesh.cloud.width * mesh.cloud.height, 3u);
  std::string error;
  const double x[3] = {5000000.25, 5000001.75, 5000000.5},
               y[3] = {4000000.125, 4000000.5, 4000001.5};
  const float z[3] = {10.123456f, 11.5f, 12.25f}, intensity[3] = {0.125f, 1.5f, 2.75f};
  const unsigned int label[3] = {7, 8, 4000000000u};
  const unsigned char colour[3][3] = {{255, 0, 255}, {0, 255, 0}, {0, 0, 255}};
  for (const bool ascii : {true, false}) {
    const std::string path = scratch (ascii ? "fields_ascii.vtk" : "fields_binary.vtk");
    const vtkSmartPointer<vtkPolyData> data = savedAsVtk (mesh, path, ascii);
    ASSERT_EQ (data->GetNumberOfPoints(), 3) << path;
    EXPECT_EQ (data->GetPoints()->GetDataType(), VTK_DOUBLE) << path;
    ASSERT_EQ (data->GetNumberOfPolys(), 1) << path;
    vtkDataArray* colours = data->GetPointData()->GetScalars ("Colors");
    vtkDataArray* normals = data->GetPointData()->GetNormals();
    vtkDataArray* intensities = data->GetPointData()->GetArray ("intensity");
    vtkDataArray* labels = data->GetPointData()->GetArray ("label");
    ASSERT_TRUE (colours && normals && intensities && labels) << path;
    EXPECT_EQ (labels->GetDataType(), VTK_UNSIGNED_INT) << path;
    for (vtkIdType i = 0; i < 3; ++i) {
      double p[3];
      data->GetPoint (i, p);
      EXPECT_EQ (p[0], x[i]) << path;
      EXPECT_EQ (p[1], y[i]) << path;
      EXPECT_EQ (static_cast<float> (p[2]), z[i]) << path;
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ (colours->GetComponent (i, c), colour[i][c])
            << path << " point " << i;
      EXPECT_EQ (static_cast<float> (intensities->GetComponent (i, 0)), intensity[i])
          << path;
      EXPECT_EQ (static_cast<unsigned int> (labels->GetComponent (i, 0)), label[i])
          << path;
    }
    EXPECT_FLOAT_EQ (static_cast<float> (normals->GetComponent (1, 1)), 0.6f) << path;
    vtkIdType corners = 0;
    const vtkIdType* corner = nullptr;
    data->GetPolys()->InitTraversal();
    ASSERT_TRUE (data->GetPolys()->GetNextCell (corners, corner)) << path;
    ASSERT_EQ (corners, 3) << path;
    EXPECT_EQ (corner[0], 0);
    EXPECT_EQ (corner[2], 2);
    // PCL's VTK reader (pcl_viewer's) takes the file: the triangle and the colour.
    pcl::PolygonMesh back;
    ASSERT_GT (pcl::io::loadPolygonFileVTK (path, back), 0) << path;
    EXPECT_EQ (back.polygons.size(), 1u) << path;
    int rgb = pcl::getFieldIndex (back.cloud, "rgb");
    if (rgb < 0)
      rgb = pcl::getFieldIndex (back.cloud, "rgba");
    ASSERT_GE (rgb, 0) << path;
    std::uint32_t packed = 0;
    std::memcpy (&packed,
                 back.cloud.data.data() + back.cloud.fields[rgb].offset,
                 sizeof (packed));
    EXPECT_EQ (packed & 0xffffffu, 0xff00ffu) << path;
  }
}

TEST (MeshIo, SixtyFourBitFieldsGoToVtkAndAreRefusedForPlyBeforeMeshing)
{
  // 64-bit integers beyond float and double (a time stamp in ns, a serial number), set
  // in the cloud itself (PCL's text PCD reader goes through double).
  const long long stamp[3] = {-9007199254740993LL, 1700000000123456789LL, 3};
  const unsigned long long serial[3] = {18446744073709551615ULL, 1, 2};
  pcl::PointCloud<pcl::PointXYZ> points;
  points.push_back (pcl::PointXYZ (0, 0, 0));
  points.push_back (pcl::PointXYZ (1, 0, 0));
  points.push_back (pcl::PointXYZ (0, 1, 0));
  std::vector<std::uint8_t> values (48);
  for (int i = 0; i < 3; ++i) {
    std::memcpy (values.data() + 16 * i, &stamp[i], 8);
    std::memcpy (values.data() + 16 * i + 8, &serial[i], 8);
  }
  const pcl::PolygonMesh mesh = triangleWithFields (
      points,
      {{"stamp", pcl::PCLPointField::INT64}, {"serial", pcl::PCLPointField::UINT64}},
      values);
  std::string error;
  EXPECT_FALSE (fan_mesh_tools::checkMeshFields ("out.ply", mesh.cloud, false, error));
  EXPECT_NE (error.find ("'stamp' holds 64-bit integers"), std::string::npos) << error;
  EXPECT_TRUE (fan_mesh_tools::checkMeshFields ("out.vtk", mesh.cloud, true, error))
      << error;
  EXPECT_TRUE (fan_mesh_tools::checkMeshFields ("out.obj", mesh.cloud, true, error))
      << error;
  const std::string ply = scratch ("wide.ply");
  std::filesystem::remove (ply);
  EXPECT_FALSE (fan_mesh_tools::saveMesh (ply, mesh, false, error));
  EXPECT_FALSE (std::filesystem::exists (ply));
  for (const bool ascii : {true, false}) {
    const std::string path = scratch (ascii ? "wide_ascii.vtk" : "wide_binary.vtk");
    const vtkSmartPointer<vtkPolyData> data = savedAsVtk (mesh, path, ascii);
    ASSERT_EQ (data->GetNumberOfPoints(), 3) << path;
    auto* stamps =
        vtkTypeInt64Array::SafeDownCast (data->GetPointData()->GetArray ("stamp"));
    auto* serials =
        vtkTypeUInt64Array::SafeDownCast (data->GetPointData()->GetArray ("serial"));
    ASSERT_TRUE (stamps && serials) << path;
    for (vtkIdType i = 0; i < 3; ++i) {
      EXPECT_EQ (stamps->GetValue (i), stamp[i]) << path;
      EXPECT_EQ (serials->GetValue (i), serial[i]) << path;
    }
  }
}

TEST (MeshIo, TextVtkRefusesNonFiniteValuesAndFieldNamesAreEncoded)
{
  // A point with NaN x, y, z (an organized scan's missing point) and a field whose name
  // VTK's files spell %-encoded: binary VTK takes both; text VTK, whose reader stops at
  // "nan", refuses at once.
  pcl::PointCloud<pcl::PointXYZ> points;
  points.push_back (pcl::PointXYZ (0, 0, 0));
  points.push_back (pcl::PointXYZ (1, 0, 0));
  points.push_back (pcl::PointXYZ (0, 1, 0));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  points.push_back (pcl::PointXYZ (nan, nan, nan));
  const std::uint32_t returns[4] = {7, 8, 9, 10};
  std::vector<std::uint8_t> values (16);
  std::memcpy (values.data(), returns, 16);
  const pcl::PolygonMesh mesh = triangleWithFields (
      points, {{"return 100%", pcl::PCLPointField::UINT32}}, values);
  std::string error;
  EXPECT_FALSE (fan_mesh_tools::checkMeshFields ("out.vtk", mesh.cloud, true, error));
  EXPECT_NE (error.find ("point 3 has a non-finite 'x'"), std::string::npos) << error;
  const std::string text = scratch ("nan_ascii.vtk");
  std::filesystem::remove (text);
  EXPECT_FALSE (fan_mesh_tools::saveMesh (text, mesh, true, error));
  EXPECT_FALSE (std::filesystem::exists (text));
  EXPECT_TRUE (fan_mesh_tools::checkMeshFields ("out.vtk", mesh.cloud, false, error))
      << error;
  const vtkSmartPointer<vtkPolyData> data =
      savedAsVtk (mesh, scratch ("nan_binary.vtk"), false);
  ASSERT_EQ (data->GetNumberOfPoints(), 4);
  double p[3];
  data->GetPoint (3, p);
  EXPECT_TRUE (std::isnan (p[0]));
  vtkDataArray* read_returns = data->GetPointData()->GetArray ("return 100%");
  ASSERT_NE (read_returns, nullptr);
  EXPECT_EQ (read_returns->GetComponent (3, 0), 10.0);
}

TEST (MeshIo, SavesAtomicallyAndRefusesBadTargets)
{
  pcl::PointCloud<pcl::PointXYZ> points;
  points.push_back (pcl::PointXYZ (0, 0, 0));
  points.push_back (pcl::PointXYZ (1, 0, 0));
  points.push_back (pcl::PointXYZ (0, 1, 0));
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2 (points, mesh.cloud);
  pcl::Vertices t;
  t.vertices = {0, 1, 2};
  mesh.polygons.push_back (t);
  std::string error;
  for (const std::string ext : {"ply", "vtk", "obj", "stl"}) {
    const std::string path = scratch ("mesh." + ext);
    std::filesystem::remove (path);
    EXPECT_TRUE (fan_mesh_tools::saveMesh (path, mesh, false, error))
        << ext << ": " << error;
    EXPECT_GT (std::filesystem::file_size (path), 0u) << ext;
  }
  const std::string folder =
      std::filesystem::path (scratch ("x")).parent_path().string();
  for (const auto& entry : std::filesystem::directory_iterator (folder))
    EXPECT_EQ (entry.path().filename().string().find (".tmp"), std::string::npos)
        << "temporary left: " << entry.path();
  EXPECT_FALSE (fan_mesh_tools::saveMesh (scratch ("mesh.xyz"), mesh, false, error));
  EXPECT_FALSE (
      fan_mesh_tools::saveMesh ("/nonexistent-folder/mesh.ply", mesh, false, error));
  EXPECT_FALSE (std::filesystem::exists ("/nonexistent-folder/mesh.ply"));
  // A folder as the target, and a target name as long as a folder takes (the
  // temporary's is shorter).
  std::filesystem::create_directories (scratch ("folder.ply"));
  EXPECT_FALSE (fan_mesh_tools::saveMesh (scratch ("folder.ply"), mesh, false, error));
  EXPECT_NE (error.find ("is a folder"), std::string::npos) << error;
  const std::string long_name = scratch (std::string (250, 'a') + ".ply");
  EXPECT_TRUE (fan_mesh_tools::saveMesh (long_name, mesh, false, error)) << error;
  std::filesystem::remove (long_name);
}

TEST (MeshIo, TemporaryFileIsRemovedUnlessCommittedAndOnASignal)
{
  // A folder of its own: the temporaries it makes are no other test's leftovers (ctest
  // runs the tests side by side).
  const std::filesystem::path own (scratch ("temporaries"));
  std::filesystem::create_directories (own);
  const std::string target = (own / "atomic.ply").string();
  std::filesystem::remove (target);
  std::string error;
  std::filesystem::path left;
  {
    const fan_mesh_tools::TemporaryFile temporary (target, ".tmp", ".ply", true);
    left = temporary.path();
    EXPECT_EQ (left.parent_path(), std::filesystem::path (target).parent_path());
    EXPECT_EQ (left.filename().string().rfind (".atomic.tmp", 0), 0u) << left;
    write (left.string(), "partial");
  }
  EXPECT_FALSE (std::filesystem::exists (left)) << "not committed: removed";
  {
    fan_mesh_tools::TemporaryFile temporary (target, ".tmp", ".ply", true);
    write (temporary.path().string(), "whole");
    ASSERT_TRUE (temporary.commit (error)) << error;
  }
  EXPECT_TRUE (std::filesystem::exists (target));
  // A folder of files, as the tiles tool's scratch folder, goes with all in it.
  {
    const fan_mesh_tools::TemporaryFile folder (target, ".tiles", "", false);
    left = folder.path();
    std::filesystem::create_directory (left);
    write ((left / "piece").string(), "points");
  }
  EXPECT_FALSE (std::filesystem::exists (left));
  // Each signal that ends the program while it writes (SIGQUIT, SIGPIPE ... too)
  // removes the registered temporary, and the program still ends by that signal.
  for (const int signal : fan_mesh_tools::stopSignals()) {
    const pid_t child = fork();
    if (child == 0) {
      const struct rlimit no_core {
        0, 0
      };
      setrlimit (RLIMIT_CORE, &no_core); // SIGQUIT's default action dumps core
      fan_mesh_tools::removeTemporaryOnSignal();
      const fan_mesh_tools::TemporaryFile temporary (target, ".tmp", ".ply", true);
      write (temporary.path().string(), "partial");
      std::raise (signal);
      _exit (0);
    }
    int status = 0;
    ASSERT_EQ (waitpid (child, &status, 0), child);
    EXPECT_TRUE (WIFSIGNALED (status) && WTERMSIG (status) == signal)
        << strsignal (signal);
    const std::string leftover =
        "." + std::string ("atomic") + ".tmp" + std::to_string (child) + ".ply";
    EXPECT_FALSE (std::filesystem::exists (
        std::filesystem::path (target).parent_path() / leftover))
        << leftover << " after " << strsignal (signal);
  }
  // Temporaries of the same name left by a process that no longer exists (a run killed
  // by SIGKILL) go when the next one starts; a live process' and other names stay.
  {
    const pid_t gone = fork();
    if (gone == 0)
      _exit (0);
    int reaped = 0;
    ASSERT_EQ (waitpid (gone, &reaped, 0), gone);
    const std::filesystem::path folder = std::filesystem::path (target).parent_path();
    const std::string dead = ".atomic.tmp" + std::to_string (gone) + ".ply",
                      dead_folder = ".atomic.tiles" + std::to_string (gone),
                      live = ".atomic.tmp1.ply",
                      other = ".other.tmp" + std::to_string (gone) + ".ply";
    for (const std::string& name : {dead, live, other})
      write ((folder / name).string(), "left");
    std::filesystem::create_directory (folder / dead_folder);
    write ((folder / dead_folder / "piece").string(), "left");
    {
      const fan_mesh_tools::TemporaryFile next (target, ".tmp", ".ply", false);
      const fan_mesh_tools::TemporaryFile next_folder (target, ".tiles", "", false);
    }
    EXPECT_FALSE (std::filesystem::exists (folder / dead)) << "a dead run's temporary";
    EXPECT_FALSE (std::filesystem::exists (folder / dead_folder))
        << "a dead run's folder";
    EXPECT_TRUE (std::filesystem::exists (folder / live)) << "process 1 lives";
    EXPECT_TRUE (std::filesystem::exists (folder / other)) << "another target's";
    std::filesystem::remove (folder / live);
    std::filesystem::remove (folder / other);
  }
  // Beyond `ulimit -f`, a write fails with EFBIG (SIGXFSZ is ignored) and says so.
  const pid_t child = fork();
  if (child == 0) {
    const struct rlimit small {
      4096, 4096
    };
    setrlimit (RLIMIT_FSIZE, &small);
    fan_mesh_tools::removeTemporaryOnSignal();
    std::FILE* file = std::fopen ((target + ".big").c_str(), "w");
    const std::string block (65536, 'x');
    const bool failed =
        std::fwrite (block.data(), 1, block.size(), file) < block.size() ||
        std::fflush (file) != 0;
    const std::string why = fan_mesh_tools::writeFailure();
    std::fclose (file);
    std::remove ((target + ".big").c_str());
    _exit (failed && why.find ("too large") != std::string::npos ? 0 : 2);
  }
  int status = 0;
  ASSERT_EQ (waitpid (child, &status, 0), child);
  EXPECT_TRUE (WIFEXITED (status) && WEXITSTATUS (status) == 0)
      << "a write beyond the file size limit ends the program or says nothing";
}
