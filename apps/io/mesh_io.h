/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Cloud and mesh files for the tools: loading by extension, and saving through a temporary file in
 * the target's folder renamed into place, so that a failed write never leaves a partial file.
 */

#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <functional>
#include <string>

namespace fan_mesh_tools
{
  /** \brief Lower-case extension of \a path without the dot ("" when none). */
  std::string
  extensionOf (const std::string& path);

  /** \brief \a text as a whole number (digits only: no sign, no spaces, at most 19 of them), as a
    * file header's count; false when it is none. */
  bool
  wholeNumber (const std::string& text, std::size_t& value);

  /** \brief Whether \a a and \a b name the same existing file (a link or another spelling included). */
  bool
  sameFile (const std::string& a, const std::string& b);

  /** \brief Whether \a path (a regular file) can be handed to PCL's reader of its extension: not
    * empty, and for PCD and PLY a header whose counts fit the file (PCL 1.13's readers crash or
    * allocate without bound on some broken headers). \a error tells what is wrong. */
  bool
  checkCloudFile (const std::string& path, std::string& error);

  /** \brief Load a PCD, PLY, OBJ or XYZ-text file: \a blob gets every field of the file (colour,
    * intensity, normals ...), \a cloud the x, y, z of every point of \a blob in the same order (non-finite
    * points kept, so that an index into one is an index into the other). \a error tells what failed.
    * With \a origin, an axis stored as double (UTM coordinates ...) is given in \a cloud relative to
    * *origin (the first finite point's, in whole units; 0 for float axes), subtracted in double, so
    * that the float cloud keeps the file's precision; \a blob keeps the file's values. */
  bool
  loadCloud (const std::string& path, pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointXYZ>& cloud,
             std::string& error, Eigen::Vector3d* origin = nullptr);

  /** \brief Load the xyz of a PCD, PLY, OBJ or XYZ-text file. \a error tells what failed. */
  bool
  loadCloud (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error);

  /** \brief Move the points of \a blob by \a to - \a from (clouds of its size, e.g. positions before
    * and after smoothing), in the numeric type of its x, y, z fields (float or double: a double
    * field, e.g. UTM coordinates, keeps its precision); the other fields stay. False when the
    * sizes or the fields do not fit. */
  bool
  movePositions (pcl::PCLPointCloud2& blob, const pcl::PointCloud<pcl::PointXYZ>& from,
                 const pcl::PointCloud<pcl::PointXYZ>& to);

  /** \brief On SIGINT, SIGTERM or SIGHUP, the temporary file writeAtomically is writing is removed
    * before the signal ends the program. */
  void
  removeTemporaryOnSignal ();

  /** \brief Whether the folder of \a path exists and is writable; \a error says why not. */
  bool
  checkWritableFolder (const std::string& path, std::string& error);

  /** \brief Write \a path atomically: \a write fills a temporary file beside it (with the extension,
    * for writers that choose the format by it), which is then renamed into place; a failed
    * write leaves no file. \a write returns false on failure, optionally with a detail. The
    * temporary's extension is \a path's in lower case. */
  bool
  writeAtomically (const std::string& path, const std::function<bool (const std::string& temporary, std::string& detail)>& write,
                   std::string& error);

  /** \brief The FLOAT32 or FLOAT64 field \a name of \a blob, or nullptr. */
  const pcl::PCLPointField*
  realField (const pcl::PCLPointCloud2& blob, const std::string& name);

  /** \brief The value of \a field (FLOAT32 or FLOAT64, of \a blob) at \a point, as double. */
  double
  realAt (const pcl::PCLPointCloud2& blob, const pcl::PCLPointField& field, std::size_t point);

  /** \brief Load a PLY mesh (text or binary, with faces) after the header checks of checkCloudFile;
    * \a error tells what failed. */
  bool
  loadMesh (const std::string& path, pcl::PolygonMesh& mesh, std::string& error);

  /** \brief Save a mesh as PLY (binary unless \a ascii; every field of mesh.cloud kept), VTK (the same),
    * OBJ or STL by extension, atomically: a failed write leaves no file. */
  bool
  saveMesh (const std::string& path, const pcl::PolygonMesh& mesh, bool ascii, std::string& error);

  /** \brief Whether saveMesh can write a mesh of \a cloud's fields to \a path's format, in text when
    * \a ascii (PLY holds no 64-bit integer field, text VTK no NaN or infinite value; OBJ and STL
    * keep x, y, z only); \a error says why not. For a check before the meshing, so that a cloud
    * the output cannot hold fails at once. */
  bool
  checkMeshFields (const std::string& path, const pcl::PCLPointCloud2& cloud, bool ascii, std::string& error);
} // namespace fan_mesh_tools
