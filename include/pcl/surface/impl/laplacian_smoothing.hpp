/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#ifndef PCL_SURFACE_IMPL_LAPLACIAN_SMOOTHING_HPP_
#define PCL_SURFACE_IMPL_LAPLACIAN_SMOOTHING_HPP_

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/fan_mesh/nearest_ties.h>
#include <pcl/fan_mesh/thread_count.h>
#include <pcl/fan_mesh/viewpoint.h>
#include <pcl/search/uniform_grid.h>
#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/surface/fan_mesh_parameters.h>
#include <pcl/surface/laplacian_smoothing.h>

#include <pcl/surface/impl/processing.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

template <typename PointT>
void
pcl::LaplacianSmoothing<PointT>::performProcessing (PointCloud& output)
{
  output = *input_; // every point and field; only the positions of the smoothed points
                    // change
  if (!checkParameters())
    return;
  Indices members;
  members.reserve (indices_->size());
  for (const index_t index : *indices_)
    if (index >= 0 && static_cast<std::size_t> (index) < input_->size() &&
        pcl::isXYZFinite ((*input_)[index]))
      members.push_back (index);
  if (members.size() < 2 || iterations_ == 0)
    return;
  // In spatial order, the neighbourhoods of consecutive points share cache lines: in
  // the search and in every iteration.
  members = fan_mesh::mortonOrder (fan_mesh::PointPositions (*input_), members);

  Eigen::Vector3d origin;
  fan_mesh::NeighborhoodLaplacian laplacian = collectNeighborhoods (members, origin);
  if (along_rays_)
    laplacian.setMoveDirections (viewingRays (members));
  smooth (laplacian);
  const auto& positions = laplacian.positions();
  for (std::size_t m = 0; m < members.size(); ++m)
    output[members[m]].getVector3fMap() =
        (positions[m] + origin).template cast<float>();
}

template <typename PointT>
void
pcl::LaplacianSmoothing<PointT>::setNumberOfThreads (unsigned int threads)
{
  threads_ = fan_mesh::acceptThreads (threads, getClassName());
}

template <typename PointT>
bool
pcl::LaplacianSmoothing<PointT>::checkParameters() const
{
  const std::string prefix = "[pcl::" + getClassName() + "::process] ";
  const fan_mesh::ParameterRange& iterations = fan_mesh::smoothing_iterations_range;
  const fan_mesh::ParameterRange& lambdas = fan_mesh::lambda_range;
  const fan_mesh::ParameterRange mus = fan_mesh::taubinMuRange (lambda_);
  const fan_mesh::ParameterRange& distance_sigmas = fan_mesh::distance_sigma_range;
  const fan_mesh::ParameterRange& normal_sigmas = fan_mesh::normal_sigma_range;
  if (!fan_mesh::checkK (prefix, k_, fan_mesh::smoothing_k_range))
    return (false);
  if (!iterations.contains (iterations_))
    PCL_ERROR ("%s%d iterations is out of range: use %g to %g.\n",
               prefix.c_str(),
               iterations_,
               iterations.lowest,
               iterations.highest);
  else if (!lambdas.contains (lambda_))
    PCL_ERROR ("%slambda = %g is out of range: use (%g, %g].\n",
               prefix.c_str(),
               lambda_,
               lambdas.lowest,
               lambdas.highest);
  else if (scheme_ == Scheme::taubin && !mus.contains (mu_))
    PCL_ERROR ("%smu = %g is out of range: use [%g, -lambda) = [%g, %g).\n",
               prefix.c_str(),
               mu_,
               mus.lowest,
               mus.lowest,
               mus.highest);
  else if (!distance_sigmas.contains (distance_sigma_))
    PCL_ERROR ("%sdistance sigma %g is out of range: use %g to %g.\n",
               prefix.c_str(),
               distance_sigma_,
               distance_sigmas.lowest,
               distance_sigmas.highest);
  else if (!normal_sigmas.contains (normal_sigma_))
    PCL_ERROR ("%snormal sigma %g rad is out of range: use %g to pi.\n",
               prefix.c_str(),
               normal_sigma_,
               normal_sigmas.lowest);
  else
    return (true);
  return (false);
}

