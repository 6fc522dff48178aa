/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Cloud loading of the tools: the formats, the header checks before PCL's readers, the
 * PCD and PLY header parsers, double coordinates.
 */

#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>
#include <pcl/surface/fan_mesh/cloud_positions.h>

#include <gtest/gtest.h>

#include "io/cloud_headers.h"
#include "io/mesh_io.h"
#include "io/printable_text.h"
#include "mesh_io_test_support.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using mesh_io_test::loadsText;
using mesh_io_test::scratch;
using mesh_io_test::write;

namespace {
/** Each header text of \a refused fails \a read (readPcdHeader or readPlyHeader) with
 * an error that holds the words paired with it. */
template <typename Header>
void
expectHeadersRefused (bool (*read) (std::istream&, Header&, std::string&),
                      const std::vector<std::pair<std::string, std::string>>& refused)
{
  Header header;
  std::string error;
  for (const auto& [text, expected] : refused) {
    std::istringstream in (text);
    EXPECT_FALSE (read (in, header, error)) << text;
    EXPECT_NE (error.find (expected), std::string::npos) << text << ": " << error;
  }
}
} // namespace

TEST (MeshIo, LoadsDoubleCoordinatePly)
{
  const std::string path = scratch ("double.ply");
  write (path,
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double "
         "y\nproperty double z\n"
         "end_header\n1.5 -2.25 3\n4 5 6.5\n-7 8 9\n");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  ASSERT_TRUE (fan_mesh_tools::loadCloud (path, cloud, error)) << error;
  ASSERT_EQ (cloud.size(), 3u);
  EXPECT_FLOAT_EQ (cloud[0].y, -2.25f);
  EXPECT_FLOAT_EQ (cloud[1].z, 6.5f);
  EXPECT_FLOAT_EQ (cloud[2].x, -7.0f);
}

TEST (MeshIo, LoadsXyzTextAndRejectsMalformedLines)
{
  const std::string good = scratch ("good.xyz"), bad = scratch ("bad.xyz");
  write (good, "# comment\n0 0 0\n   \n  # indented comment\n\t1 2 3 0.5 0.5 0.5\n");
  write (bad, "0 0 0\n1 two 3\n");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  ASSERT_TRUE (fan_mesh_tools::loadCloud (good, cloud, error)) << error;
  EXPECT_EQ (cloud.size(), 2u);
  EXPECT_FALSE (fan_mesh_tools::loadCloud (bad, cloud, error));
  EXPECT_NE (error.find ("line 2"), std::string::npos) << error;
}

TEST (MeshIo, XyzTextTakesNanAndKeepsValuesBeyondFloat)
{
  // As PCD, PLY and OBJ text: "nan" and "inf" are numbers (the point is kept, unused);
  // a value beyond float's range keeps the file in double, so that the output keeps it;
  // "0.5x" is no number.
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  Eigen::Vector3d origin;
  ASSERT_TRUE (loadsText ("nan.xyz", "nan 0 0\n0 1 0\ninf 1 0\n1 0 0\n", blob, cloud));
  ASSERT_EQ (cloud.size(), 4u);
  EXPECT_FALSE (pcl::isFinite (cloud[0]));
  EXPECT_FALSE (pcl::isFinite (cloud[2]));
  EXPECT_EQ (cloud[3].x, 1.0f);
  ASSERT_TRUE (loadsText ("big.xyz", "1e39 0 0\n0 1 0\n1 1 0\n", blob, cloud, &origin));
  const int x = pcl::getFieldIndex (blob, "x");
  ASSERT_GE (x, 0);
  EXPECT_EQ (blob.fields[x].datatype, pcl::PCLPointField::FLOAT64);
  double first = 0.0;
  std::memcpy (&first, blob.data.data() + blob.fields[x].offset, sizeof (first));
  EXPECT_EQ (first, 1e39);
  EXPECT_FALSE (pcl::isFinite (cloud[0])) << "beyond float: no position to mesh";
  EXPECT_EQ (cloud[1].y + origin.y(), 1.0)
      << "the other points, relative to the origin";
  EXPECT_FALSE (loadsText ("suffix.xyz", "0.5x 0 0\n0 1 0\n1 1 0\n", blob, cloud));
}

