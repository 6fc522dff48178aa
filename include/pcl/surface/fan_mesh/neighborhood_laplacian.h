/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/fan_mesh/exports.h>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief How the neighbours of a point are weighted in the Laplacian (§4.1). */
enum class LaplacianWeighting : std::uint8_t {
  uniform,  ///< the paper's operator: every neighbour alike, the point moves towards
            ///< their centroid
  geometric ///< weights that fall with distance and with normal deviation; the move is
            ///< along the normal
};

/** \brief The discrete Laplacian of §4.1 over K-neighbourhoods (the paper's replacement
 * of mesh 1-rings), on positions of its own (doubles, relative to their centroid, so
 * that clouds far from the origin keep full precision).
 *
 * The neighbourhood graph is fixed at construction, as a mesh's 1-rings are; every
 * step() moves all points at once from the previous positions (Jacobi), so the result
 * does not depend on the point order. With geometric weights the normal of a point is
 * that of the neighbourhood, among its own and its neighbours', that is flattest and
 * that the point lies on, so that a point next to a sharp edge takes the normal of its
 * face rather than a blend of both faces.
 */
class PCL_FAN_MESH_EXPORTS NeighborhoodLaplacian {
public:
  using Positions =
      std::vector<Eigen::Vector3d, Eigen::aligned_allocator<Eigen::Vector3d>>;

  /** \param[in] positions the points
   * \param[in] offsets neighbours of point i are neighbors[offsets[i] .. offsets[i+1])
   * (size n+1) \param[in] neighbors positions' indices of the neighbours, the point
   * itself excluded */
  NeighborhoodLaplacian (Positions positions,
                         std::vector<std::uint32_t> offsets,
                         std::vector<std::uint32_t> neighbors);

  /** \brief Geometric weights: sigma of the distance weight in units of each point's
   * mean neighbour distance, and of the normal deviation weight in radians. */
  void
  setGeometricSigmas (double distance_sigma, double normal_sigma);

  /** \brief Threads of the loops over the points (OpenMP); 0 means all cores. */
  inline void
  setNumberOfThreads (unsigned int threads)
  {
    threads_ = threads;
  }

  /** \brief Moves each point only along its own unit direction (one per point, as the
   * positions; a zero direction holds its point in place), for either weighting: as
   * far along it as L(p) moves the point towards its neighbours' plane (the normal of
   * the last estimateNormals ()), that is the normal part of L(p) over the direction's
   * cosine to the normal (at least min_ray_cosine). Range noise lies along the viewing
   * rays, so that smoothing along them removes it without sliding points along the
   * surface. Empty (the default): uniform weights move freely, geometric ones along
   * the normal. */
  void
  setMoveDirections (Positions directions);

  /** \brief One step: p += factor * L(p), for all points at once. Geometric weights use
   * the normals of the last estimateNormals (). */
  void
  step (double factor, LaplacianWeighting weighting);

  /** \brief Normals from the current positions, as described above, and the geometric
   * weights from them; geometric steps use the last ones (estimated on first need). */
  void
  estimateNormals ();

  inline const Positions&
  positions () const
  {
    return (positions_);
  }

  /** \brief The smallest cosine between a move direction and the normal that a move
   * along the direction divides by: rays at up to 75 degrees from the normal reach the
   * plane, grazing ones go at most 4 times the normal part. */
  static constexpr double min_ray_cosine = 0.25;

private:
  /** \brief Best-fit plane of a point's neighbourhood (the point with its neighbours).
   */
  struct LocalPlane {
    Eigen::Vector3d centroid{Eigen::Vector3d::Zero()};
    Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};
    double variation{1.0}; ///< smallest eigenvalue / trace (0 flat, 1/3 isotropic)
    /// trace / points: mean squared distance to the centroid
    double mean_sqr_spread{0.0};
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  };

  /** \brief The distance part of the geometric weights, from the original positions. */
  void
  computeDistanceWeights ();

  /** \brief The plane of point i's neighbourhood by pcl::eigen33. */
  LocalPlane
  fitPlane (std::size_t i) const;

  /** \brief Which point's plane gives point i its normal (described in the class
   * comment). */
  std::size_t
  selectPlane (std::size_t i) const;

  /** \brief L(p_i) of point i: the weighted mean offset of its neighbours. */
  Eigen::Vector3d
  laplacianOf (std::size_t i, LaplacianWeighting weighting) const;

  Positions positions_, next_, original_;
  Positions normals_;
  Positions directions_; ///< per point, or empty: see setMoveDirections ()
  std::vector<LocalPlane, Eigen::aligned_allocator<LocalPlane>> planes_;
  std::vector<std::uint32_t> offsets_, neighbors_;
  std::vector<float>
      distance_weights_;       ///< per neighbour entry, from the original positions
  std::vector<float> weights_; ///< per neighbour entry: distance and normal weight
  double distance_sigma_{1.0};
  double normal_inverse_variance_{1.0};
  unsigned int threads_{1}; ///< 1 / sigma_n^2 on (1 - |cos|) ~ angle^2 / 2
};
} // namespace fan_mesh
} // namespace pcl
