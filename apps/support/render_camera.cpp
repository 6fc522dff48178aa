/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "support/render_camera.h"

#include <Eigen/Geometry>

#include "io/printable_text.h"
#include "support/tool_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <vector>

namespace {
/** \a text cut at each \a separator (empty pieces kept). */
std::vector<std::string>
split (const std::string& text, char separator)
{
  std::vector<std::string> pieces (1);
  for (const char c : text)
    if (c == separator)
      pieces.emplace_back();
    else
      pieces.back() += c;
  return (pieces);
}

/** \a text without the white space around it. */
std::string
trimmed (const std::string& text)
{
  const char* space = " \t\r\n";
  const std::size_t first = text.find_first_not_of (space);
  if (first == std::string::npos)
    return ("");
  return (text.substr (first, text.find_last_not_of (space) - first + 1));
}

/** The \a count numbers separated by commas of \a group into \a values; false with \a
 * error naming \a what otherwise. */
bool
readGroup (const std::string& group,
           std::size_t count,
           const std::string& what,
           double* values,
           std::string& error)
{
  const std::vector<std::string> items = split (group, ',');
  bool read = items.size() == count;
  for (std::size_t i = 0; read && i < count; ++i)
    read = fan_mesh_tools::toNumber (items[i], values[i]);
  if (!read)
    error = "-cam: the " + what + " must be " + std::to_string (count) +
            " numbers separated by commas, not '" + group + "'";
  return (read);
}

/** The first non-empty line of the camera file \a path into \a line (as pcl_viewer
 * reads its .cam files); false with \a error set when it cannot be read. */
bool
readCameraFile (const std::string& path, std::string& line, std::string& error)
{
  std::ifstream file (path);
  if (!file) {
    error = "-cam: cannot read the camera file '" + path + "'";
    return (false);
  }
  for (std::string text; std::getline (file, text);)
    if (!trimmed (text).empty()) {
      line = trimmed (text);
      return (true);
    }
  error = "-cam: the camera file '" + path + "' holds no camera line";
  return (false);
}

/** The checks of a camera read: a view direction, an up vector across it, the angle
 * and the clipping range. */
bool
checkCamera (const fan_mesh_tools::CameraSetting& camera, std::string& error)
{
  const Eigen::Vector3d direction = camera.focal - camera.position;
  const double scale = std::max (camera.focal.norm(), camera.position.norm());
  if (!(direction.norm() > 1e-12 * std::max (scale, 1.0))) {
    error = "-cam: the position and the focal point must differ";
    return (false);
  }
  if (!(camera.up.norm() > 0.0) ||
      !(direction.normalized().cross (camera.up.normalized()).norm() > 1e-6)) {
    error = "-cam: the up vector must not be zero or along the view direction";
    return (false);
  }
  if (!(camera.view_angle > 0.0 && camera.view_angle < 180.0)) {
    error = "-cam: fovy must lie between 0 and pi radians (pcl_viewer's unit), not " +
            fan_mesh_tools::numberText (camera.view_angle * M_PI / 180.0);
    return (false);
  }
  if (camera.clipping_given && !(camera.near > 0.0 && camera.near < camera.far)) {
    error = "-cam: the clipping range must be near,far with 0 < near < far, not " +
            fan_mesh_tools::numberText (camera.near) + "," +
            fan_mesh_tools::numberText (camera.far);
    return (false);
  }
  return (true);
}
} // namespace

bool
fan_mesh_tools::parseCamera (const std::string& text,
                             CameraSetting& camera,
                             std::string& error)
{
  const std::string cam_suffix = ".cam";
  std::string line = text;
  if (text.size() >= cam_suffix.size() &&
      text.compare (text.size() - cam_suffix.size(), cam_suffix.size(), cam_suffix) ==
          0 &&
      !readCameraFile (text, line, error))
    return (false);
  const std::vector<std::string> groups = split (line, '/');
  if (groups.size() != 3 && groups.size() != 7) {
    error =
        "-cam must be focal/position/up as fx,fy,fz/px,py,pz/ux,uy,uz, pcl_viewer's "
        "near,far/fx,fy,fz/px,py,pz/ux,uy,uz/fovy/w,h/x,y or a .cam file, not '" +
        line + "'";
    return (false);
  }
  CameraSetting read;
  const std::size_t first = groups.size() == 7 ? 1 : 0; // the focal point's group
  if (!readGroup (groups[first], 3, "focal point", read.focal.data(), error) ||
      !readGroup (groups[first + 1], 3, "position", read.position.data(), error) ||
      !readGroup (groups[first + 2], 3, "up vector", read.up.data(), error))
    return (false);
  if (groups.size() == 7) {
    double clip[2], fovy = 0.0, window[2];
    if (!readGroup (groups[0], 2, "clipping range", clip, error) ||
        !readGroup (groups[4], 1, "fovy", &fovy, error) ||
        !readGroup (groups[5], 2, "window size", window, error) ||
        !readGroup (groups[6], 2, "window position", window, error))
      return (false);
    read.clipping_given = true;
    read.near = clip[0];
    read.far = clip[1];
    read.view_angle = fovy * 180.0 / M_PI;
  }
  if (!checkCamera (read, error))
    return (false);
  camera = read;
  return (true);
}

