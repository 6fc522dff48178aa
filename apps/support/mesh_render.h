/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Pictures of meshes: an off-screen rendering written as PNG (the camera of -cam, of
 * the cloud's sensor or a fixed one, a light at the camera, shaded in the cloud's
 * colours or grey-blue, the edges drawn where the triangles are large on screen, meshes
 * side by side in viewports of one image), and PCL's interactive viewer.
 */

#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/PolygonMesh.h>

#include "support/render_camera.h"

#include <optional>
#include <string>
#include <vector>

namespace fan_mesh_tools {
/** \brief One viewport: a mesh and the title written in its corner. */
struct MeshView {
  const pcl::PolygonMesh* mesh = nullptr;
  std::string title;
  /// the cloud whose rgb or rgba field colours the vertices (its points indexed as the
  /// mesh's); nullptr: the mesh's own cloud
  const pcl::PCLPointCloud2* colours = nullptr;
};

/** \brief Whether the triangles' edges are drawn: -edges on, off or auto. */
enum class EdgeMode { automatic, on, off };

/** \brief In EdgeMode::automatic the edges are drawn when the median on-screen length
 * of the triangles' edges (the mean of a triangle's three, over the triangles in view)
 * is at least this many pixels: below it, lines a few pixels apart hide the shading and
 * beat into a moire. */
constexpr double kEdgeMinimumPixels = 8.0;

/** \brief How a picture is made: its size, the edges and the camera (-cam, else the
 * sensor's, else the fixed one: chooseCamera). */
struct RenderSettings {
  int width = 1280, height = 960;
  EdgeMode edges = EdgeMode::automatic;
  std::optional<CameraSetting> camera;
  SensorPose sensor;
};

/** \brief What a rendering did: whether the edges were drawn, and the median on-screen
 * edge length in pixels that EdgeMode::automatic decides by. */
struct RenderReport {
  bool edges = false;
  double median_edge_pixels = 0.0;
};

/** \brief Render \a views side by side (viewports of equal width, one camera for all,
 * one light at the camera) off screen into a PNG of \a settings' size at \a path,
 * written to a temporary file in the same folder and renamed. A mesh whose colour cloud
 * has an rgb or rgba field (not all black) is shaded in the points' colours, any other
 * in light grey-blue. Needs an X display (xvfb-run provides one); false with \a error
 * set when there is none, when the meshes hold no triangle or the file cannot be
 * written. \a report, when given, tells what was drawn. */
bool
renderToPng (const std::vector<MeshView>& views,
             const RenderSettings& settings,
             const std::string& path,
             std::string& error,
             RenderReport* report = nullptr);

/** \brief Write into \a path (atomically) the camera renderToPng would use for
 * \a views at \a settings' size, as pcl_viewer's camera line
 * (near,far/focal/position/up/fovy/width,height/x,y): `pcl_viewer mesh.vtk -cam path`
 * then opens the mesh framed (pcl_viewer aims its camera only at a .pcd). Needs no
 * display; false with \a error set when the meshes hold no triangle or the file cannot
 * be written. */
bool
writeViewerCamera (const std::vector<MeshView>& views,
                   const RenderSettings& settings,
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

/** \brief The picture options of a tool as given: -png, -png_size, -edges, -cam. */
struct PngOptions {
  std::string png, size, edges = "auto", cam;
};

/** \brief The checks of a tool's picture options \a given into \a settings: -png_size
 * "WxH" as parseImageSize reads it, -png, when given, a name ending in .png, -edges
 * on, off or auto, -cam, when given, as parseCamera reads it. False with \a error set
 * to the message of the first that fails. */
bool
checkPngOptions (const PngOptions& given, RenderSettings& settings, std::string& error);

/** \brief Whether the picture asked for can be made: \a png, when given, in a folder
 * that can be written, and an X display when there is \a png or \a view (the
 * interactive viewer). False with \a error set otherwise. */
bool
checkCanShow (const std::string& png, bool view, std::string& error);
} // namespace fan_mesh_tools
