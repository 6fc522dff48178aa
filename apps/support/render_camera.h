/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The camera of the pictures: the one a user gives (-cam, in pcl_viewer's syntax: its
 * camera line or .cam file, or the short form of focal point, position and up vector),
 * else the sensor's of the cloud (PCL's sensor_origin_ and sensor_orientation_, a PCD's
 * VIEWPOINT), else a fixed direction around the meshes.
 */

#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace fan_mesh_tools {
/** \brief A camera as pcl_viewer's -cam gives it: looking from \a position at \a focal
 * with \a up towards the top of the picture. */
struct CameraSetting {
  Eigen::Vector3d focal = Eigen::Vector3d::Zero(), position = Eigen::Vector3d::UnitZ(),
                  up = Eigen::Vector3d::UnitY();
  /// vertical view angle in degrees (pcl_viewer's fovy is in radians)
  double view_angle = 30.0;
  /// whether near and far were given (pcl_viewer's form); else they fit the meshes
  bool clipping_given = false;
  double near = 0.0, far = 0.0;
};

/** \brief Read -cam's \a text into \a camera: either
 *  - "fx,fy,fz/px,py,pz/ux,uy,uz": focal point, position and up vector (pcl_viewer's
 *    second to fourth groups), view angle 30 degrees, clipping fitted to the meshes;
 *  - pcl_viewer's camera line "near,far/fx,fy,fz/px,py,pz/ux,uy,uz/fovy/w,h/x,y"
 *    (fovy in radians, as pcl_viewer writes it; the window size and position are
 *    checked, the picture's size is -png_size's);
 *  - a file whose name ends in .cam holding that line (pcl_viewer's 'j' key writes
 *    one): its first non-empty line is read.
 * The numbers are read whole (no trailing text); position and focal point must differ,
 * the up vector must not be zero or along the view direction, 0 < fovy < pi and 0 <
 * near < far. False with \a error set to a one-line message otherwise. */
bool
parseCamera (const std::string& text, CameraSetting& camera, std::string& error);

/** \brief Where a cloud was taken from, as PCL keeps it in a cloud (sensor_origin_,
 * sensor_orientation_, a PCD's VIEWPOINT), in the coordinates of the pictures. The
 * sensor looks along +z of its frame with +y down (PCL's camera convention: the OpenNI
 * grabber's and OrganizedFastMesh's clouds). PCL reads the pose two ways: as the
 * sensor's place among the points (normal estimation turns normals towards
 * sensor_origin_) and as the transform of points kept in the sensor's own frame into a
 * world frame (pcl_viewer draws a cloud moved by it; the OpenNI grabber writes its
 * frames in the sensor's frame with a pose turned 180 degrees about x). The picture
 * takes the first when at least half of the points lie in front of the pose, else the
 * second: the cloud's own frame is the sensor's (its origin, +z forward, +y down). */
struct SensorPose {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  /// an organized cloud (height above 1): an image of the sensor, in its frame
  bool organized = false;
  /// where the cloud's own origin (0, 0, 0) lies in the pictures' coordinates
  Eigen::Vector3d frame_origin = Eigen::Vector3d::Zero();

  /** \brief Whether the pictures look from the sensor: a VIEWPOINT other than the
   * identity, or an organized cloud (whose identity VIEWPOINT says that its points are
   * in the sensor's own frame). */
  bool
  looksFromSensor () const;
};

/** \brief The camera of a picture of meshes whose used vertices are \a points (a sample
 * of them will do) within \a box, in a viewport of width over height \a aspect:
 *  - \a given (-cam) when there is one, with the clipping range fitted to \a box when
 * it gives none;
 *  - else, when \a sensor looks from the sensor, from its origin along its +z with its
 *    -y up, the view angle just wide enough for the points in front of it (the sensor's
 *    axis stays the centre of the picture); were fewer than half of them in front,
 * along the same direction and up from outside \a box;
 *  - else from the fixed direction (0.45, 0.35, 1) with y up, at the distance at which
 *    \a box's bounding sphere fills the view.
 * The result has its clipping range set. */
CameraSetting
chooseCamera (const std::optional<CameraSetting>& given,
              const SensorPose& sensor,
              const std::vector<Eigen::Vector3f>& points,
              const Eigen::AlignedBox3f& box,
              double aspect);
} // namespace fan_mesh_tools
