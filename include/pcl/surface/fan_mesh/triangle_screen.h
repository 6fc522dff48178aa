/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The triangle screen: the fans' triangles that are no surface. A spike to an outlier
 * has an edge far longer than the spacing of the points it leaves; a veil across a
 * depth jump is seen edge-on from the sensor and is long for the spacing there.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/fan_mesh/thread_count.h>
#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/surface/fan_mesh/triangle_merge.h>
#include <pcl/point_cloud.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief Whether \a cloud knows its sensor: it is organized (a range image, seen
 * from its sensor_origin_), or it sets sensor_origin_ or sensor_orientation_ (a PCD's
 * VIEWPOINT) away from PCL's defaults. */
template <typename PointT>
inline bool
hasSensor (const pcl::PointCloud<PointT>& cloud)
{
  return (cloud.isOrganized() || !cloud.sensor_origin_.template head<3>().isZero() ||
          !(cloud.sensor_orientation_.coeffs().array() ==
            Eigen::Quaternionf::Identity().coeffs().array())
               .all());
}

struct ScreenParameters {
  /// a triangle whose longest edge is over this many times the local spacing of one of
  /// its points is refused (a spike); 0: none is
  float max_edge_ratio = 0.0f;
  /// with a sensor: a triangle seen at more than this angle from the sensor's ray (its
  /// normal against the ray to its centre, either side), whose longest edge is over
  /// veil_edge_ratio times the local spacing, is refused (a veil); 0: none is
  float max_view_angle = 0.0f;
  float veil_edge_ratio = 3.0f;
  bool has_sensor = false;
  Eigen::Vector3f sensor_origin = Eigen::Vector3f::Zero();
  unsigned int threads = 0; ///< 0: all cores
};

/** \brief The local spacing of a point from \a squared, the squared lengths of the
 * edges its triangles' corners have there (two a corner; reordered): the median
 * length. */
PCL_FAN_MESH_EXPORTS float
medianEdgeLength (std::vector<float>& squared);

/** \brief Per point of \a positions, the medianEdgeLength of its edges to the points
 * that \a others_of (v, add) passes to add (u) for point v, once per corner each (0 for
 * a point with none); \a threads threads (OpenMP). */
template <typename OthersOf>
std::vector<float>
medianEdgeLengths (const PointPositions& positions,
                   const OthersOf& others_of,
                   int threads)
{
  std::vector<float> spacing (positions.size(), 0.0f);
#pragma omp parallel num_threads(threads)
  {
    std::vector<float> squared;
#pragma omp for schedule(static, 4096)
    for (long long v = 0; v < static_cast<long long> (positions.size()); ++v) {
      squared.clear();
      const Eigen::Vector3f p = positions[static_cast<index_t> (v)];
      others_of (static_cast<index_t> (v), [&] (index_t u) {
        squared.push_back ((Eigen::Vector3f (positions[u]) - p).squaredNorm());
      });
      if (!squared.empty())
        spacing[v] = medianEdgeLength (squared);
    }
  }
  return (spacing);
}

/** \brief Tells which triangles are spikes or veils, by the local spacing of their
 * points: the median length of a point's edges in the triangles it was built with (the
 * fans' neighbours: robust to one outlier among them, and to a pair of close points).
 */
class PCL_FAN_MESH_EXPORTS TriangleScreen {
public:
  /** \brief The spacing of each point of \a triangles (0 for a point in none). */
  TriangleScreen (const ScreenParameters& parameters,
                  const PointPositions& positions,
                  const TriangleList& triangles);

  /** \brief The screen with the spacing \a spacing of each point (medianEdgeLength of
   * its triangles' edges, 0 for a point in none), worked out already. */
  TriangleScreen (const ScreenParameters& parameters,
                  const PointPositions& positions,
                  std::vector<float> spacing);

  /** \brief Whether the screen refuses nothing (both rules off). */
  inline bool
  passesAll () const
  {
    return (passesAll (parameters_));
  }

  /** \brief Whether a screen with \a parameters refuses nothing. */
  static inline bool
  passesAll (const ScreenParameters& parameters)
  {
    return (!(parameters.max_edge_ratio > 0.0f) && !veilRuleOn (parameters));
  }

  /** \brief Why a triangle is refused. */
  enum class Refusal : std::uint8_t { none, spike, veil };

  /** \brief Whether \a t is refused, and why: a triangle both a spike and a veil is
   * a spike. */
  Refusal
  refusal (const std::array<index_t, 3>& t) const;

  /** \brief Whether triangle \a t is a surface: neither a spike nor a veil. */
  inline bool
  admits (const std::array<index_t, 3>& t) const
  {
    return (refusal (t) == Refusal::none);
  }

  /** \brief Whether \a t is a spike: a longest edge over max_edge_ratio spacings. */
  bool
  isSpike (const std::array<index_t, 3>& t) const;

  /** \brief Whether \a t is a veil: seen edge-on and long (max_view_angle). */
  bool
  isVeil (const std::array<index_t, 3>& t) const;

  /** \brief Find which of the triangles \a begin to \a end are refused, on the
   * screen's threads: \a triangle_at (i) gives the i-th, and \a on_refused (i, why) is
   * called for each refused one (from any thread, once for each i). Returns how many
   * were spikes and how many veils (a triangle counted once, as a spike first). */
  template <typename TriangleAt, typename OnRefused>
  std::array<std::size_t, 2>
  findRefused (std::size_t begin,
               std::size_t end,
               const TriangleAt& triangle_at,
               const OnRefused& on_refused) const
  {
    std::size_t spikes = 0, veils = 0;
#pragma omp parallel for schedule(static, 65536) reduction(+ : spikes, veils)         \
    num_threads(threadCount(parameters_.threads))
    for (long long i = static_cast<long long> (begin); i < static_cast<long long> (end);
         ++i) {
      const Refusal why = refusal (triangle_at (static_cast<std::size_t> (i)));
      spikes += why == Refusal::spike;
      veils += why == Refusal::veil;
      if (why != Refusal::none)
        on_refused (static_cast<std::size_t> (i), why);
    }
    return {spikes, veils};
  }

  /** \brief Remove the triangles admits () refuses from \a triangles, in order;
   * returns how many were spikes and how many veils (a triangle counted once, as a
   * spike first). */
  std::array<std::size_t, 2>
  removeRefused (TriangleList& triangles) const;

  /** \brief The local spacing of \a point (0 when no triangle has it). */
  inline float
  spacing (index_t point) const
  {
    return (spacing_[static_cast<std::size_t> (point)]);
  }

private:
  inline bool
  veilRuleOn () const
  {
    return (veilRuleOn (parameters_));
  }

  static inline bool
  veilRuleOn (const ScreenParameters& parameters)
  {
    return (parameters.has_sensor && parameters.max_view_angle > 0.0f);
  }

  /** The smallest spacing of the corners of \a t, and its longest edge. */
  std::array<float, 2>
  spacingAndLongestEdge (const std::array<index_t, 3>& t) const;

  ScreenParameters parameters_;
  const PointPositions& positions_;
  std::vector<float> spacing_;
  float min_view_cosine_ = 0.0f;
};
} // namespace fan_mesh
} // namespace pcl