namespace {
/** Looks at the centre of \a box from \a towards_eye (a unit vector from the centre to
 * the eye) with \a up, from the distance at which the box's bounding sphere fills the
 * view angle in the narrower direction of a viewport of width over height \a aspect. */
fan_mesh_tools::CameraSetting
orbitCamera (const Eigen::AlignedBox3f& box,
             double aspect,
             const Eigen::Vector3d& towards_eye,
             const Eigen::Vector3d& up)
{
  const Eigen::Vector3d center = box.center().cast<double>();
  const double radius = std::max (0.5 * box.diagonal().cast<double>().norm(), 1e-9);
  fan_mesh_tools::CameraSetting camera;
  camera.view_angle = 30.0;
  const double half = 0.5 * camera.view_angle * M_PI / 180.0;
  const double fit =
      std::min (std::tan (half), std::tan (half) * aspect); // the narrower direction
  const double distance = 0.85 * radius / std::sin (std::atan (fit));
  camera.focal = center;
  camera.position = center + distance * towards_eye;
  camera.up = up;
  camera.clipping_given = true;
  camera.near = std::max (distance - 2.0 * radius, 1e-3 * distance);
  camera.far = distance + 2.0 * radius;
  return (camera);
}

/** From \a eye along \a rotation's +z with its -y up, the view angle just wide enough
 * for the points in front; nothing when fewer than half of \a points are in front. */
std::optional<fan_mesh_tools::CameraSetting>
viewFrom (const Eigen::Vector3d& eye,
          const Eigen::Matrix3d& rotation,
          const std::vector<Eigen::Vector3f>& points,
          double aspect)
{
  double need = 0.0, nearest = std::numeric_limits<double>::infinity(), farthest = 0.0,
         depth_sum = 0.0;
  std::size_t in_front = 0;
  for (const Eigen::Vector3f& point : points) {
    const Eigen::Vector3d local =
        rotation.transpose() * (point.cast<double>() - eye); // the sensor's frame
    if (!(local.z() > 0.0))
      continue;
    ++in_front;
    need = std::max ({need,
                      std::abs (local.y()) / local.z(),
                      std::abs (local.x()) / local.z() / aspect});
    nearest = std::min (nearest, local.z());
    farthest = std::max (farthest, local.z());
    depth_sum += local.z();
  }
  if (in_front == 0 || 2 * in_front < points.size())
    return (std::nullopt);
  fan_mesh_tools::CameraSetting camera;
  camera.view_angle =
      std::clamp (2.0 * std::atan (1.03 * need) * 180.0 / M_PI, 1.0, 160.0);
  camera.position = eye;
  camera.focal = eye + rotation.col (2) * (depth_sum / static_cast<double> (in_front));
  camera.up = -rotation.col (1);
  camera.clipping_given = true;
  camera.far = 1.1 * farthest;
  camera.near = std::max (0.9 * nearest, 1e-4 * camera.far);
  return (camera);
}

/** From the sensor: its pose in the cloud's frame, else the cloud's own frame, else
 * along the pose's direction from outside the box (SensorPose). */
fan_mesh_tools::CameraSetting
sensorCamera (const fan_mesh_tools::SensorPose& sensor,
              const std::vector<Eigen::Vector3f>& points,
              const Eigen::AlignedBox3f& box,
              double aspect)
{
  const Eigen::Quaterniond orientation =
      sensor.orientation.coeffs().norm() > 1e-6
          ? sensor.orientation.cast<double>().normalized()
          : Eigen::Quaterniond::Identity();
  const Eigen::Matrix3d rotation = orientation.toRotationMatrix();
  if (const auto camera = viewFrom (sensor.origin, rotation, points, aspect))
    return (*camera);
  if (const auto camera =
          viewFrom (sensor.frame_origin, Eigen::Matrix3d::Identity(), points, aspect))
    return (*camera);
  return (orbitCamera (box, aspect, -rotation.col (2), -rotation.col (1)));
}

/** \a camera with the clipping range that holds \a box. */
fan_mesh_tools::CameraSetting
fitClipping (fan_mesh_tools::CameraSetting camera, const Eigen::AlignedBox3f& box)
{
  const Eigen::Vector3d direction = (camera.focal - camera.position).normalized();
  double nearest = std::numeric_limits<double>::infinity(),
         farthest = -std::numeric_limits<double>::infinity();
  for (int corner = 0; corner < 8; ++corner) {
    const double depth = direction.dot (
        box.corner (static_cast<Eigen::AlignedBox3f::CornerType> (corner))
            .cast<double>() -
        camera.position);
    nearest = std::min (nearest, depth);
    farthest = std::max (farthest, depth);
  }
  camera.clipping_given = true;
  if (!(farthest > 0.0)) { // all behind the camera: nothing to see
    camera.near = 1e-3;
    camera.far = 1.0;
    return (camera);
  }
  const double margin = 0.01 * (farthest - nearest) + 1e-9 * farthest;
  camera.far = farthest + margin;
  camera.near = std::max (nearest - margin, 1e-4 * camera.far);
  return (camera);
}
} // namespace

bool
fan_mesh_tools::SensorPose::looksFromSensor() const
{
  const bool turned =
      orientation.coeffs().norm() > 1e-6 &&
      orientation.normalized().angularDistance (Eigen::Quaternionf::Identity()) > 1e-6f;
  return (organized || !origin.isZero (0.0) || turned);
}

fan_mesh_tools::CameraSetting
fan_mesh_tools::chooseCamera (const std::optional<CameraSetting>& given,
                              const SensorPose& sensor,
                              const std::vector<Eigen::Vector3f>& points,
                              const Eigen::AlignedBox3f& box,
                              double aspect)
{
  if (given)
    return (given->clipping_given ? *given : fitClipping (*given, box));
  if (sensor.looksFromSensor())
    return (sensorCamera (sensor, points, box, aspect));
  return (orbitCamera (box,
                       aspect,
                       Eigen::Vector3d (0.45, 0.35, 1.0).normalized(),
                       Eigen::Vector3d::UnitY()));
}
