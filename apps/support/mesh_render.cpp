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
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkLight.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkRenderWindow.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include "io/mesh_io.h"
#include <X11/Xlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace {
using Rgb = std::array<unsigned char, 3>;

/** The colours of the points of \a cloud from its rgb or rgba field (PCL's packed
 * 0x00RRGGBB in 4 bytes); empty when it has none, or when every point is black (a
 * field left unset). */
std::vector<Rgb>
coloursOf (const pcl::PCLPointCloud2& cloud)
{
  const pcl::PCLPointField* field = nullptr;
  for (const pcl::PCLPointField& f : cloud.fields)
    if ((f.name == "rgb" || f.name == "rgba") &&
        (f.datatype == pcl::PCLPointField::FLOAT32 ||
         f.datatype == pcl::PCLPointField::UINT32 ||
         f.datatype == pcl::PCLPointField::INT32) &&
        f.offset + 4 <= cloud.point_step)
      field = &f;
  const std::size_t n = static_cast<std::size_t> (cloud.width) * cloud.height;
  if (!field || cloud.data.size() < n * cloud.point_step)
    return {};
  std::vector<Rgb> colours (n);
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t packed = 0;
    std::memcpy (&packed, cloud.data.data() + i * cloud.point_step + field->offset, 4);
    colours[i] = {static_cast<unsigned char> ((packed >> 16) & 0xff),
                  static_cast<unsigned char> ((packed >> 8) & 0xff),
                  static_cast<unsigned char> (packed & 0xff)};
    any = any || (packed & 0xffffff) != 0;
  }
  return (any ? colours : std::vector<Rgb>());
}

/** The triangles of \a view's mesh as VTK poly data built directly (no per-point
 * conversion through PCL point types), with the points' colours as scalars when its
 * colour cloud has them; \a box grows by the vertices the triangles use, and \a used
 * gets those vertices. Non-finite points, which no triangle uses, are moved onto a used
 * one so that VTK's bounds stay finite. */
vtkSmartPointer<vtkPolyData>
polyDataOf (const fan_mesh_tools::MeshView& view,
            Eigen::AlignedBox3f& box,
            std::vector<Eigen::Vector3f>& used)
{
  const pcl::PolygonMesh& mesh = *view.mesh;
  std::vector<Eigen::Vector3f> positions = pcl::fan_mesh::positionsOf (mesh.cloud);
  std::vector<bool> is_used (positions.size(), false);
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
      is_used[v] = true;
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
    if (is_used[i])
      used.push_back (p);
  }
  vtkNew<vtkCellArray> triangles;
  triangles->SetData (offsets, connectivity);
  auto poly_data = vtkSmartPointer<vtkPolyData>::New();
  poly_data->SetPoints (points);
  poly_data->SetPolys (triangles);
  const std::vector<Rgb> colours =
      coloursOf (view.colours ? *view.colours : mesh.cloud);
  if (!colours.empty() && colours.size() == positions.size()) {
    vtkNew<vtkUnsignedCharArray> scalars;
    scalars->SetName ("rgb");
    scalars->SetNumberOfComponents (3);
    scalars->SetNumberOfTuples (static_cast<vtkIdType> (colours.size()));
    for (std::size_t i = 0; i < colours.size(); ++i)
      for (int c = 0; c < 3; ++c)
        scalars->SetValue (static_cast<vtkIdType> (3 * i + c), colours[i][c]);
    poly_data->GetPointData()->SetScalars (scalars);
  }
  return (poly_data);
}

/** Point normals for smooth shading of \a poly_data: at each vertex the sum of its
 * triangles' area-weighted normals, each turned towards \a eye first, so that they do
 * not cancel where neighbouring triangles are oriented apart (the overlapping fan set,
 * components of a manifold mesh facing apart). The triangles turned are wound the other
 * way too: OpenGL turns the normals of a triangle seen from behind away again. */
void
addNormalsFacing (vtkPolyData& poly_data, const Eigen::Vector3d& eye)
{
  const vtkIdType n = poly_data.GetNumberOfPoints();
  std::vector<Eigen::Vector3d> sums (static_cast<std::size_t> (n),
                                     Eigen::Vector3d::Zero());
  vtkDataArray* corners = poly_data.GetPolys()->GetConnectivityArray();
  const vtkIdType triangles = corners->GetNumberOfTuples() / 3;
  for (vtkIdType t = 0; t < triangles; ++t) {
    vtkIdType id[3];
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) {
      id[k] = static_cast<vtkIdType> (corners->GetTuple1 (3 * t + k));
      poly_data.GetPoint (id[k], p[k].data());
    }
    Eigen::Vector3d normal = (p[1] - p[0]).cross (p[2] - p[0]);
    if (normal.dot (eye - p[0]) < 0.0) {
      normal = -normal;
      corners->SetTuple1 (3 * t + 1, static_cast<double> (id[2]));
      corners->SetTuple1 (3 * t + 2, static_cast<double> (id[1]));
    }
    for (const vtkIdType v : id)
      sums[static_cast<std::size_t> (v)] += normal;
  }
  vtkNew<vtkFloatArray> normals;
  normals->SetName ("Normals");
  normals->SetNumberOfComponents (3);
  normals->SetNumberOfTuples (n);
  for (vtkIdType i = 0; i < n; ++i) {
    const Eigen::Vector3d& sum = sums[static_cast<std::size_t> (i)];
    const Eigen::Vector3d unit = sum.norm() > 0.0 ? Eigen::Vector3d (sum.normalized())
                                                  : Eigen::Vector3d::UnitZ();
    normals->SetTuple3 (i, unit.x(), unit.y(), unit.z());
  }
  poly_data.GetPointData()->SetNormals (normals);
}

