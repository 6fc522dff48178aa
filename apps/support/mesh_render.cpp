/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "support/mesh_render.h"

#include <pcl/surface/fan_mesh/cloud_positions.h>
#include <pcl/visualization/pcl_visualizer.h>

#include <Eigen/Geometry>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkIdTypeArray.h>
#include <vtkLight.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkRenderWindow.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include "io/mesh_io.h"
#include <X11/Xlib.h>

#include <cmath>
#include <cstdio>

namespace {
/** The triangles of \a mesh as VTK poly data built directly (no per-point conversion
 * through PCL point types); \a box grows by the vertices the triangles use. Non-finite
 * points, which no triangle uses, are moved onto a used one so that VTK's bounds stay
 * finite. */
vtkSmartPointer<vtkPolyData>
polyDataOf (const pcl::PolygonMesh& mesh, Eigen::AlignedBox3f& box)
{
  std::vector<Eigen::Vector3f> positions = pcl::fan_mesh::positionsOf (mesh.cloud);
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues (static_cast<vtkIdType> (mesh.polygons.size()) + 1);
  connectivity->SetNumberOfValues (static_cast<vtkIdType> (3 * mesh.polygons.size()));
  vtkIdType cells = 0, corners = 0;
  offsets->SetValue (0, 0);
  for (const pcl::Vertices& polygon : mesh.polygons) {
    if (polygon.vertices.size() != 3)
      continue;
    bool valid = true;
    for (const auto v : polygon.vertices)
      valid = valid && static_cast<std::size_t> (v) < positions.size() &&
              positions[v].allFinite();
    if (!valid)
      continue;
    for (const auto v : polygon.vertices) {
      connectivity->SetValue (corners++, static_cast<vtkIdType> (v));
      box.extend (positions[v]);
    }
    offsets->SetValue (++cells, corners);
  }
  offsets->SetNumberOfValues (cells + 1);
  connectivity->SetNumberOfValues (corners);
  const Eigen::Vector3f anywhere = box.isEmpty()
                                       ? Eigen::Vector3f (Eigen::Vector3f::Zero())
                                       : Eigen::Vector3f (box.center());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints (static_cast<vtkIdType> (positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Eigen::Vector3f& p = positions[i].allFinite() ? positions[i] : anywhere;
    points->SetPoint (static_cast<vtkIdType> (i), p.x(), p.y(), p.z());
  }
  vtkNew<vtkCellArray> triangles;
  triangles->SetData (offsets, connectivity);
  auto poly_data = vtkSmartPointer<vtkPolyData>::New();
  poly_data->SetPoints (points);
  poly_data->SetPolys (triangles);
  return (poly_data);
}

/** One viewport: the mesh shaded flat in light grey-blue with dark edges, its title,
 * the shared camera and a light fixed to the camera (above and to the right of the
 * eye). */
void
addViewport (vtkRenderWindow& window,
             vtkPolyData& poly_data,
             const std::string& title,
             vtkCamera& camera,
             double left,
             double right)
{
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData (&poly_data);
  mapper->ScalarVisibilityOff();
  vtkNew<vtkActor> actor;
  actor->SetMapper (mapper);
  vtkProperty* property = actor->GetProperty();
  property->SetColor (0.86, 0.89, 0.95);
  property->SetInterpolationToFlat();
  property->SetAmbient (0.15);
  property->SetDiffuse (0.85);
  property->EdgeVisibilityOn();
  property->SetEdgeColor (0.32, 0.35, 0.42);
  property->SetLineWidth (1.0);
  vtkNew<vtkRenderer> renderer;
  renderer->SetViewport (left, 0.0, right, 1.0);
  renderer->SetBackground (1.0, 1.0, 1.0);
  renderer->AddActor (actor);
  renderer->AutomaticLightCreationOff();
  vtkNew<vtkLight> light;
  light->SetLightTypeToCameraLight();
  light->SetPosition (0.4, 0.6, 1.0);
  light->SetFocalPoint (0.0, 0.0, 0.0);
  light->SetIntensity (1.0);
  renderer->AddLight (light);
  renderer->SetActiveCamera (&camera);
  if (!title.empty()) {
    vtkNew<vtkTextActor> text;
    text->SetInput (title.c_str());
    text->GetTextProperty()->SetFontSize (18);
    text->GetTextProperty()->SetColor (0.0, 0.0, 0.0);
    text->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    text->GetPositionCoordinate()->SetValue (0.02, 0.02);
    renderer->AddActor2D (text);
  }
  window.AddRenderer (renderer);
}

/** Looks at the centre of \a box from the fixed direction (front, right, above for y
 * up), from the distance at which the box's bounding sphere fills the view angle. */
void
placeCamera (vtkCamera& camera, const Eigen::AlignedBox3f& box, double aspect)
{
  const Eigen::Vector3d center = box.center().cast<double>();
  const double radius = std::max (0.5 * box.diagonal().cast<double>().norm(), 1e-9);
  const double view_angle = 30.0;
  const double half = 0.5 * view_angle * M_PI / 180.0;
  const double fit =
      std::min (std::tan (half), std::tan (half) * aspect); // the narrower direction
  const double distance = 0.85 * radius / std::sin (std::atan (fit));
  const Eigen::Vector3d direction = Eigen::Vector3d (0.45, 0.35, 1.0).normalized();
  const Eigen::Vector3d eye = center + distance * direction;
  camera.SetViewAngle (view_angle);
  camera.SetFocalPoint (center.x(), center.y(), center.z());
  camera.SetPosition (eye.x(), eye.y(), eye.z());
  camera.SetViewUp (0.0, 1.0, 0.0);
  camera.SetClippingRange (std::max (distance - 2.0 * radius, 1e-3 * distance),
                           distance + 2.0 * radius);
}
} // namespace

bool
fan_mesh_tools::displayAvailable (std::string& error)
{
  // The connection is kept open until the program ends: an X server resets when its
  // last client leaves (Xvfb under xvfb-run does), and while it resets it refuses
  // connections, so that a check that closed its own connection would have VTK's
  // window, opened just after, find no server and abort the program (an intermittent
  // abort under 'xvfb-run -a pcl_fan_mesh ... -png').
  struct Connection {
    Display* display = XOpenDisplay (nullptr);
    ~Connection()
    {
      if (display)
        XCloseDisplay (display);
    }
  };
  static Connection connection;
  if (!connection.display) {
    error = "no X display to render with (set DISPLAY, or run under xvfb-run -a)";
    return (false);
  }
  return (true);
}

bool
fan_mesh_tools::parseImageSize (const std::string& text, int& width, int& height)
{
  // Digits only on either side of the x (no sign, space or overflow), 16 to 8192 each.
  const auto pixels = [] (const std::string& digits, int& value) {
    if (digits.empty() || digits.size() > 4 ||
        digits.find_first_not_of ("0123456789") != std::string::npos)
      return (false);
    value = std::stoi (digits);
    return (value >= 16 && value <= 8192);
  };
  const std::size_t x = text.find ('x');
  int w = 0, h = 0;
  if (x == std::string::npos || !pixels (text.substr (0, x), w) ||
      !pixels (text.substr (x + 1), h))
    return (false);
  width = w;
  height = h;
  return (true);
}

bool
fan_mesh_tools::checkPngOptions (const std::string& png,
                                 const std::string& size,
                                 int& width,
                                 int& height,
                                 std::string& error)
{
  if (!parseImageSize (size, width, height)) {
    error = "-png_size must be WxH with 16 to 8192 pixels each, not '" + size + "'";
    return (false);
  }
  if (!png.empty() && extensionOf (png) != "png") {
    error = "-png needs a file name ending in .png, not '" + png + "'";
    return (false);
  }
  return (true);
}

bool
fan_mesh_tools::checkCanShow (const std::string& png, bool view, std::string& error)
{
  return ((png.empty() || checkWritableFolder (png, error)) &&
          ((png.empty() && !view) || displayAvailable (error)));
}

bool
fan_mesh_tools::renderToPng (const std::vector<MeshView>& views,
                             int width,
                             int height,
                             const std::string& path,
                             std::string& error)
{
  if (!checkWritableFolder (path, error)) // before the rendering, which takes a while
    return (false);
  if (views.empty()) {
    error = "nothing to render";
    return (false);
  }
  if (!displayAvailable (error))
    return (false);

  Eigen::AlignedBox3f box;
  std::vector<vtkSmartPointer<vtkPolyData>> poly_data;
  for (const MeshView& view : views)
    poly_data.push_back (polyDataOf (*view.mesh, box));
  if (box.isEmpty()) {
    error = "nothing to render: the mesh holds no triangle";
    return (false);
  }
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering (1);
  window->SetSize (width, height);
  window->SetMultiSamples (0);
  vtkNew<vtkCamera> camera;
  const double share = 1.0 / static_cast<double> (views.size());
  placeCamera (*camera, box, share * width / height);
  for (std::size_t i = 0; i < views.size(); ++i)
    addViewport (
        *window, *poly_data[i], views[i].title, *camera, share * i, share * (i + 1));
  window->Render();

  vtkNew<vtkWindowToImageFilter> image;
  image->SetInput (window);
  image->SetInputBufferTypeToRGB();
  image->ReadFrontBufferOff();
  image->Update();
  return (writeAtomically (
      path,
      [&] (const std::string& temporary, std::string&) {
        vtkNew<vtkPNGWriter> writer;
        writer->SetFileName (temporary.c_str());
        writer->SetInputConnection (image->GetOutputPort());
        writer->Write();
        return (writer->GetErrorCode() == 0);
      },
      error));
}

bool
fan_mesh_tools::viewMeshes (const std::vector<MeshView>& views, std::string& error)
{
  if (!displayAvailable (error))
    return (false);
  pcl::visualization::PCLVisualizer viewer ("pcl_fan_mesh");
  viewer.setBackgroundColor (1.0, 1.0, 1.0);
  for (std::size_t i = 0; i < views.size(); ++i) {
    int viewport = 0;
    const double share = 1.0 / static_cast<double> (views.size());
    viewer.createViewPort (share * i, 0.0, share * (i + 1), 1.0, viewport);
    const std::string id = "mesh" + std::to_string (i);
    viewer.addPolygonMesh (*views[i].mesh, id, viewport);
    viewer.addText (views[i].title, 10, 10, 18, 0.0, 0.0, 0.0, id + "_title", viewport);
  }
  viewer.resetCamera();
  viewer.spin();
  return (true);
}