TEST (MeshIo, ErrorsEchoTheFileOnlyAsPrintableTextAndCut)
{
  // A header's escape sequence is written as \x1b, and an element name of 3 MB is cut:
  // an error line cannot drive the terminal or flood it.
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const std::string& name :
       {std::string ("vert\x1b[31mex"), std::string (3000000, 'v')}) {
    write (scratch ("echo.ply"),
           "ply\nformat ascii 1.0\nelement " + name +
               " 99999999999999\nproperty float x\nend_header\n0\n");
    std::string error;
    ASSERT_FALSE (fan_mesh_tools::loadCloud (scratch ("echo.ply"), blob, cloud, error));
    EXPECT_EQ (error.find ('\x1b'), std::string::npos) << error;
    EXPECT_LT (error.size(), 500u);
    EXPECT_EQ (error.find ('\n'), std::string::npos);
  }
  EXPECT_EQ (fan_mesh_tools::printableText ("a\x1b[0m\xc3\xa9\xff"),
             "a\\x1b[0m\xc3\xa9\\xff")
      << "UTF-8 stays, other bytes are escaped";
}

TEST (MeshIo, MissingCorruptAndUnsupportedFilesAreErrors)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  EXPECT_FALSE (fan_mesh_tools::loadCloud (scratch ("absent.pcd"), cloud, error));
  const std::string corrupt_ply = scratch ("corrupt.ply"),
                    corrupt_pcd = scratch ("corrupt.pcd"), odd = scratch ("cloud.las");
  write (corrupt_ply,
         "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float "
         "x\nend_header\n\x01\x02");
  write (corrupt_pcd, "# .PCD v0.7\nFIELDS x y\nnonsense\n");
  write (odd, "0 0 0\n");
  error.clear();
  EXPECT_FALSE (fan_mesh_tools::loadCloud (corrupt_ply, cloud, error));
  EXPECT_FALSE (error.empty());
  EXPECT_FALSE (fan_mesh_tools::loadCloud (corrupt_pcd, cloud, error));
  EXPECT_FALSE (fan_mesh_tools::loadCloud (odd, cloud, error));
  EXPECT_NE (error.find ("unsupported"), std::string::npos) << error;
  for (const char* name : {"zero.pcd", "zero.ply", "zero.obj", "zero.xyz"}) {
    const std::string zero = scratch (name);
    write (zero, "");
    error.clear();
    EXPECT_FALSE (fan_mesh_tools::loadCloud (zero, cloud, error)) << name;
    EXPECT_NE (error.find ("is empty"), std::string::npos) << error;
  }
}

