/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Pictures of meshes: an off-screen rendering written as PNG (fixed camera and
 * lighting, shaded with the edges drawn, meshes side by side in viewports of one
 * image), and PCL's interactive viewer.
 */

#pragma once

#include <pcl/PolygonMesh.h>

#include <string>
#include <vector>

namespace fan_mesh_tools {
/** \brief One viewport: a mesh and the title written in its corner. */
struct MeshView {
  const pcl::PolygonMesh* mesh = nullptr;
  std::string title;
};

/** \brief Render \a views side by side (viewports of equal width, one camera looking at
 * the bounding box of all meshes from the same fixed direction, one fixed light) off
 * screen into a \a width x \a height PNG at \a path, written to a temporary file in the
 * same folder and renamed. Needs an X display (xvfb-run provides one); false with \a
 * error set when there is none, when the meshes hold no triangle or the file cannot be
 * written. */
bool
renderToPng (const std::vector<MeshView>& views,
             int width,
             int height,
             const std::string& path,
             std::string& error);

/** \brief Show \a views in a pcl::visualization::PCLVisualizer (one viewport each)
 * until it is closed. False with \a error set when there is no X display. */
bool
viewMeshes (const std::vector<MeshView>& views, std::string& error);

/** \brief True when an X display can be opened (VTK's X render window aborts the
 * process without one); false with \a error set otherwise. The connection stays open
 * until the program ends, so that the server does not reset (and refuse VTK's
 * connection) in between. */
bool
displayAvailable (std::string& error);

/** \brief Parse "WxH" (each 16 to 8192) into \a width and \a height; false when
 * malformed. */
bool
parseImageSize (const std::string& text, int& width, int& height);

/** \brief The checks of a tool's -png and -png_size options: \a size "WxH" as
 * parseImageSize reads it into \a width and \a height, and \a png, when given, a name
 * ending in .png. False with \a error set to the message of the first that fails. */
bool
checkPngOptions (const std::string& png,
                 const std::string& size,
                 int& width,
                 int& height,
                 std::string& error);

/** \brief Whether the picture asked for can be made: \a png, when given, in a folder
 * that can be written, and an X display when there is \a png or \a view (the
 * interactive viewer). False with \a error set otherwise. */
bool
checkCanShow (const std::string& png, bool view, std::string& error);
} // namespace fan_mesh_tools
