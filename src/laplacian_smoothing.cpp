/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/point_types.h>

#include <pcl/impl/instantiate.hpp>
#include <pcl/surface/impl/laplacian_smoothing.hpp>

PCL_INSTANTIATE (LaplacianSmoothing, PCL_XYZ_POINT_TYPES)