TEST (MeshIo, HeadersThatCrashPclsReadersAreRefused)
{
  // PCL 1.13's readers crash, abort or allocate without bound on each of these.
  const std::string binary_header =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"no_fields.pcd", "hello"},
      {"data_only.pcd", std::string ("DATA binary\n") + std::string (36, '\0')},
      {"negative.pcd",
       binary_header +
           "WIDTH -5\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS -5\nDATA binary\n" +
           std::string (60, '\0')},
      {"bomb.pcd",
       binary_header +
           "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA "
           "binary_compressed\n" +
           std::string ("\x64\0\0\0\0\0\0\x80", 8) + std::string (100, '\0')},
      {"negative_count.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 -1\nWIDTH "
       "1\nHEIGHT 1\nPOINTS 1\n"
       "DATA binary\n0123456789ab"},
      {"many_points.pcd",
       binary_header +
           "WIDTH 100000000\nHEIGHT 1\nPOINTS 100000000\nDATA binary\n0123456789ab"},
      // Found by fuzz_load_pcd: PCL allocates at each POINTS line, the first here of
      // 40,000,000,093 points of 24 bytes.
      {"two_points_lines.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 1\nPOINTS "
       "040000000093\nPOINTS 1\nDATA binary\n" +
           std::string (24, '\0')},
      {"many_ascii_points.pcd",
       binary_header +
           "WIDTH 100000000\nHEIGHT 1\nPOINTS 100000000\nDATA ascii\n0 0 0\n"},
      // Found by fuzz_load_pcd: PCL reads its header on into binary data that begin
      // with a header line (after empty lines, blanks, comments; a keyword as a
      // prefix).
      {"columns_in_data.pcd",
       binary_header + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\nCOLUMNS a b c d\n" +
           std::string (40, '\0')},
      {"width_in_data.pcd",
       binary_header +
           "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n\n# a\n\v WIDTHx 3\n" +
           std::string (40, '\0')},
      // PCL ends the header at a line it does not know, and reads on by the header
      // so far (found by fuzz_load_pcd: its ASCII reader wrote past a point).
      {"unknown_line.pcd",
       "VERSION 0.7\nFIELDS x y z w\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
       "SIZES 4 4 4\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n"
       "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"},
      // PCL lays out the fields by SIZE, then widens them by COUNT: a COUNT before SIZE
      // leaves a field of 2 values room for 1 (its ASCII reader wrote past a point).
      {"count_before_size.pcd",
       "VERSION 0.7\nFIELDS x y z w\nCOUNT 1 1 1 2\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH "
       "1\n"
       "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 4 5\n"},
      // PCL sizes the data at POINTS by the layout so far: the COUNT after it left a
      // point of 7 doubles room for 4 (found under valgrind; the tool aborted).
      {"points_before_size.pcd",
       "VERSION 0.7\nFIELDS x y z w\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nSIZE 8 8 8 8\nTYPE F "
       "F F "
       "F\nCOUNT 1 1 1 4\nDATA ascii\n1 2 3 4 5 6 7\n"},
      // PCL counts the values split at blanks, then reads them as a stream.
      {"vertical_tab.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 8\v4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
       "1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"},
      {"two_size_lines.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nSIZE 4 4 4\nWIDTH 1\n"
       "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"},
      {"negative.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex -5\nproperty float "
       "x\nproperty float y\n"
       "property float z\nend_header\n" +
           std::string (200, '\0')},
      {"huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1099511627776\nproperty "
       "float x\nproperty float y\n"
       "property float z\nend_header\n" +
           std::string (200, '\0')},
      // Found by fuzz_load_ply: a list of the vertices longer than the first one's.
      {"vertex_list.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float "
       "y\nproperty float z\nproperty list uchar int vertex_indices\nend_header\n"
       "0 0 0 1 7\n1 0 0 3 1 2 3\n"},
      // Found by fuzz_load_ply: a uchar blue without a red before it (PCL packs the
      // colours into an rgb field a red makes, and writes past the points), and the
      // like: a blue before its red, two blues to one red.
      {"blue_without_red.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty uchar "
       "green\nproperty uchar blue\nend_header\n" +
           std::string (4, '\x10')},
      {"blue_before_x.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty uchar blue\nproperty float "
       "x\nproperty float y\nproperty float z\nend_header\n1 0 0 0\n2 1 1 1\n"},
      {"blue_green_red.ply", // the second vertex's blue is written where the first's
                             // red is
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float "
       "y\nproperty float z\nproperty uchar blue\nproperty uchar green\nproperty uchar "
       "red\nend_header\n0 0 0 1 2 3\n1 1 1 1 2 3\n"},
      {"two_blues.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty uchar red\nproperty uchar "
       "blue\nproperty uchar diffuse_blue\nproperty float x\nproperty float "
       "y\nproperty float z\nend_header\n1 2 3 0 0 0\n"},
      // Found by fuzz_load_obj: a line of blanks before the first vertex.
      {"blank_line.obj", " \nv 1 2 3\nv 2 3 4\nv 3 4 6\n"},
      {"carriage_return.obj", "\r\nv 1 2 3\nv 2 3 4\nv 3 4 6\n"},
      // Found by fuzz_load_obj: a line of blanks anywhere; PCL reads words of it that
      // it has not (after a vertex it writes past the points, after a long word it
      // reads freed memory).
      {"blank_after_vertex.obj", "v 1 2 3\nv 2 3 4\nv 3 4 6\n \n"},
      {"tab_after_empty_line.obj", "v 1 2 3\nv 2 3 4\n\n\t\nv 3 4 6\n"},
      {"blank_after_long_word.obj",
       "v 1 2 3\nv 2 3 4\nv 3 4 6\nusemtl a_long_material_name\n \n"},
      // Found by fuzz_load_obj: a material library that is a folder (PCL reads it
      // forever), named or cut to it by a NUL byte.
      {"material_folder.obj", "mtllib .\nv 1 2 3\nv 2 3 4\nv 3 4 6\n"},
      {"material_nul.obj", std::string ("mtllib# \0\"x\nv 1 2 3\nv 2 3 4\n", 28)},
  };
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const auto& file : files) {
    const std::string path = scratch (file.first);
    write (path, file.second);
    std::string error;
    EXPECT_FALSE (fan_mesh_tools::loadCloud (path, cloud, error)) << file.first;
    EXPECT_NE (error.find ("cannot parse"), std::string::npos)
        << file.first << ": " << error;
  }
}

