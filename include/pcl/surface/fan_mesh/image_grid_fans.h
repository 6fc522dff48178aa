/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The fans of a range image: centres on a lattice of its pixels, each fan the ring of
 * the eight pixels around its centre, in the image's own angular order.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/fan_mesh/image_pixels.h>
#include <pcl/surface/fan_mesh/triangle_merge.h>
#include <pcl/surface/fan_mesh_statistics.h>

namespace pcl {
namespace fan_mesh {
/** \brief The fans of an organized cloud, from its image grid (no search, no plane
 * fit: the ring of pixels is the fan's angular order). The centres are the pixels of
 * even row and column: their fans tile the image, each square of four pixels split in
 * two triangles by the one centre among its corners. A fan triangle is made when the
 * image allows it (ImagePixels::spans: members, no edge across a depth jump, not seen
 * edge-on). A square no fan triangle covers (its centre pixel has no point, or the
 * image refused its triangles there) is split along its shorter diagonal, or gets the
 * one triangle of its three members, by the same rule. Every triangle runs the same way
 * round in the image, so the set is consistently oriented; no two overlap. Into \a
 * triangles (overwritten), row by row; the figures into \a statistics (centers,
 * triangles_before_tsr). The triangles are the same for any thread count. */
PCL_FAN_MESH_EXPORTS void
imageGridFans (const ImagePixels& pixels,
               unsigned int threads,
               TriangleList& triangles,
               FanMeshStatistics& statistics);
} // namespace fan_mesh
} // namespace pcl
