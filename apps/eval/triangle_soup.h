/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * A mesh as plain vertex positions and index triples, the form the metrics, the
 * distance queries and the ray caster work on.
 */

#pragma once

#include <pcl/PolygonMesh.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace fan_mesh_tools {
using Triangle = std::array<std::uint32_t, 3>;

struct TriangleSoup {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Triangle> triangles;
};

/** \brief x, y, z of mesh.cloud (any numeric type) and its 3-vertex polygons, the
 * vertices relative to \a origin, subtracted in double (a mesh in UTM coordinates
 * beside a cloud loaded relative to that origin). Polygons of another size or with a
 * vertex out of range are left out. */
TriangleSoup
toTriangleSoup (const pcl::PolygonMesh& mesh,
                const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());
} // namespace fan_mesh_tools