TEST (MeshIo, PlyColoursPclReadsAreNotRefused)
{
  // The colour layouts PCL 1.13 reads, besides the refused ones above: its points keep
  // their coordinates.
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::vector<std::pair<std::string, std::string>> layouts = {
      {"rgb.ply",
       xyz + "property uchar red\nproperty uchar green\nproperty uchar blue\n"},
      {"rgba.ply",
       xyz + "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty "
             "uchar alpha\n"},
      {"diffuse_first.ply",
       "property uchar diffuse_red\nproperty uchar diffuse_green\nproperty uchar "
       "diffuse_blue\n" +
           xyz},
      {"green_only.ply", xyz + "property uchar green\n"},
      {"float_colours.ply",
       "property float blue\nproperty float alpha\n" + xyz + "property int rgb\n"},
  };
  for (const auto& layout : layouts) {
    const std::string file =
        "ply\nformat ascii 1.0\nelement vertex 2\n" + layout.second;
    const std::size_t values = std::count (file.begin(), file.end(), '\n') - 3;
    std::string rows;
    for (int row = 1; row <= 2; ++row) {
      std::vector<std::string> words (values, std::to_string (row));
      const std::size_t x = layout.first == "diffuse_first.ply"   ? 3
                            : layout.first == "float_colours.ply" ? 2
                                                                  : 0;
      for (std::size_t axis = 0; axis < 3; ++axis)
        words[x + axis] = std::to_string (10 * row + static_cast<int> (axis));
      for (const std::string& word : words)
        rows += word + " ";
      rows += "\n";
    }
    pcl::PCLPointCloud2 blob;
    pcl::PointCloud<pcl::PointXYZ> cloud;
    ASSERT_TRUE (loadsText (layout.first, file + "end_header\n" + rows, blob, cloud))
        << layout.first;
    ASSERT_EQ (cloud.size(), 2u) << layout.first;
    for (int row = 1; row <= 2; ++row)
      EXPECT_EQ (cloud[row - 1].getVector3fMap(),
                 Eigen::Vector3f (10.0f * row, 10.0f * row + 1, 10.0f * row + 2))
          << layout.first << " row " << row;
  }
}

TEST (MeshIo, ObjMaterialLibrariesThatAreFilesOrMissingAreRead)
{
  // PCL reads a material library that is a file and warns about a missing one: neither
  // is refused, and the vertices load.
  write (scratch ("points.mtl"), "newmtl a\nKd 1 0.5 0\n");
  for (const std::string library : {"points.mtl", "missing.mtl"}) {
    pcl::PCLPointCloud2 blob;
    pcl::PointCloud<pcl::PointXYZ> cloud;
    ASSERT_TRUE (loadsText ("with_" + library + ".obj",
                            "mtllib " + library + "\nv 1 2 3\nv 2 3 4\nv 3 4 6\n",
                            blob,
                            cloud))
        << library;
    ASSERT_EQ (cloud.size(), 3u) << library;
    EXPECT_EQ (cloud[2].getVector3fMap(), Eigen::Vector3f (3, 4, 6)) << library;
  }
}

