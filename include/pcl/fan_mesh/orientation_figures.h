/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The figures that decide which way round a component of the manifold mesh faces, and
 * the rule that decides it. The in-memory mesh (pcl::fan_mesh::buildManifoldMesh) and
 * the mesh written in pieces (pcl_fan_mesh_tiles) both turn their components by it.
 */

#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pcl {
namespace fan_mesh {
namespace manifold {
/** \brief What the orientation rule adds up over a component's triangles as they run:
 * the signed volume about one origin (six times it), how far their normals face a
 * viewpoint, their area and their vector area (both twice). */
struct OrientationFigures {
  double volume = 0.0, facing = 0.0, area = 0.0;
  Eigen::Vector3d vector_area{Eigen::Vector3d::Zero()};

  /** \brief Add the triangle (\a a, \a b, \a c), as it runs, seen from \a viewpoint
   * (all relative to the origin of the volume). */
  void
  add (const Eigen::Vector3d& a,
       const Eigen::Vector3d& b,
       const Eigen::Vector3d& c,
       const Eigen::Vector3d& viewpoint)
  {
    volume += a.dot (b.cross (c));
    const Eigen::Vector3d normal = (b - a).cross (c - a);
    facing += normal.dot (viewpoint - (a + b + c) / 3.0);
    area += normal.norm();
    vector_area += normal;
  }

  /** \brief Add \a other's figures, turned when \a turned. */
  void
  add (const OrientationFigures& other, bool turned)
  {
    const double sign = turned ? -1.0 : 1.0;
    volume += sign * other.volume;
    facing += sign * other.facing;
    area += other.area;
    vector_area += sign * other.vector_area;
  }

  /** \brief Whether the component is to be turned. One that encloses a volume faces
   * outward (positive volume): one known to be \a closed, or whose vector area is under
   * a tenth of its area, as when closed. Any other faces the viewpoint. */
  bool
  turns (bool closed) const
  {
    const bool encloses = closed || vector_area.norm() < 0.1 * area;
    return ((encloses ? volume : facing) < 0.0);
  }
};
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
