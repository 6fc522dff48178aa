/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Composite scenes for the virtual scanner: unions of analytic shapes, and named scenes
 * built from them with the camera that frames them.
 */

#pragma once

#include "eval/range_camera.h"
#include "eval/scan_simulator.h"

#include <vector>

namespace fan_mesh_tools {

/** \brief The union of \a parts (at least one, none null; the union shares them).
 *
 * - signedDistance () is the minimum of the parts': exact outside the union, and inside
 *   it a lower bound of the depth, so sphere tracing stays safe.
 * - area () is the sum of the parts' areas: exact for parts that do not overlap (a box
 *   before a wall), too large by the hidden surface where they do.
 * - bounds () is the box around the parts' boxes.
 * - sampleSurface () draws from the parts by area and keeps the samples that lie inside
 *   no other part, so that the samples are uniform on the union's surface even where
 *   parts overlap (deterministic for a seed).
 *
 * Throws std::invalid_argument for no part or a null part. */
Shape::ConstPtr
makeUnion (const std::vector<Shape::ConstPtr>& parts);

/** \brief A box in front of a wall, in metres, for a camera at the origin looking along
 * +z with y down (boxBeforeWallCamera ()): a 0.4 m cube, x and y in [-0.2, 0.2] and z
 * in [1.0, 1.4] (its face towards the camera 1 m away), before a wall of 3 x 3 m, 2 cm
 * thick, x and y in [-1.5, 1.5] and z in [2.0, 2.02] (its face 2 m away). Seen from the
 * camera, the cube's front face is the only part of it in view (the camera lies within
 * its x and y extent), so a depth image has two levels, 1 m and 2 m, with a 1 m step at
 * the cube's silhouette; the wall's area is counted with its back and its 2 cm sides.
 */
Shape::ConstPtr
makeBoxBeforeWall ();

/** \brief The camera of makeBoxBeforeWall (): width x height pixels at the origin,
 * looking along +z with y down (PCL's camera frame, the identity rotation), with a
 * horizontal field of view of 90 degrees, so that the image spans +-2 m across at the
 * wall: beyond the wall's edges at +-1.5 m (the left and right margins and the corners
 * for a 4:3 image) the rays miss. */
RangeCamera
boxBeforeWallCamera (int width, int height);

} // namespace fan_mesh_tools