TEST (MeshIo, CoordinatesOfNoKnownTypeOrOutsideAPointAreNotRead)
{
  // Found by fuzz_load_pcd: no TYPE line and SIZE 1 for y and z; the positions read a
  // float past the last point, and PCL's ASCII reader, which takes each field for a
  // float, wrote past it (found under valgrind). Such a file is refused before PCL
  // reads it, and positionsOf reads nothing of such a layout.
  const std::string path = scratch ("size_one.pcd");
  write (
      path,
      "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 1 1 1\nWIDTH 4\nHEIGHT 1\nVIEWPOINT 1 2 3 "
      "1 0 0 0\nPOINTS 4\nDATA ascii\n0 0 0 255\n1 0 0 65280\nnan nan nan 0\n0 1 0 "
      "16711680\n");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  EXPECT_FALSE (fan_mesh_tools::loadCloud (path, cloud, error));
  EXPECT_NE (error.find ("no TYPE line"), std::string::npos) << error;
  EXPECT_NE (error.find ("SIZE is 1 of field 'y'"), std::string::npos) << error;
  const std::string floats = scratch ("no_type.pcd"); // all fields of SIZE 4: read
  write (floats,
         "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA "
         "ascii\n1 2 3\n");
  ASSERT_TRUE (fan_mesh_tools::loadCloud (floats, cloud, error)) << error;
  EXPECT_EQ (cloud[0].getVector3fMap(), Eigen::Vector3f (1, 2, 3));

  pcl::PCLPointCloud2 blob;
  blob.width = 2;
  blob.height = 1;
  blob.point_step = 12;
  blob.row_step = 24;
  blob.data.assign (24, 0);
  for (std::uint32_t a = 0; a < 3; ++a) {
    blob.fields.emplace_back();
    blob.fields.back().name = std::string (1, static_cast<char> ('x' + a));
    blob.fields.back().offset = 4 * a;
    blob.fields.back().datatype = pcl::PCLPointField::FLOAT32;
    blob.fields.back().count = 1;
  }
  EXPECT_EQ (pcl::fan_mesh::positionsOf (blob).size(), 2u);
  pcl::PCLPointCloud2 beyond = blob; // z's float ends past the point
  beyond.fields[2].offset = 9;
  EXPECT_TRUE (pcl::fan_mesh::positionsOf (beyond).empty());
  pcl::PCLPointCloud2 unknown = blob; // no known type
  unknown.fields[2].datatype = 0;
  EXPECT_TRUE (pcl::fan_mesh::positionsOf (unknown).empty());
  pcl::PCLPointCloud2 short_rows = blob; // rows shorter than their points
  short_rows.row_step = 20;
  short_rows.data.assign (20, 0);
  EXPECT_TRUE (pcl::fan_mesh::positionsOf (short_rows).empty());
}

TEST (MeshIo, BinaryPcdDataThatBeginLikeACommentAreRead)
{
  // PCL skips a first data line that looks like a comment and stops at the next: the
  // points are read from DATA on, as they are.
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const float values[6] = {0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f};
  std::string data (reinterpret_cast<const char*> (values), sizeof (values));
  data[0] = '#'; // x of the first point: 0x23 in its lowest byte, a tiny float
  ASSERT_TRUE (
      loadsText ("hash_data.pcd",
                 "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 "
                 "1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n" +
                     data,
                 blob,
                 cloud));
  ASSERT_EQ (cloud.size(), 2u);
  EXPECT_EQ (cloud[1].getVector3fMap(), Eigen::Vector3f (3, 4, 5));
  EXPECT_FLOAT_EQ (cloud[0].y, 1.0f);
}

TEST (MeshIo, TextValuesThatAreNoNumbersAreRefused)
{
  // PCL's text readers take these as 0 (or stop the line) without a word: refused with
  // the line.
  const std::string pcd = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F "
                          "F F\nCOUNT 1 1 1\nWIDTH 3\n"
                          "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"word.pcd", pcd + "0 0 0\n1 0 zz\n0 1 0\n"},
      {"short_line.pcd", pcd + "0 0 0\n1 0\n0 1 0\n"},
      {"long_line.pcd", pcd + "0 0 0\n1 0 0 7\n0 1 0\n"},
      {"cut.pcd", pcd + "0 0 0\n1 0 0\n"},
      {"exponent.ply", ply + "0 0 0\n1 0 1.5e\n0 1 0\n3 0 1 2\n"},
      {"word.ply", ply + "0 0 0\n1 0 0\n0 1 abc\n3 0 1 2\n"},
      {"short_line.ply", ply + "0 0 0\n1 0 0\n0 1\n3 0 1 2\n"}};
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const auto& [name, text] : bad) {
    const std::string path = scratch (name);
    write (path, text);
    std::string error;
    EXPECT_FALSE (fan_mesh_tools::loadCloud (path, cloud, error)) << name;
    EXPECT_TRUE (error.find ("line ") != std::string::npos ||
                 error.find ("ends after") != std::string::npos)
        << name << ": " << error;
  }
  // Numbers in any form C reads, nan and inf (PCL writes nan for a missing point),
  // blank lines and carriage returns are fine.
  const std::vector<std::pair<std::string, std::string>> good = {
      {"forms.pcd", pcd + "0 0 0\r\n\n1e0 -0.0 +2.5E-1\nnan nan nan\n"},
      {"forms.ply", ply + "0 0 0\n1 0 inf\n.5 1 0\n3 0 1 2\n"},
      {"blank_after_end_header.ply",
       ply.substr (0, ply.size() - 1) + " \r\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"}};
  for (const auto& [name, text] : good) {
    const std::string path = scratch (name);
    write (path, text);
    std::string error;
    EXPECT_TRUE (fan_mesh_tools::loadCloud (path, cloud, error))
        << name << ": " << error;
    EXPECT_EQ (cloud.size(), 3u) << name;
  }
}

