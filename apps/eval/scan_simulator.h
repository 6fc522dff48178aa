/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Virtual range scanner over analytic shapes: scan-like clouds (a regular angular grid
 * per view, density jumps where views overlap, optional range noise) of surfaces whose
 * truth is known.
 */

#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace fan_mesh_tools {

/** \brief A closed surface given by a signed distance (negative inside). signedDistance
 * () is exact or a conservative lower bound, so it can be used for sphere tracing.
 */
class Shape {
public:
  using ConstPtr = std::shared_ptr<const Shape>;

  virtual ~Shape() = default;

  virtual double
  signedDistance (const Eigen::Vector3d& p) const = 0;

  /** \brief Exact surface area. */
  virtual double
  area () const = 0;

  virtual Eigen::AlignedBox3d
  bounds () const = 0;

  /** \brief n points uniformly distributed by area on the true surface (deterministic
   * for a seed). */
  virtual std::vector<Eigen::Vector3d>
  sampleSurface (std::size_t n, std::uint32_t seed) const = 0;
};

Shape::ConstPtr
makeSphere (const Eigen::Vector3d& center, double radius);

/** \brief Torus around the z axis through center. */
Shape::ConstPtr
makeTorus (const Eigen::Vector3d& center, double major_radius, double minor_radius);

/** \brief Axis-aligned box with sharp edges. */
Shape::ConstPtr
makeBox (const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents);

struct ScanView {
  Eigen::Vector3d position;
  Eigen::Vector3d target;
};

struct ScanSettings {
  int rows = 200;                  ///< regular angular grid per view (elevation steps)
  int cols = 200;                  ///< regular angular grid per view (azimuth steps)
  double field_of_view_deg = 40.0; ///< full angle of the square view frustum
  double range_noise_sigma = 0.0;  ///< Gaussian noise along the ray (absolute units)
  std::uint32_t seed = 1;
};

/** \brief What a scanner sees: a bounding box and the first hit of a ray. */
struct ScanTarget {
  /** First hit of origin + t direction (|direction| = 1) at t >= 0; false when the ray
   * misses. */
  using FirstHit = std::function<bool (
      const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double& t)>;

  ScanTarget (const Eigen::AlignedBox3d& box, FirstHit hit)
  : bounds (box), first_hit (std::move (hit))
  {}

  /** \brief targetOf (shape): so a Shape is scanned wherever a target is, e.g. scan
   * (*makeTorus (...), views, settings). The target refers to \a shape, which must
   * outlive it. */
  ScanTarget (const Shape& shape);

  Eigen::AlignedBox3d bounds;
  FirstHit first_hit;
};

/** \brief Sphere tracing of the shape's signed distance, with root refinement to ~1e-9
 * of the bounding-box diagonal. The target refers to shape, which must outlive it. */
ScanTarget
targetOf (const Shape& shape);

/** \brief Views aimed at the centre of the shape's bounding box, at distance_factor x
 * its diagonal. The first six are the +x,-x,+y,-y,+z,-z views (fewer when count < 6);
 * views beyond six lie on a Fibonacci sphere. Deterministic.
 */
std::vector<ScanView>
viewsAround (const Shape& shape, int count, double distance_factor = 2.0);

/** \brief viewsAround () for the shape bounded by box. */
std::vector<ScanView>
viewsAround (const Eigen::AlignedBox3d& box, int count, double distance_factor = 2.0);

/** \brief Which ray of a scan: the noise of a ray depends on these alone. */
struct RayKey {
  std::uint32_t seed = 1;
  std::size_t view = 0;
  int row = 0;
  int col = 0;
};

/** \brief What a range scanner reads along the ray origin + t direction (|direction| =
 * 1): the target's first hit, moved along the ray by Gaussian range noise of
 * range_noise_sigma (none when it is 0) that depends only on \a key. Shared by scan ()
 * and the organized range images of range_camera.h.
 * \return false (\a point unchanged) when the ray misses */
bool
measureRay (const ScanTarget& target,
            const Eigen::Vector3d& origin,
            const Eigen::Vector3d& direction,
            double range_noise_sigma,
            const RayKey& key,
            Eigen::Vector3d& point);

/** \brief Casts rows x cols rays per view and keeps the first hit of each ray (occluded
 * parts are not seen), then moves it along the ray by the range noise. Points are
 * ordered by view, row, column. The noise of a ray depends only on (seed, view, row,
 * column), so the cloud is the same for any thread count. \a view_of, when given,
 * receives the index in \a views of each point's view.
 */
pcl::PointCloud<pcl::PointXYZ>
scan (const ScanTarget& target,
      const std::vector<ScanView>& views,
      const ScanSettings& settings,
      std::vector<std::uint32_t>* view_of = nullptr);

/** \brief scan () with rows = cols chosen (from a coarse pilot scan) so that the whole
 * scan has about target_points points over the views.
 */
pcl::PointCloud<pcl::PointXYZ>
scanToSize (const ScanTarget& target,
            const std::vector<ScanView>& views,
            std::size_t target_points,
            double range_noise_sigma = 0.0,
            std::uint32_t seed = 1,
            std::vector<std::uint32_t>* view_of = nullptr);

} // namespace fan_mesh_tools
