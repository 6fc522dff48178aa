/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The values the parameters of FanMeshReconstruction and LaplacianSmoothing take, each
 * kept here once: the classes' checks, the tools' option checks and their help are made
 * from them.
 */

#pragma once

#include <pcl/console/print.h>

#include <cmath>
#include <string>

namespace pcl {
namespace fan_mesh {
/** \brief The values of a parameter: lowest to highest, an end left out where it is
 * excluded. */
struct ParameterRange {
  double lowest, highest;
  bool lowest_excluded = false, highest_excluded = false;

  /** \brief Whether \a value lies in the range (never for NaN). */
  constexpr bool
  contains (double value) const
  {
    return ((lowest_excluded ? value > lowest : value >= lowest) &&
            (highest_excluded ? value < highest : value <= highest));
  }
};

/** \brief Whether K = \a k lies in \a range (k_range, smoothing_k_range); if not, a
 * PCL_ERROR after \a prefix (the class and the method) that gives the range. */
inline bool
checkK (const std::string& prefix, int k, const ParameterRange& range)
{
  if (range.contains (k))
    return (true);
  PCL_ERROR ("%sK = %d is out of range: use %g to %g.\n",
             prefix.c_str(),
             k,
             range.lowest,
             range.highest);
  return (false);
}

// FanMeshReconstruction

/** \brief K, the neighbours of a fan. */
constexpr ParameterRange k_range{3.0, 64.0};

/** \brief The minimum and the maximum vertex angle, in radians; the minimum below the
 * maximum. */
constexpr ParameterRange angle_range{0.0, M_PI};

/** \brief The insertion limit, from K on (the nearest neighbours searched for an
 * insertion). */
constexpr ParameterRange
insertionLimitRange (int k)
{
  return {static_cast<double> (k), 1024.0};
}

/** \brief The maximum insertion elevation, in radians. */
constexpr ParameterRange max_elevation_range{0.0, M_PI / 2.0};

/** \brief The umbrella closure, in turns of corner angles. */
constexpr ParameterRange umbrella_closure_range{0.5, 4.0};

/** \brief The center use limit (0: K - 2). */
constexpr ParameterRange center_use_limit_range{0.0, 1024.0};

/** \brief The maximum hole size of the manifold output, in boundary edges. */
constexpr ParameterRange max_hole_size_range{0.0, 1000.0};

/** \brief The maximum edge ratio of the spike rule, besides 0 (off). */
constexpr ParameterRange max_edge_ratio_range{1.0, 100.0};

/** \brief The near-copy ratio (fan_mesh::removeNearCopies), besides 0 (off). */
constexpr ParameterRange near_copy_ratio_range{0.0, 0.5, true, false};

/** \brief The maximum view angle of the veil rule, radians (0: off). */
constexpr ParameterRange max_view_angle_range{0.0, M_PI / 2.0};

// LaplacianSmoothing

/** \brief K of the smoothing, the neighbours of a point. */
constexpr ParameterRange smoothing_k_range{2.0, 256.0};

/** \brief The iterations of the smoothing (0 copies the input). */
constexpr ParameterRange smoothing_iterations_range{0.0, 10000.0};

/** \brief lambda, the step factor: (0, 1]. */
constexpr ParameterRange lambda_range{0.0, 1.0, true, false};

/** \brief Taubin's mu for a step factor \a lambda: [-1, -lambda). */
constexpr ParameterRange
taubinMuRange (double lambda)
{
  return {-1.0, -lambda, false, true};
}

/** \brief The distance sigma of the geometric weights, in mean neighbour distances. */
constexpr ParameterRange distance_sigma_range{0.1, 10.0};

/** \brief The normal sigma of the geometric weights, in radians. */
constexpr ParameterRange normal_sigma_range{0.01, M_PI};
} // namespace fan_mesh
} // namespace pcl