TEST (MeshIo, DoubleAxesLoadRelativeToAnOrigin)
{
  // UTM-like doubles: as float, 5000000.25 and 5000000.5 are one value; relative to the
  // origin (the whole units of each double axis' median: the upper of two), exact.
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  Eigen::Vector3d origin;
  ASSERT_TRUE (loadsText (
      "utm_origin.ply",
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
      "property float z\nend_header\n5000000.25 4000000.125 10.5\n5000000.5 4000001.75 "
      "11\n",
      blob,
      cloud,
      &origin));
  EXPECT_EQ (origin,
             Eigen::Vector3d (5000000.0, 4000001.0, 0.0)); // z is float: no origin
  EXPECT_EQ (cloud[0].x, 0.25f);
  EXPECT_EQ (cloud[1].x, 0.5f);
  EXPECT_EQ (cloud[0].y, -0.875f);
  EXPECT_EQ (cloud[1].y, 0.75f);
  EXPECT_EQ (cloud[1].z, 11.0f);
  std::string error;
  ASSERT_TRUE (
      fan_mesh_tools::loadCloud (scratch ("utm_origin.ply"), blob, cloud, error))
      << error; // without: the file's values as float
  EXPECT_EQ (cloud[0].x, 5000000.25f);
}

TEST (MeshIo, StrayFirstPointDoesNotSetTheOrigin)
{
  // A double UTM cloud whose first point is (0, 0, 0): the origin is the data's centre
  // (each axis' median), not the first point's, so the float positions keep the file's
  // quarter units.
  std::string text = "ply\nformat ascii 1.0\nelement vertex 5\nproperty double x\n"
                     "property double y\nproperty double z\nend_header\n0 0 0\n";
  for (int i = 0; i < 4; ++i)
    text += std::to_string (5000000.25 + 0.25 * i) + " 4000000.5 " +
            std::to_string (300.25 + i) + "\n";
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  Eigen::Vector3d origin;
  ASSERT_TRUE (loadsText ("utm_stray_first.ply", text, blob, cloud, &origin));
  EXPECT_EQ (origin, Eigen::Vector3d (5000000.0, 4000000.0, 301.0));
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ (cloud[i + 1].x, 0.25f + 0.25f * static_cast<float> (i));
    EXPECT_EQ (cloud[i + 1].y, 0.5f);
  }
  EXPECT_EQ (cloud[0].x, -5000000.0f); // the stray point, as far as it is
}

/** \a far (the points (5000000.25, 4000000.125, 10.5), (5000000.5, 4000001.75, 11),
 * (5000003, 4000000, 12.25)) loads with double x, y, z, relative to its origin (the
 * whole units of each axis' median: (5000000, 4000000, 11)), keeping
 * the file's values for the output; \a near (the same less (5000000, 4000000, 0)) loads
 * with float x, y, z and no origin. */
void
expectFarStaysDouble (const std::string& far, const std::string& near)
{
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  Eigen::Vector3d origin;
  const auto typeOf = [&] (const char* axis) {
    const int at = pcl::getFieldIndex (blob, axis);
    return (at < 0 ? std::uint8_t (0) : blob.fields[at].datatype);
  };
  ASSERT_TRUE (fan_mesh_tools::loadCloud (far, blob, cloud, error, &origin)) << error;
  ASSERT_EQ (cloud.size(), 3u);
  for (const char* axis : {"x", "y", "z"})
    EXPECT_EQ (typeOf (axis), pcl::PCLPointField::FLOAT64) << axis;
  EXPECT_EQ (origin, Eigen::Vector3d (5000000.0, 4000000.0, 11.0));
  EXPECT_EQ (cloud[0].x, 0.25f);
  EXPECT_EQ (cloud[1].x, 0.5f);
  EXPECT_EQ (cloud[1].y, 1.75f);
  EXPECT_EQ (cloud[2].z, 1.25f);
  double x1 = 0.0;
  std::memcpy (&x1,
               blob.data.data() + blob.point_step +
                   blob.fields[pcl::getFieldIndex (blob, "x")].offset,
               sizeof (x1));
  EXPECT_EQ (x1, 5000000.5); // the file's value, kept for the output
  ASSERT_TRUE (fan_mesh_tools::loadCloud (near, blob, cloud, error, &origin)) << error;
  for (const char* axis : {"x", "y", "z"})
    EXPECT_EQ (typeOf (axis), pcl::PCLPointField::FLOAT32) << axis;
  EXPECT_EQ (origin, Eigen::Vector3d::Zero());
  EXPECT_EQ (cloud[1].y, 1.75f);
}

