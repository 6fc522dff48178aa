/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * First hits of rays on a triangle mesh, so that the virtual scanner can scan meshes
 * (the horse) as well as analytic shapes.
 */

#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "eval/scan_simulator.h"
#include "eval/triangle_distance.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace fan_mesh_tools {

/** \brief Ray casting on a triangle soup through a uniform grid of the triangles'
 * bounding boxes, walked cell by cell along the ray (3D DDA); exact Moller-Trumbore
 * hits in double. Thread-safe queries; cheap to copy.
 */
class MeshRayCaster {
public:
  explicit MeshRayCaster (const TriangleSoup& mesh);

  /** \brief Nearest hit at t >= 0 of origin + t direction (|direction| = 1); false when
   * none. */
  bool
  firstHit (const Eigen::Vector3d& origin,
            const Eigen::Vector3d& direction,
            double& t) const;

  const Eigen::AlignedBox3d&
  bounds () const;

private:
  struct TriangleCells;
  std::shared_ptr<const TriangleCells> cells_;
};

/** \brief A scan target over the mesh (copies the caster). */
ScanTarget
targetOf (const MeshRayCaster& caster);

} // namespace fan_mesh_tools
