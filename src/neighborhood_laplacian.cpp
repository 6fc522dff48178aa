/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/common/eigen.h>
#include <pcl/fan_mesh/thread_count.h>
#include <pcl/surface/fan_mesh/neighborhood_laplacian.h>

#include <cmath>
#include <limits>
#include <utility>

pcl::fan_mesh::NeighborhoodLaplacian::NeighborhoodLaplacian (
    Positions positions,
    std::vector<std::uint32_t> offsets,
    std::vector<std::uint32_t> neighbors)
: positions_ (std::move (positions))
, offsets_ (std::move (offsets))
, neighbors_ (std::move (neighbors))
{
  original_ = positions_;
  next_.resize (positions_.size());
  setGeometricSigmas (distance_sigma_, 0.35);
}

void
pcl::fan_mesh::NeighborhoodLaplacian::setGeometricSigmas (double distance_sigma,
                                                          double normal_sigma)
{
  distance_sigma_ = distance_sigma;
  normal_inverse_variance_ = 1.0 / (normal_sigma * normal_sigma);
  distance_weights_.clear(); // computed by the first geometric step that needs them
  normals_.clear();          // the weights of the next geometric step need new normals
}

void
pcl::fan_mesh::NeighborhoodLaplacian::setMoveDirections (Positions directions)
{
  directions_ = std::move (directions);
}

void
pcl::fan_mesh::NeighborhoodLaplacian::computeDistanceWeights()
{
  // The distance weights come from the original positions, as a mesh's weights from its
  // first shape; the scale of a point is its mean neighbour distance, so that they
  // adapt to density jumps where scan views overlap.
  distance_weights_.assign (neighbors_.size(), 0.0f);
#pragma omp parallel for num_threads(pcl::fan_mesh::threadCount(threads_))
  for (long long i = 0; i < static_cast<long long> (positions_.size()); ++i) {
    double sum = 0.0;
    for (std::uint32_t n = offsets_[i]; n < offsets_[i + 1]; ++n)
      sum += (original_[neighbors_[n]] - original_[i]).norm();
    const std::uint32_t count = offsets_[i + 1] - offsets_[i];
    const double sigma = distance_sigma_ * (count > 0 ? sum / count : 0.0);
    const double inverse_variance = sigma > 0.0 ? 1.0 / (2.0 * sigma * sigma) : 0.0;
    for (std::uint32_t n = offsets_[i]; n < offsets_[i + 1]; ++n)
      distance_weights_[n] = static_cast<float> (std::exp (
          -(original_[neighbors_[n]] - original_[i]).squaredNorm() * inverse_variance));
  }
}

Eigen::Vector3d
pcl::fan_mesh::NeighborhoodLaplacian::laplacianOf (std::size_t i,
                                                   LaplacianWeighting weighting) const
{
  const Eigen::Vector3d& p = positions_[i];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double weights = 0.0;
  const bool uniform = weighting == LaplacianWeighting::uniform;
  for (std::uint32_t n = offsets_[i]; n < offsets_[i + 1]; ++n) {
    const double w = uniform ? 1.0 : weights_[n];
    sum += w * (positions_[neighbors_[n]] - p);
    weights += w;
  }
  if (!(weights > 0.0))
    return (Eigen::Vector3d::Zero());
  const Eigen::Vector3d mean = sum / weights;
  if (!directions_.empty()) {
    // Along the ray to the neighbours' plane: the normal part of the mean over the
    // ray's cosine to the normal. The mean's part along the surface, which irregular
    // sampling gives it, would move a point seen at an angle off the surface.
    const Eigen::Vector3d& ray = directions_[i];
    const double cosine = ray.dot (normals_[i]);
    return (normals_[i].dot (mean) /
            std::copysign (std::max (std::abs (cosine), min_ray_cosine), cosine) * ray);
  }
  if (uniform)
    return (mean);
  return (normals_[i].dot (mean) * normals_[i]);
}