TEST (MeshIo, XyzTextFarFromItsOriginStaysDouble)
{
  // Text has no type: UTM-like values stay double (float would make 5000000.25 and
  // 5000000.5 one value), and load relative to an origin; a cloud near its origin loads
  // as float.
  const std::string far = scratch ("utm.xyz"), near = scratch ("near.xyz");
  write (
      far,
      "5000000.25 4000000.125 10.5\n5000000.5 4000001.75 11\n5000003 4000000 12.25\n");
  write (near, "0.25 0.125 10.5\n0.5 1.75 11\n3 0 12.25\n");
  expectFarStaysDouble (far, near);
}

TEST (MeshIo, ObjFarFromItsOriginStaysDouble)
{
  // PCL reads OBJ vertices as float: UTM-like ones are read again in double, in front
  // of the file's other fields (its normals here), and load relative to an origin; an
  // OBJ near its origin keeps PCL's float fields.
  const std::string far = scratch ("utm.obj"), near = scratch ("near.obj");
  write (far,
         "# UTM\nv 5000000.25 4000000.125 10.5\n  v 5000000.5 4000001.75 11\nv  "
         "5000003 4000000 12.25\r\n"
         "vn 0 0 1\nf 1 2 3\n"); // an indented vertex too (PCL trims the lines)
  write (near, "v 0.25 0.125 10.5\nv 0.5 1.75 11\nv 3 0 12.25\nf 1 2 3\n");
  expectFarStaysDouble (far, near);
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  ASSERT_TRUE (fan_mesh_tools::loadCloud (far, blob, cloud, error)) << error;
  const int normal_z = pcl::getFieldIndex (blob, "normal_z");
  ASSERT_GE (normal_z, 0);
  float n0 = 0.0f;
  std::memcpy (&n0, blob.data.data() + blob.fields[normal_z].offset, sizeof (n0));
  EXPECT_EQ (n0, 1.0f); // the first point's normal, as PCL read it
}

TEST (MeshIo, MovePositionsKeepsDoublePrecisionAndOtherFields)
{
  // UTM-like doubles: float holds 5000000.25 only to 0.5, the move must not round the
  // field to it.
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_TRUE (loadsText ("utm.ply",
                          "ply\nformat ascii 1.0\nelement vertex 2\nproperty double "
                          "x\nproperty double y\nproperty double z\n"
                          "property float intensity\nend_header\n5000000.25 "
                          "4000000.125 10.5 7\n5000001.75 4000000.5 11 8\n",
                          blob,
                          cloud));
  pcl::PointCloud<pcl::PointXYZ> moved = cloud;
  moved[0].z += 0.25f; // a smoothing step along z only
  ASSERT_TRUE (fan_mesh_tools::movePositions (blob, cloud, moved));
  const auto value = [&] (std::size_t point, const std::string& name) {
    const pcl::PCLPointField* field = fan_mesh_tools::realField (blob, name);
    return (field ? fan_mesh_tools::realAt (blob, *field, point) : std::nan (""));
  };
  EXPECT_EQ (value (0, "x"), 5000000.25);
  EXPECT_EQ (value (0, "y"), 4000000.125);
  EXPECT_EQ (value (0, "z"), 10.75);
  EXPECT_EQ (value (1, "x"), 5000001.75);
  EXPECT_EQ (value (1, "intensity"), 8.0);
  moved.resize (1);
  EXPECT_FALSE (fan_mesh_tools::movePositions (blob, cloud, moved)); // sizes differ
}

