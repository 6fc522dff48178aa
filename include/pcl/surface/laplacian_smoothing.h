/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/search/search.h>
#include <pcl/surface/fan_mesh/neighborhood_laplacian.h>
#include <pcl/surface/processing.h>
#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <string>

namespace pcl {
/** \brief Laplacian smoothing of a point cloud over K-nearest-neighbour neighbourhoods
 * (the Fan-Meshes paper, §4.1: the discrete Laplacian with the mesh's 1-rings replaced
 * by neighbourhoods), to remove range noise from raw scans before meshing.
 *
 * Three operators, chosen with setScheme () and setWeighting ():
 * - Scheme::laplacian with Weighting::uniform and lambda 1 is the paper's operator:
 * every point moves to the centroid of its K neighbours. It shrinks curved surfaces.
 * - Scheme::taubin: each iteration is a lambda step and a mu step (mu < -lambda),
 * Taubin's low-pass filter, which does not shrink.
 * - Weighting::geometric: weights fall with the distance to the neighbour (relative to
 * the point's mean neighbour distance) and with the deviation of the neighbour's
 * normal, and the point moves along its normal only; points on the two faces of a sharp
 * edge then do not average, and points do not drift along the surface (Guskov et al.'s
 * geometry-dependent weights, the paper's [12]).
 *
 * It is a pcl::CloudSurfaceProcessing, as pcl::MovingLeastSquares, so the two are
 * interchangeable. Unlike a pcl::Filter it removes nothing: the output has every input
 * point in the input's order, with every field other than x, y, z untouched (colour,
 * intensity, normals). Only the finite points among the indices move, and only they are
 * neighbours; the others are copied unchanged. Neighbourhoods are searched once, on the
 * input positions, with the search set by setSearchMethod () (a
 * pcl::search::UniformGrid, exact and the fastest on scans, when none). \code
 * pcl::LaplacianSmoothing<pcl::PointXYZ> smoothing;
 * smoothing.setInputCloud (cloud);
 * pcl::PointCloud<pcl::PointXYZ> smoothed;
 * smoothing.process (smoothed);
 * \endcode
 * \author pcl_fan_mesh developers
 * \ingroup surface
 */
template <typename PointT>
class LaplacianSmoothing : public CloudSurfaceProcessing<PointT, PointT> {
public:
  using Ptr = shared_ptr<LaplacianSmoothing<PointT>>;
  using ConstPtr = shared_ptr<const LaplacianSmoothing<PointT>>;
  using PointCloud = pcl::PointCloud<PointT>;
  using SearchPtr = typename pcl::search::Search<PointT>::Ptr;

  /** \brief One iteration: a Laplacian step, or Taubin's lambda and mu steps. */
  enum class Scheme {
    laplacian, ///< p += lambda L(p) per iteration
    taubin     ///< p += lambda L(p), then p += mu L(p), per iteration
  };
  using Weighting = fan_mesh::LaplacianWeighting;

  /** \brief Neighbour search; a pcl::search::UniformGrid when none is set. */
  inline void
  setSearchMethod (const SearchPtr& search)
  {
    search_ = search;
  }
  inline SearchPtr
  getSearchMethod () const
  {
    return (search_);
  }

  /** \brief Threads (OpenMP) for the search and the steps; 0 means all cores. Default
   * 0. Every step moves all points from the previous positions, so the result is the
   * same for any number. */
  void
  setNumberOfThreads (unsigned int threads = 0);
  inline unsigned int
  getNumberOfThreads () const
  {
    return (threads_);
  }

  /** \brief Neighbours of a point (the point itself not counted), 2 to 256. Default 12
   * (with 8, the noisy horse needs 30 iterations for the accuracy 12 gives in 20;
   * README). */
  inline void
  setKSearch (int k)
  {
    k_ = k;
  }
  inline int
  getKSearch () const
  {
    return (k_);
  }

  /** \brief Iterations, 0 to 10000 (0 copies the input). Default 20. */
  inline void
  setIterations (int iterations)
  {
    iterations_ = iterations;
  }
  inline int
  getIterations () const
  {
    return (iterations_);
  }