/** The median over the triangles in view (a sample of at most 100000 per mesh) of the
 * mean on-screen length in pixels of a triangle's edges, seen by \a camera in
 * viewports of \a width x \a height pixels; 0 when no triangle is in view. */
double
medianEdgePixels (const std::vector<vtkSmartPointer<vtkPolyData>>& meshes,
                  vtkCamera& camera,
                  int width,
                  int height)
{
  vtkMatrix4x4* projection = camera.GetCompositeProjectionTransformMatrix (
      static_cast<double> (width) / height, -1.0, 1.0);
  Eigen::Matrix4d to_screen;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      to_screen (r, c) = projection->GetElement (r, c);
  std::vector<double> lengths;
  for (const auto& mesh : meshes) {
    vtkDataArray* corners = mesh->GetPolys()->GetConnectivityArray();
    const vtkIdType triangles = corners->GetNumberOfTuples() / 3;
    const vtkIdType stride = std::max<vtkIdType> (1, triangles / 100000);
    for (vtkIdType t = 0; t < triangles; t += stride) {
      Eigen::Vector2d pixel[3];
      bool in_front = true;
      for (int k = 0; k < 3 && in_front; ++k) {
        double p[3];
        mesh->GetPoint (static_cast<vtkIdType> (corners->GetTuple1 (3 * t + k)), p);
        const Eigen::Vector4d q = to_screen * Eigen::Vector4d (p[0], p[1], p[2], 1.0);
        in_front = q.w() > 0.0;
        pixel[k] = Eigen::Vector2d ((q.x() / q.w() + 1.0) * 0.5 * width,
                                    (q.y() / q.w() + 1.0) * 0.5 * height);
      }
      const Eigen::Vector2d centre = (pixel[0] + pixel[1] + pixel[2]) / 3.0;
      if (!in_front || !(centre.x() >= 0.0 && centre.x() <= width &&
                         centre.y() >= 0.0 && centre.y() <= height))
        continue;
      lengths.push_back (((pixel[1] - pixel[0]).norm() + (pixel[2] - pixel[1]).norm() +
                          (pixel[0] - pixel[2]).norm()) /
                         3.0);
    }
  }
  if (lengths.empty())
    return (0.0);
  std::nth_element (
      lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  return (lengths[lengths.size() / 2]);
}

/** One viewport: the mesh in its points' colours, shaded smoothly (with the normals of
 * addNormalsFacing) and with more ambient light, so that the colours keep their
 * brightness, when it has them, else shaded flat in light grey-blue; dark edges
 * when \a edges, its title, the shared camera and a light fixed to the camera (above
 * and to the right of the eye). */
void
addViewport (vtkRenderWindow& window,
             vtkPolyData& poly_data,
             const std::string& title,
             vtkCamera& camera,
             bool edges,
             double left,
             double right)
{
  const bool coloured = poly_data.GetPointData()->GetScalars() != nullptr;
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData (&poly_data);
  if (coloured) {
    mapper->ScalarVisibilityOn();
    mapper->SetColorModeToDirectScalars();
    mapper->SetScalarModeToUsePointData();
  }
  else
    mapper->ScalarVisibilityOff();
  vtkNew<vtkActor> actor;
  actor->SetMapper (mapper);
  vtkProperty* property = actor->GetProperty();
  property->SetColor (0.86, 0.89, 0.95);
  if (coloured)
    property->SetInterpolationToGouraud();
  else
    property->SetInterpolationToFlat();
  property->SetAmbient (coloured ? 0.35 : 0.15);
  property->SetDiffuse (coloured ? 0.65 : 0.85);
  property->SetEdgeVisibility (edges);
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

/** The width of each of \a views viewports side by side in a picture \a width wide. */
int
viewportWidth (int width, std::size_t views)
{
  return (std::max (1, static_cast<int> (width / static_cast<double> (views))));
}

/** The meshes of \a views as VTK poly data (polyDataOf) into \a poly_data, and the
 * camera of their picture at \a settings (chooseCamera, for a viewport of
 * viewportWidth) into \a camera; false when they hold no triangle. */
bool
sceneOf (const std::vector<fan_mesh_tools::MeshView>& views,
         const fan_mesh_tools::RenderSettings& settings,
         std::vector<vtkSmartPointer<vtkPolyData>>& poly_data,
         fan_mesh_tools::CameraSetting& camera)
{
  Eigen::AlignedBox3f box;
  std::vector<Eigen::Vector3f> used;
  poly_data.clear();
  for (const fan_mesh_tools::MeshView& view : views)
    poly_data.push_back (polyDataOf (view, box, used));
  if (box.isEmpty())
    return (false);
  camera = fan_mesh_tools::chooseCamera (
      settings.camera,
      settings.sensor,
      used,
      box,
      static_cast<double> (viewportWidth (settings.width, views.size())) /
          settings.height);
  return (true);
}

/** Sets \a camera to \a setting. */
void
placeCamera (vtkCamera& camera, const fan_mesh_tools::CameraSetting& setting)
{
  camera.SetViewAngle (setting.view_angle);
  camera.SetFocalPoint (setting.focal.x(), setting.focal.y(), setting.focal.z());
  camera.SetPosition (setting.position.x(), setting.position.y(), setting.position.z());
  camera.SetViewUp (setting.up.x(), setting.up.y(), setting.up.z());
  camera.OrthogonalizeViewUp();
  camera.SetClippingRange (setting.near, setting.far);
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
fan_mesh_tools::checkPngOptions (const PngOptions& given,
                                 RenderSettings& settings,
                                 std::string& error)
{
  if (!parseImageSize (given.size, settings.width, settings.height)) {
    error =
        "-png_size must be WxH with 16 to 8192 pixels each, not '" + given.size + "'";
    return (false);
  }
  if (!given.png.empty() && extensionOf (given.png) != "png") {
    error = "-png needs a file name ending in .png, not '" + given.png + "'";
    return (false);
  }
  if (given.edges != "auto" && given.edges != "on" && given.edges != "off") {
    error = "-edges must be on, off or auto, not '" + given.edges + "'";
    return (false);
  }
  settings.edges = given.edges == "on"    ? EdgeMode::on
                   : given.edges == "off" ? EdgeMode::off
                                          : EdgeMode::automatic;
  settings.camera.reset();
  if (!given.cam.empty()) {
    CameraSetting camera;
    if (!parseCamera (given.cam, camera, error))
      return (false);
    settings.camera = camera;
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
                             const RenderSettings& settings,
                             const std::string& path,
                             std::string& error,
                             RenderReport* report)
{
  if (!checkWritableFolder (path, error)) // before the rendering, which takes a while
    return (false);
  if (views.empty()) {
    error = "nothing to render";
    return (false);
  }
  if (!displayAvailable (error))
    return (false);

  std::vector<vtkSmartPointer<vtkPolyData>> poly_data;
  CameraSetting setting;
  if (!sceneOf (views, settings, poly_data, setting)) {
    error = "nothing to render: the mesh holds no triangle";
    return (false);
  }
  const int width = settings.width, height = settings.height;
  const double share = 1.0 / static_cast<double> (views.size());
  const int viewport_width = viewportWidth (width, views.size());
  vtkNew<vtkCamera> camera;
  placeCamera (*camera, setting);
  RenderReport drawn;
  drawn.median_edge_pixels =
      medianEdgePixels (poly_data, *camera, viewport_width, height);
  drawn.edges = settings.edges == EdgeMode::on ||
                (settings.edges == EdgeMode::automatic &&
                 drawn.median_edge_pixels >= kEdgeMinimumPixels);
  if (report)
    *report = drawn;

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering (1);
  window->SetSize (width, height);
  window->SetMultiSamples (0);
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (poly_data[i]->GetPointData()->GetScalars())
      addNormalsFacing (*poly_data[i], setting.position);
    addViewport (*window,
                 *poly_data[i],
                 views[i].title,
                 *camera,
                 drawn.edges,
                 share * i,
                 share * (i + 1));
  }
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
fan_mesh_tools::writeViewerCamera (const std::vector<MeshView>& views,
                                   const RenderSettings& settings,
                                   const std::string& path,
                                   std::string& error)
{
  if (!checkWritableFolder (path, error))
    return (false);
  std::vector<vtkSmartPointer<vtkPolyData>> poly_data;
  CameraSetting c;
  if (!sceneOf (views, settings, poly_data, c)) {
    error = "no camera for '" + path + "': the mesh holds no triangle";
    return (false);
  }
  // pcl_viewer's camera line: near,far/focal/position/up/fovy (radians)/window size/
  // window position.
  char line[512];
  std::snprintf (
      line,
      sizeof (line),
      "%.9g,%.9g/%.9g,%.9g,%.9g/%.9g,%.9g,%.9g/%.9g,%.9g,%.9g/%.9g/%d,%d/0,0\n",
      c.near,
      c.far,
      c.focal.x(),
      c.focal.y(),
      c.focal.z(),
      c.position.x(),
      c.position.y(),
      c.position.z(),
      c.up.x(),
      c.up.y(),
      c.up.z(),
      c.view_angle * M_PI / 180.0,
      settings.width,
      settings.height);
  return (writeAtomically (
      path,
      [&] (const std::string& temporary, std::string&) {
        std::FILE* file = std::fopen (temporary.c_str(), "w");
        if (!file)
          return (false);
        const bool written = std::fputs (line, file) >= 0;
        return (std::fclose (file) == 0 && written);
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