template <typename PointT>
pcl::fan_mesh::NeighborhoodLaplacian
pcl::LaplacianSmoothing<PointT>::collectNeighborhoods (const Indices& members,
                                                       Eigen::Vector3d& origin) const
{
  origin = Eigen::Vector3d::Zero();
  for (const index_t index : members)
    origin += (*input_)[index].getVector3fMap().template cast<double>();
  origin /= static_cast<double> (members.size());

  // Member positions by cloud index, to turn the search's cloud indices into positions'
  // indices.
  std::vector<std::uint32_t> member_of (input_->size(), 0);
  fan_mesh::NeighborhoodLaplacian::Positions positions (members.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    member_of[members[m]] = static_cast<std::uint32_t> (m);
    positions[m] =
        (*input_)[members[m]].getVector3fMap().template cast<double>() - origin;
  }

  SearchPtr search = search_; // the user's parameter is set up, never replaced
  if (!search)
    search.reset (new pcl::search::UniformGrid<PointT> (false));
  search->setInputCloud (input_, pcl::make_shared<const Indices> (members));
  // Up to k_ neighbours per point in fixed slots (filled in parallel), then packed.
  // They are the same for every exact search: distances recomputed, ties ordered by
  // index and the query widened across a tie at the k-th (nearest_ties.h), up to 8
  // times as many.
  const std::size_t k = static_cast<std::size_t> (k_);
  std::vector<std::uint32_t> slots (members.size() * k), counts (members.size(), 0);
#pragma omp parallel num_threads(fan_mesh::threadCount(threads_))
  {
    Indices found;
    std::vector<float> sqr_distances;
    struct Near {
      index_t index;
      float sqr_distance;
    };
    std::vector<Near> near;
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1024)
#endif
    for (long long m = 0; m < static_cast<long long> (members.size()); ++m) {
      const index_t self = members[m];
      const Eigen::Vector3f at = (*input_)[self].getVector3fMap();
      // The point itself, k_ neighbours and one beyond (which tells whether the k_-th
      // is tied with a point the search left out).
      for (int wanted = k_ + 2;; wanted = std::min (8 * (k_ + 2), 2 * wanted)) {
        search->nearestKSearch ((*input_)[self], wanted, found, sqr_distances);
        near.clear();
        float farthest = 0.0f;
        for (const index_t neighbor : found)
          if (neighbor != self) {
            near.push_back (
                {neighbor, ((*input_)[neighbor].getVector3fMap() - at).squaredNorm()});
            farthest = std::max (farthest, near.back().sqr_distance);
          }
        std::sort (near.begin(), near.end(), fan_mesh::nearerOrLowerIndex<Near>);
        if (near.size() < k || wanted >= 8 * (k_ + 2) ||
            !fan_mesh::tieAtCut (found.size(),
                                 static_cast<std::size_t> (wanted),
                                 farthest,
                                 near[k - 1].sqr_distance))
          break;
      }
      for (std::size_t i = 0; i < near.size() && counts[m] < k; ++i)
        slots[m * k + counts[m]++] = member_of[near[i].index];
    }
  }
  std::vector<std::uint32_t> offsets (1, 0), neighbors;
  neighbors.reserve (slots.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    neighbors.insert (
        neighbors.end(), slots.begin() + m * k, slots.begin() + m * k + counts[m]);
    offsets.push_back (static_cast<std::uint32_t> (neighbors.size()));
  }
  fan_mesh::NeighborhoodLaplacian laplacian (
      std::move (positions), std::move (offsets), std::move (neighbors));
  laplacian.setGeometricSigmas (distance_sigma_, normal_sigma_);
  laplacian.setNumberOfThreads (threads_);
  return (laplacian);
}

template <typename PointT>
pcl::fan_mesh::NeighborhoodLaplacian::Positions
pcl::LaplacianSmoothing<PointT>::viewingRays (const Indices& members) const
{
  const Eigen::Vector3d sensor =
      input_->sensor_origin_.template head<3>().template cast<double>();
  fan_mesh::NeighborhoodLaplacian::Positions rays (members.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    const PointT& point = (*input_)[members[m]];
    Eigen::Vector3d viewpoint = sensor;
    if constexpr (fan_mesh::has_viewpoint<PointT>)
      viewpoint = Eigen::Vector3d (point.vp_x, point.vp_y, point.vp_z);
    const Eigen::Vector3d ray =
        point.getVector3fMap().template cast<double>() - viewpoint;
    const double length = ray.norm();
    rays[m] = length > 0.0 && std::isfinite (length) ? Eigen::Vector3d (ray / length)
                                                     : Eigen::Vector3d::Zero();
  }
  return (rays);
}

template <typename PointT>
void
pcl::LaplacianSmoothing<PointT>::smooth (
    fan_mesh::NeighborhoodLaplacian& laplacian) const
{
  for (int iteration = 0; iteration < iterations_; ++iteration) {
    // Normals settle as the noise goes: they are estimated before iterations 1, 2, 3,
    // 5, 9, 17, ...
    if ((weighting_ == Weighting::geometric || along_rays_) &&
        (iteration & (iteration - 1)) == 0)
      laplacian.estimateNormals();
    laplacian.step (lambda_, weighting_);
    if (scheme_ == Scheme::taubin)
      laplacian.step (mu_, weighting_);
  }
}

#define PCL_INSTANTIATE_LaplacianSmoothing(T)                                          \
  template class PCL_FAN_MESH_EXPORTS pcl::LaplacianSmoothing<T>;

#endif // PCL_SURFACE_IMPL_LAPLACIAN_SMOOTHING_HPP_