void
pcl::fan_mesh::NeighborhoodLaplacian::step (double factor, LaplacianWeighting weighting)
{
  if ((weighting == LaplacianWeighting::geometric || !directions_.empty()) &&
      normals_.size() != positions_.size())
    estimateNormals();
#pragma omp parallel for num_threads(pcl::fan_mesh::threadCount(threads_))
  for (long long i = 0; i < static_cast<long long> (positions_.size()); ++i)
    next_[i] =
        positions_[i] + factor * laplacianOf (static_cast<std::size_t> (i), weighting);
  positions_.swap (next_);
}

void
pcl::fan_mesh::NeighborhoodLaplacian::estimateNormals()
{
  const std::size_t n = positions_.size();
  if (distance_weights_.size() != neighbors_.size())
    computeDistanceWeights();
  planes_.assign (n, LocalPlane());
  const int threads = pcl::fan_mesh::threadCount (threads_);
#pragma omp parallel for num_threads(threads)
  for (long long i = 0; i < static_cast<long long> (n); ++i)
    planes_[i] = fitPlane (static_cast<std::size_t> (i));
  normals_.resize (n);
#pragma omp parallel for num_threads(threads)
  for (long long i = 0; i < static_cast<long long> (n); ++i)
    normals_[i] = planes_[selectPlane (static_cast<std::size_t> (i))].normal;
  weights_.resize (neighbors_.size());
#pragma omp parallel for num_threads(threads)
  for (long long i = 0; i < static_cast<long long> (n); ++i)
    for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
      const double deviation =
          1.0 - std::abs (normals_[i].dot (normals_[neighbors_[k]]));
      weights_[k] =
          distance_weights_[k] *
          std::exp (static_cast<float> (-deviation * normal_inverse_variance_));
    }
}

pcl::fan_mesh::NeighborhoodLaplacian::LocalPlane
pcl::fan_mesh::NeighborhoodLaplacian::fitPlane (std::size_t i) const
{
  LocalPlane plane;
  const std::uint32_t count = offsets_[i + 1] - offsets_[i];
  plane.centroid = positions_[i];
  if (count < 2)
    return (plane);
  for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k)
    plane.centroid += positions_[neighbors_[k]];
  plane.centroid /= static_cast<double> (count + 1);
  Eigen::Matrix3d covariance =
      (positions_[i] - plane.centroid) * (positions_[i] - plane.centroid).transpose();
  for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
    const Eigen::Vector3d d = positions_[neighbors_[k]] - plane.centroid;
    covariance += d * d.transpose();
  }
  // Float eigen-analysis of the centred covariance: the normal needs no more, and it is
  // twice as fast.
  float eigen_value;
  Eigen::Vector3f eigen_vector;
  pcl::eigen33 (Eigen::Matrix3f (covariance.cast<float>()), eigen_value, eigen_vector);
  const double trace = covariance.trace();
  if (trace > 0.0 && std::isfinite (eigen_vector.squaredNorm())) {
    plane.normal = eigen_vector.cast<double>();
    plane.variation = eigen_value / trace;
    plane.mean_sqr_spread = trace / static_cast<double> (count + 1);
  }
  return (plane);
}

std::size_t
pcl::fan_mesh::NeighborhoodLaplacian::selectPlane (std::size_t i) const
{
  // Among the planes of i's neighbourhood and of its neighbours' neighbourhoods, the
  // one that is flat and that i lies on: surface variation plus i's squared distance to
  // the plane relative to the plane's spread. Next to a sharp edge this is a plane
  // inside i's own face.
  const auto score = [&] (std::size_t j) {
    const LocalPlane& plane = planes_[j];
    if (!(plane.mean_sqr_spread > 0.0))
      return (std::numeric_limits<double>::infinity());
    const double distance = plane.normal.dot (positions_[i] - plane.centroid);
    return (plane.variation + distance * distance / plane.mean_sqr_spread);
  };
  std::size_t best = i;
  double best_score = score (i);
  for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
    const double s = score (neighbors_[k]);
    if (s < best_score)
      best = neighbors_[k], best_score = s;
  }
  return (best);
}