  /** \brief Default Scheme::taubin. */
  inline void
  setScheme (Scheme scheme)
  {
    scheme_ = scheme;
  }
  inline Scheme
  getScheme () const
  {
    return (scheme_);
  }

  /** \brief Default Weighting::uniform: on the noisy horse scan it is the more accurate
   * and the cheaper (README); Weighting::geometric keeps sharp edges (a noisy cube's
   * stay at 89 degrees where uniform weights round them to 67). */
  inline void
  setWeighting (Weighting weighting)
  {
    weighting_ = weighting;
  }
  inline Weighting
  getWeighting () const
  {
    return (weighting_);
  }

  /** \brief Move each point only along its viewing ray, where range noise lies: from
   * the point's own viewpoint when PointT has one (vp_x, vp_y, vp_z, as
   * pcl::PointWithViewpoint: a scan merged from several views), else from the input
   * cloud's sensor_origin_ (a PCD's VIEWPOINT). The points do not slide along the
   * surface, so the scan's sampling stays as it was. A point at its viewpoint, or whose
   * viewpoint is not finite, stays in place. Default false: free moves (uniform
   * weights) or along the normal (geometric ones). */
  inline void
  setAlongViewingRays (bool along)
  {
    along_rays_ = along;
  }
  inline bool
  getAlongViewingRays () const
  {
    return (along_rays_);
  }

  /** \brief Step factor lambda, in (0, 1]; 1 moves a point to its neighbours'
   * (weighted) mean. Default 0.6307 (Taubin's pass-band pair with mu). */
  inline void
  setLambda (double lambda)
  {
    lambda_ = lambda;
  }
  inline double
  getLambda () const
  {
    return (lambda_);
  }

  /** \brief Taubin's second factor mu, in [-1, -lambda). Default -0.6732. */
  inline void
  setMu (double mu)
  {
    mu_ = mu;
  }
  inline double
  getMu () const
  {
    return (mu_);
  }

  /** \brief Geometric weights: sigma of the distance weight, in units of each point's
   * mean neighbour distance, 0.1 to 10. Default 1. */
  inline void
  setDistanceSigma (double sigma)
  {
    distance_sigma_ = sigma;
  }
  inline double
  getDistanceSigma () const
  {
    return (distance_sigma_);
  }

  /** \brief Geometric weights: sigma of the normal deviation weight (radians), 0.01 to
   * pi. Default 0.35 (20 degrees): a neighbour whose normal is 45 degrees off weighs 2
   * % of one in the same plane. */
  inline void
  setNormalSigma (double sigma)
  {
    normal_sigma_ = sigma;
  }
  inline double
  getNormalSigma () const
  {
    return (normal_sigma_);
  }

protected:
  using CloudSurfaceProcessing<PointT, PointT>::input_;
  using CloudSurfaceProcessing<PointT, PointT>::indices_;

  std::string
  getClassName () const
  {
    return ("LaplacianSmoothing");
  }

  void
  performProcessing (PointCloud& output) override;

private:
  /** \brief Reject parameters out of range with a PCL_ERROR; true when all are usable.
   */
  bool
  checkParameters () const;

  /** \brief §4.1: the K-neighbourhoods that replace the 1-rings, over the finite
   * indexed points
   * (\a members, cloud indices), as positions relative to their centroid \a origin. */
  fan_mesh::NeighborhoodLaplacian
  collectNeighborhoods (const Indices& members, Eigen::Vector3d& origin) const;

  /** \brief The unit direction of the viewing ray of each of \a members, by
   * setAlongViewingRays (). */
  fan_mesh::NeighborhoodLaplacian::Positions
  viewingRays (const Indices& members) const;

  /** \brief The iterations of the chosen scheme. */
  void
  smooth (fan_mesh::NeighborhoodLaplacian& laplacian) const;

  SearchPtr search_;
  unsigned int threads_{0};
  int k_{12};
  int iterations_{20};
  Scheme scheme_{Scheme::taubin};
  Weighting weighting_{Weighting::uniform};
  double lambda_{0.6307};
  double mu_{-0.6732};
  double distance_sigma_{1.0};
  double normal_sigma_{0.35};
  bool along_rays_{false};
};
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/surface/impl/laplacian_smoothing.hpp>
#endif