TEST (MeshIo, HeaderParsersGiveTheLayoutAndWhereTheDataBegin)
{
  // The one parser of each header, as the checks before PCL's readers and the streamed
  // reader use it.
  const std::string pcd_header = "# .PCD v0.7\r\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 8 "
                                 "8 4 4\nTYPE F F F U\nWIDTH 2\nHEIGHT 1\n"
                                 "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
  std::istringstream pcd_in (pcd_header + std::string (48, '\0'));
  fan_mesh_tools::PcdHeader pcd;
  std::string error;
  ASSERT_TRUE (fan_mesh_tools::readPcdHeader (pcd_in, pcd, error)) << error;
  ASSERT_EQ (pcd.fields.size(), 4u);
  EXPECT_TRUE (pcd.named);
  EXPECT_EQ (pcd.fields[2].name, "z");
  EXPECT_EQ (pcd.fields[2].offset, 16u);
  EXPECT_EQ (pcd.fields[3].count, 1u); // no COUNT line: one value each
  EXPECT_EQ (pcd.point_step, 24u);
  EXPECT_EQ (pcd.values, 4u);
  EXPECT_EQ (pcd.pointCount(), 2u);
  EXPECT_EQ (pcd.data, "binary");
  EXPECT_EQ (pcd.lines, 10u);
  EXPECT_EQ (pcd.data_offset, pcd_header.size());
  EXPECT_EQ (static_cast<std::size_t> (pcd_in.tellg()), pcd_header.size());

  const std::string ply_header =
      "ply\r\nformat binary_little_endian 1.0\r\ncomment made by hand\r\nelement "
      "vertex 3\r\n"
      "property double x\r\nproperty double y\r\nproperty float z\r\nelement face 1\r\n"
      "property list uchar int vertex_indices\r\nend_header\r\n";
  std::istringstream ply_in (ply_header + std::string (100, '\0'));
  fan_mesh_tools::PlyHeader ply;
  ASSERT_TRUE (fan_mesh_tools::readPlyHeader (ply_in, ply, error)) << error;
  EXPECT_EQ (ply.format, (std::vector<std::string>{"binary_little_endian", "1.0"}));
  ASSERT_EQ (ply.elements.size(), 2u);
  EXPECT_EQ (ply.elements[0].name, "vertex");
  EXPECT_EQ (ply.elements[0].count, 3u);
  ASSERT_EQ (ply.elements[0].properties.size(), 3u);
  EXPECT_EQ (ply.elements[0].properties[2].type, "float");
  EXPECT_EQ (ply.elements[0].properties[2].name, "z");
  const fan_mesh_tools::PlyHeader::Property& indices =
      ply.elements[1].properties.at (0);
  EXPECT_TRUE (indices.list && indices.well_formed);
  EXPECT_EQ (indices.type, "int");
  EXPECT_EQ (ply.lines, 10u);
  EXPECT_EQ (ply.data_offset, ply_header.size());

  // Counts that are no whole numbers, and headers without an end.
  expectHeadersRefused (
      fan_mesh_tools::readPcdHeader,
      {{"WIDTH -5\nDATA binary\n", "WIDTH is not a whole number"},
       {"SIZE 4 4\nCOUNT 1\nDATA binary\n", "no usable SIZE and COUNT"},
       {"SIZE 4 16\nDATA binary\n", "unusable SIZE or COUNT"},
       {"FIELDS x y z\n", "no DATA line"},
       {"FIELDS x y z\nSIZE 4 4 4\nWIDTH 2\nPOINTS 1\nDATA ascii\n",
        "is not POINTS (1)"},
       {"FIELDS x y\nSIZE 4 2\nDATA binary\n", "no TYPE line"},
       {"FIELDS x\nPOINTS 1\nSIZE 4\nDATA ascii\n", "before WIDTH and POINTS"},
       {"FIELDS x\fy\nSIZE 4 4\nDATA ascii\n", "a form feed"},
       {"FIELDS x\nSIZE 4\nPOINTS 40000000093\nPOINTS 1\nDATA ascii\n",
        "gives POINTS twice"},
       {"FIELDS x\nSIZE 4\nWIDTH 1\nHEIGHT 1\nHEIGHT 1\nDATA ascii\n",
        "gives HEIGHT twice"}});
  expectHeadersRefused (
      fan_mesh_tools::readPlyHeader,
      {{"ply\nelement vertex -5\nend_header\n", "unusable count '-5'"},
       {"ply\nformat ascii 1.0\n", "no end_header"}});
}
