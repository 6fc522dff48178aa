/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The manifold mesh of a range image's fans: what the image grid leaves to be done.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/fan_mesh/image_pixels.h>
#include <pcl/surface/fan_mesh/triangle_merge.h>
#include <pcl/surface/fan_mesh_statistics.h>

#include <Eigen/Core>

namespace pcl {
namespace fan_mesh {
/** \brief Make the image grid's fans (imageGridFans) a manifold mesh facing \a sensor.
 * The grid's fans already are one in all but two ways: each edge is in at most two
 * triangles, which run along it opposite ways, and none overlaps another. What is left:
 * - a pixel whose triangles form more than one fan (a pinch, where two squares meet at
 *   a corner only) keeps its fan of most triangles (of equal ones, the first in
 *   triangle order); the others are removed, and the pixels they touched are looked at
 *   again, in pixel order, until every pixel is one fan;
 * - all triangles are turned to face the sensor when most of their area faces away
 *   (they all run the same way round in the image, so they face the same side).
 * The holes are where the sensor saw nothing and stay open. \a triangles (the fans, in
 * their order) become the mesh in the same order. Counted in \a statistics:
 * removed_extra_fans, boundary_loops, components (closed_components stays 0: a mesh
 * seen from one viewpoint has a border). */
PCL_FAN_MESH_EXPORTS void
imageGridMesh (const ImagePixels& pixels,
               const Eigen::Vector3f& sensor,
               TriangleList& triangles,
               FanMeshStatistics& statistics);
} // namespace fan_mesh
} // namespace pcl
