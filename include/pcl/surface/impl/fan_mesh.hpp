/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#ifndef PCL_SURFACE_IMPL_FAN_MESH_HPP_
#define PCL_SURFACE_IMPL_FAN_MESH_HPP_

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/fan_mesh/thread_count.h>
#include <pcl/fan_mesh/viewpoint.h>
#include <pcl/search/uniform_grid.h>
#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/fan_mesh/far_points.h>
#include <pcl/surface/fan_mesh/image_grid_fans.h>
#include <pcl/surface/fan_mesh/image_grid_mesh.h>
#include <pcl/surface/fan_mesh/mesh_cloud.h>
#include <pcl/surface/fan_mesh/meshing_scale.h>
#include <pcl/surface/fan_mesh/near_copies.h>
#include <pcl/surface/fan_mesh_parameters.h>
#include <pcl/surface/triangle_selection_record.h>
#include <pcl/conversions.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace pcl {
namespace fan_mesh {
/** \brief A pcl::search::Search over \a cloud, asked for the neighbours of its points
 * by index. */
template <typename PointT>
class CloudSearch : public NeighborSearch {
public:
  CloudSearch (const pcl::search::Search<PointT>& search,
               const pcl::PointCloud<PointT>& cloud)
  : search_ (search), cloud_ (cloud)
  {}

  int
  nearestKSearch (index_t point,
                  int k,
                  Indices& indices,
                  std::vector<float>& sqr_distances) const override
  {
    return (search_.nearestKSearch (cloud_[point], k, indices, sqr_distances));
  }

private:
  const pcl::search::Search<PointT>& search_;
  const pcl::PointCloud<PointT>& cloud_;
};
} // namespace fan_mesh
} // namespace pcl

template <typename PointInT>
bool
pcl::FanMeshReconstruction<PointInT>::hasInput() const
{
  if (input_)
    return (true);
  PCL_ERROR ("[pcl::%s::reconstruct] no input cloud set.\n", getClassName().c_str());
  return (false);
}

template <typename PointInT>
void
pcl::FanMeshReconstruction<PointInT>::reconstruct (pcl::PolygonMesh& output)
{
  if (!hasInput()) {
    output = pcl::PolygonMesh();
    return;
  }
  // MeshConstruction::reconstruct's steps, except that performReconstruction converts
  // the cloud (alongside the search's build).
  output.header = input_->header;
  if (!this->initCompute()) {
    output.cloud.width = output.cloud.height = 1;
    output.cloud.data.clear();
    output.polygons.clear();
    return;
  }
  performReconstruction (output);
  this->deinitCompute();
}

template <typename PointInT>
void
pcl::FanMeshReconstruction<PointInT>::reconstruct (TriangleList& triangles)
{
  triangles.clear();
  if (!hasInput() || !this->initCompute())
    return;
  meshCloud (triangles, nullptr);
  this->deinitCompute();
}

template <typename PointInT>
void
pcl::FanMeshReconstruction<PointInT>::performReconstruction (pcl::PolygonMesh& output)
{
  meshCloud (output.polygons, &output.cloud);
}

template <typename PointInT>
void
pcl::FanMeshReconstruction<PointInT>::performReconstruction (
    std::vector<pcl::Vertices>& polygons)
{
  meshCloud (polygons, nullptr);
}

template <typename PointInT>
template <typename TriangleOutput>
void
pcl::FanMeshReconstruction<PointInT>::meshCloud (TriangleOutput& triangles,
                                                 pcl::PCLPointCloud2* cloud)
{
  // The triangles an earlier run left in the output are its storage: each
  // pcl::Vertices keeps its allocation, so that frames meshed one after another into
  // one mesh (a sensor's stream) allocate once. They are overwritten, or cleared
  // where no mesh is made (and when an exception leaves).
  struct ClearUnlessMeshed {
    TriangleOutput& triangles;
    bool meshed = false;
    ~ClearUnlessMeshed()
    {
      if (!meshed)
        triangles.clear();
    }
  } output{triangles};
  statistics_ = FanMeshStatistics();
  smoothed_.reset();
  // Buffers allocated between the parallel steps are mapped by all the threads.
  const fan_mesh::PopulationThreads population (fan_mesh::threadCount (threads_));
  // The output's cloud: the user's, or the smoothed one (in the user's scale).
  typename PointCloudIn::ConstPtr output_cloud = input_;
  const auto convertCloud = [&] {
    if (!cloud)
      return;
    cloud->data.clear(); // room mapped at once (toPCLPointCloud2 resizes, keeping the
                         // capacity)
    fan_mesh::reserveOnHugePages (cloud->data,
                                  output_cloud->size() * sizeof (PointInT));
    fan_mesh::toMeshCloud (*output_cloud, *cloud);
  };
  Indices valid;
  if (!checkParameters() || !collectValidPoints (valid)) {
    convertCloud();
    return;
  }
  statistics_.input_points = indices_->size();
  statistics_.points = valid.size();
  // Points far out from the bulk (a stray return) are meshed apart, first: they would
  // size the bulk's search grid and its walk's frame. A range image needs neither.
  Indices far;
  if (!usesImageGrid (*input_))
    far = fan_mesh::separateFarPoints (fan_mesh::PointPositions (*input_), valid);
  typename PointCloudIn::ConstPtr far_smoothed;
  FanMeshStatistics far_statistics;
  TriangleList far_triangles;
  if (!far.empty()) {
    far_triangles = meshApart (far, far_smoothed, far_statistics);
    statistics_.far_points = far.size();
  }

  // With smoothing, the steps below see the smoothed cloud as input_; the user's cloud
  // is restored on the way out, whatever happens.
  struct InputRestorer {
    typename PointCloudIn::ConstPtr& input;
    const typename PointCloudIn::ConstPtr original;
    ~InputRestorer() { input = original; }
  } restorer{input_, input_};
  // The copies of a point (the same position in the user's cloud as a point of a
  // smaller index) take no part below: the walk leaves them out, and the smoothing and
  // the search are given the walk's points, so that no search returns a copy and no
  // query widens over copies.
  // A cloud far from unit scale (1e-30, 1e30) is meshed as its copy at a power of two
  // of it, exactly scaled: the triangles are those at unit scale.
  const float scale = fan_mesh::meshingScale (
      fan_mesh::spanOf (fan_mesh::PointPositions (*input_), valid));
  if (scale != 1.0f)
    input_ = scaledCopy (*input_, scale);
  // The user's sensor, where the points are meshed.
  const Eigen::Vector3f sensor =
      restorer.original->sensor_origin_.template head<3>() * scale;
  Indices walk;
  if (smoothing_) {
    const Indices distinct = spatialWalkOrder (valid, statistics_.copies);
    const typename PointCloudIn::Ptr smoothed = smoothPoints (distinct);
    input_ = smoothed;
    const typename PointCloudIn::Ptr user =
        scale != 1.0f ? scaledCopy (*smoothed, 1.0f / scale) : smoothed;
    // The far points' own smoothing, or their positions (which the bulk's scale may
    // not hold).
    for (const index_t i : far) {
      const PointInT& p = far_smoothed ? (*far_smoothed)[i] : (*restorer.original)[i];
      (*user)[i].x = p.x;
      (*user)[i].y = p.y;
      (*user)[i].z = p.z;
    }
    output_cloud = smoothed_ = user;
    walk = fan_mesh::mortonOrder (fan_mesh::PointPositions (*input_), distinct);
  }

  // Without one set by the user, a local uniform grid serves (tree_ is the user's
  // parameter and is not replaced).
  // An organized cloud (a range image: width x height points) needs none: its fans
  // come from its image grid.
  const bool image_grid = usesImageGrid (*input_);
  SearchPtr search = tree_;
  if (!search && !image_grid)
    search.reset (new pcl::search::UniformGrid<PointInT> (false));
  // The walk's order then the search's build, and the output cloud (the smoothed one
  // with smoothing), are independent steps: with threads, two take them in turn (the
  // first free thread the next one), and the first out of steps makes room for the
  // output (prepareRoom) until the last step is done. A manifold mesh of a cloud makes
  // none: its build, the run's peak, would hold that room all along.
  constexpr int steps = 2;
  const auto runStep = [&] (int step) {
    if (step == 0) {
      if (!smoothing_)
        walk = spatialWalkOrder (valid, statistics_.copies);
      if (search)
        search->setInputCloud (input_, pcl::make_shared<const Indices> (walk));
    }
    else
      convertCloud();
  };
  const bool prepares_room = output_mode_ == OutputMode::fans || image_grid;
  if (fan_mesh::threadCount (threads_) > 1) {
    std::atomic<int> next{0}, done{0};
    std::atomic<bool> preparing{false};
#pragma omp parallel num_threads(2)
    {
      for (int step = next++; step < steps; step = next++) {
        runStep (step);
        ++done;
      }
      // Room for up to a triangle a point, within room for 3.5 a point (scans give 3.2
      // to 3.3; more only moves the prepared room).
      if (prepares_room && !preparing.exchange (true))
        fan_mesh::prepareRoom (triangles, valid.size(), valid.size() * 7 / 2, [&] {
          return (done.load() < steps);
        });
    }
  }
  else
    for (int step = 0; step < steps; ++step)
      runStep (step);
  const fan_mesh::PointPositions positions (*input_);
  std::unique_ptr<const fan_mesh::ImagePixels> image;
  std::unique_ptr<const fan_mesh::NeighborSearch> neighbors;
  if (image_grid)
    image.reset (new fan_mesh::ImagePixels (
        positions,
        input_->width,
        input_->height,
        walk,
        sensor,
        max_view_angle_ > 0.0f ? static_cast<float> (M_PI / 2.0) - max_view_angle_
                               : 0.0f));
  else {
    neighbors.reset (new fan_mesh::CloudSearch<PointInT> (*search, *input_));
    // Near copies leave the walk, and the search is built again without them.
    statistics_.near_copies = fan_mesh::removeNearCopies (
        positions, *neighbors, near_copy_ratio_, k_, threads_, walk);
    if (statistics_.near_copies > 0)
      search->setInputCloud (input_, pcl::make_shared<const Indices> (walk));
  }
  // A range image's own rules (ImagePixels::spans) stand for the screen's.
  const fan_mesh::ScreenParameters screening =
      image ? fan_mesh::ScreenParameters()
            : screenParameters (*restorer.original, sensor);
  const bool screens =
      screening.max_edge_ratio > 0.0f || screening.max_view_angle > 0.0f;
  // The fans: of a range image its grid's, else the walk's over the centres.
  fan_mesh::FanWalkParameters walk_parameters = walkParameters (walk.size());
  const auto makeFans = [&] (TriangleList& fans, TriangleList* duplicates) {
    if (image)
      fan_mesh::imageGridFans (*image, threads_, fans, statistics_);
    else {
      walk_parameters.duplicates = duplicates;
      fan_mesh::walkFans (
          walk_parameters, positions, *neighbors, walk, fans, statistics_);
    }
  };
  if (output_mode_ == OutputMode::fans && !screens && !image)
    fan_mesh::walkFans (
        walk_parameters, positions, *neighbors, walk, triangles, statistics_);
  else if (output_mode_ == OutputMode::fans) {
    std::vector<TriangleList> fans (1);
    makeFans (fans[0], nullptr);
    screenTriangles (screening, positions, fans[0]);
    fan_mesh::concatenate (fans, triangles, fan_mesh::threadCount (threads_));
  }
  else if (image) {
    // A range image's fans are nearly a mesh already (fan_mesh::imageGridMesh).
    std::vector<TriangleList> mesh (1);
    makeFans (mesh[0], nullptr);
    fan_mesh::imageGridMesh (*image, sensor, mesh[0], statistics_);
    fan_mesh::concatenate (mesh, triangles, fan_mesh::threadCount (threads_));
  }
  else {
    TriangleList candidates, duplicates;
    makeFans (candidates, &duplicates);
    // The mesh's parts are runs of the walk, within its batches. The walk and our own
    // search are done with: their memory goes to the mesh (a search set by the user
    // stays as it is).
    const std::size_t batch_points = walk_parameters.points_per_batch;
    const std::size_t part_points =
        std::min (batch_points, fan_mesh::manifold_part_points);
    const std::size_t parts_per_batch = (batch_points + part_points - 1) / part_points;
    std::vector<std::uint32_t> part_of (input_->size(), ~0u);
    for (std::size_t w = 0; w < walk.size(); ++w)
      part_of[walk[w]] = static_cast<std::uint32_t> (
          w / batch_points * parts_per_batch + w % batch_points / part_points);
    search.reset();
    neighbors.reset();
    Indices().swap (walk);
    fan_mesh::ManifoldParameters manifold;
    manifold.part_of = &part_of;
    manifold.max_hole_edges = max_hole_edges_;
    manifold.viewpoint = sensor;
    manifold.threads = threads_;
    manifold.screening = &screening; // screened there, by the manifold's own index
    manifold.fixed = fixed_.get();
    std::vector<TriangleList> mesh (1);
    fan_mesh::buildManifoldMesh (
        manifold, positions, candidates, std::move (duplicates), mesh[0], statistics_);
    TriangleList().swap (candidates);
    fan_mesh::concatenate (mesh, triangles, fan_mesh::threadCount (threads_));
  }
  if (!far.empty()) {
    const std::size_t at = triangles.size();
    triangles.resize (at + far_triangles.size());
    for (std::size_t t = 0; t < far_triangles.size(); ++t)
      fan_mesh::store (triangles[at + t], far_triangles[t]);
    statistics_.addMeshedApart (far_statistics);
  }
  statistics_.triangles = triangles.size();
  output.meshed = true;
}

template <typename PointInT>
bool
pcl::FanMeshReconstruction<PointInT>::usesImageGrid (const PointCloudIn& cloud) const
{
  return (use_image_grid_ && !tree_ && cloud.isOrganized() &&
          static_cast<std::size_t> (cloud.width) * cloud.height == cloud.size());
}

template <typename PointInT>
pcl::fan_mesh::TriangleList
pcl::FanMeshReconstruction<PointInT>::meshApart (
    const Indices& far,
    typename PointCloudIn::ConstPtr& smoothed,
    FanMeshStatistics& statistics) const
{
  TriangleList triangles;
  if (far.size() < 3) // no triangle
    return (triangles);
  FanMeshReconstruction apart (*this);
  apart.setProgressCallback ({});
  apart.setIndices (pcl::make_shared<Indices> (far));
  apart.reconstruct (triangles);
  statistics = apart.getStatistics();
  smoothed = apart.getSmoothedCloud();
  return (triangles);
}

template <typename PointInT>
typename pcl::PointCloud<PointInT>::Ptr
pcl::FanMeshReconstruction<PointInT>::smoothPoints (const Indices& valid) const
{
  Smoothing smoothing (*smoothing_); // the caller's object keeps its own input
  smoothing.setInputCloud (input_);
  smoothing.setIndices (pcl::make_shared<Indices> (valid));
  typename PointCloudIn::Ptr smoothed (new PointCloudIn);
  smoothing.process (*smoothed);
  return (smoothed);
}

template <typename PointInT>
typename pcl::PointCloud<PointInT>::Ptr
pcl::FanMeshReconstruction<PointInT>::scaledCopy (const PointCloudIn& cloud,
                                                  float scale) const
{
  typename PointCloudIn::Ptr scaled (new PointCloudIn (cloud));
  for (PointInT& p : *scaled) {
    p.getArray3fMap() *= scale;
    // Its own viewpoint (pcl::PointWithViewpoint), which smoothing along the rays uses.
    if constexpr (fan_mesh::has_viewpoint<PointInT>) {
      p.vp_x *= scale;
      p.vp_y *= scale;
      p.vp_z *= scale;
    }
  }
  scaled->sensor_origin_.template head<3>() *= scale;
  return (scaled);
}

template <typename PointInT>
bool
pcl::FanMeshReconstruction<PointInT>::checkParameters() const
{
  const std::string prefix = "[pcl::" + getClassName() + "::performReconstruction] ";
  // The angles are kept as float: pi and pi / 2 as given to the setters are
  // float-rounded up, and so are the highest angles of the ranges here.
  const fan_mesh::ParameterRange angles{
      fan_mesh::angle_range.lowest, static_cast<float> (fan_mesh::angle_range.highest)};
  const fan_mesh::ParameterRange elevations{
      fan_mesh::max_elevation_range.lowest,
      static_cast<float> (fan_mesh::max_elevation_range.highest)};
  const fan_mesh::ParameterRange limits = fan_mesh::insertionLimitRange (k_);
  const fan_mesh::ParameterRange view_angles{
      fan_mesh::max_view_angle_range.lowest,
      static_cast<float> (fan_mesh::max_view_angle_range.highest)};
  const fan_mesh::ParameterRange& closures = fan_mesh::umbrella_closure_range;
  const fan_mesh::ParameterRange& uses = fan_mesh::center_use_limit_range;
  const double min_angle = parameters_.min_angle, max_angle = parameters_.max_angle;
  if (!fan_mesh::checkK (prefix, k_, fan_mesh::k_range))
    return (false);
  if (!(angles.contains (min_angle) && angles.contains (max_angle) &&
        min_angle < max_angle))
    PCL_ERROR ("%sangle bounds [%g, %g] rad are unusable: need %g <= minimum < maximum "
               "<= pi.\n",
               prefix.c_str(),
               min_angle,
               max_angle,
               angles.lowest);
  else if (!limits.contains (insertion_limit_))
    PCL_ERROR ("%sinsertion limit %d is out of range: use K (%d) to %g.\n",
               prefix.c_str(),
               insertion_limit_,
               k_,
               limits.highest);
  else if (!elevations.contains (parameters_.max_elevation))
    PCL_ERROR (
        "%smaximum insertion elevation %g rad is out of range: use %g to pi/2.\n",
        prefix.c_str(),
        static_cast<double> (parameters_.max_elevation),
        elevations.lowest);
  else if (!closures.contains (umbrella_closure_))
    PCL_ERROR ("%sumbrella closure %g is out of range: use %g to %g turns.\n",
               prefix.c_str(),
               static_cast<double> (umbrella_closure_),
               closures.lowest,
               closures.highest);
  else if (!fan_mesh::max_hole_size_range.contains (max_hole_edges_))
    PCL_ERROR ("%smaximum hole size %d is out of range: use %g to %g edges.\n",
               prefix.c_str(),
               max_hole_edges_,
               fan_mesh::max_hole_size_range.lowest,
               fan_mesh::max_hole_size_range.highest);
  else if (!(near_copy_ratio_ == 0.0f ||
             fan_mesh::near_copy_ratio_range.contains (near_copy_ratio_)))
    PCL_ERROR (
        "%snear-copy ratio %g is out of range: use 0 (none), or over %g to %g.\n",
        prefix.c_str(),
        static_cast<double> (near_copy_ratio_),
        fan_mesh::near_copy_ratio_range.lowest,
        fan_mesh::near_copy_ratio_range.highest);
  else if (!(max_edge_ratio_ == 0.0f ||
             fan_mesh::max_edge_ratio_range.contains (max_edge_ratio_)))
    PCL_ERROR ("%smaximum edge ratio %g is out of range: use 0 (none) or %g to %g.\n",
               prefix.c_str(),
               static_cast<double> (max_edge_ratio_),
               fan_mesh::max_edge_ratio_range.lowest,
               fan_mesh::max_edge_ratio_range.highest);
  else if (!view_angles.contains (max_view_angle_))
    PCL_ERROR ("%smaximum view angle %g rad is out of range: use 0 (none) to pi/2.\n",
               prefix.c_str(),
               static_cast<double> (max_view_angle_));
  else if (!uses.contains (center_use_limit_))
    PCL_ERROR ("%scenter use limit %d is out of range: use %g (K-2) to %g.\n",
               prefix.c_str(),
               center_use_limit_,
               uses.lowest,
               uses.highest);
  else
    return (checkFixedTriangles (prefix));
  return (false);
}

template <typename PointInT>
bool
pcl::FanMeshReconstruction<PointInT>::checkFixedTriangles (
    const std::string& prefix) const
{
  if (!fixed_)
    return (true);
  const std::size_t n = fixed_->triangles.size();
  if ((!fixed_->components.empty() && fixed_->components.size() != n) ||
      (!fixed_->reversed.empty() && fixed_->reversed.size() != n)) {
    PCL_ERROR ("%s%zu fixed triangles come with %zu components and %zu reversals "
               "(need as many, or none).\n",
               prefix.c_str(),
               n,
               fixed_->components.size(),
               fixed_->reversed.size());
    return (false);
  }
  for (std::size_t t = 0; t < n; ++t) {
    const auto& v = fixed_->triangles[t];
    bool usable = v[0] != v[1] && v[1] != v[2] && v[0] != v[2];
    for (const index_t i : v)
      usable = usable && i >= 0 && static_cast<std::size_t> (i) < input_->size() &&
               pcl::isXYZFinite ((*input_)[i]);
    if (!usable) {
      PCL_ERROR ("%sfixed triangle %zu (%d, %d, %d) is unusable: need three distinct "
                 "finite points of the cloud of %zu.\n",
                 prefix.c_str(),
                 t,
                 v[0],
                 v[1],
                 v[2],
                 static_cast<std::size_t> (input_->size()));
      return (false);
    }
  }
  // Two over one vertex set would put one triangle in the mesh twice.
  TriangleSelectionRecord record;
  record.reserve (input_->size(), n);
  for (std::size_t t = 0; t < n; ++t) {
    const auto& v = fixed_->triangles[t];
    if (!record.insert (v[0], v[1], v[2])) {
      PCL_ERROR ("%sfixed triangle %zu (%d, %d, %d) repeats the vertices of an earlier "
                 "one.\n",
                 prefix.c_str(),
                 t,
                 v[0],
                 v[1],
                 v[2]);
      return (false);
    }
  }
  return (true);
}

template <typename PointInT>
bool
pcl::FanMeshReconstruction<PointInT>::collectValidPoints (Indices& valid) const
{
  const std::string name = getClassName();
  valid.clear();
  fan_mesh::reserveOnHugePages (valid, indices_->size());
  std::size_t out_of_range = 0;
  for (const index_t index : *indices_) {
    if (index < 0 || static_cast<std::size_t> (index) >= input_->size())
      ++out_of_range;
    else if (pcl::isXYZFinite ((*input_)[index]))
      valid.push_back (index);
  }
  if (out_of_range > 0) {
    PCL_ERROR ("[pcl::%s::performReconstruction] %zu of %zu indices lie outside the "
               "cloud of %zu points.\n",
               name.c_str(),
               out_of_range,
               indices_->size(),
               static_cast<std::size_t> (input_->size()));
    return (false);
  }
  if (valid.empty()) {
    PCL_ERROR ("[pcl::%s::performReconstruction] no finite point to mesh (%zu points "
               "given).\n",
               name.c_str(),
               indices_->size());
    return (false);
  }
  const double span = fan_mesh::spanOf (fan_mesh::PointPositions (*input_), valid);
  if (!(span <= static_cast<double> (std::numeric_limits<float>::max()))) {
    PCL_ERROR ("[pcl::%s::performReconstruction] the points span more than float's "
               "range (over %g).\n",
               name.c_str(),
               static_cast<double> (std::numeric_limits<float>::max()));
    return (false);
  }
  return (true);
}

template <typename PointInT>
pcl::Indices
pcl::FanMeshReconstruction<PointInT>::spatialWalkOrder (const Indices& valid,
                                                        std::size_t& copies) const
{
  return (fan_mesh::mortonOrder (fan_mesh::PointPositions (*input_), valid, &copies));
}

template <typename PointInT>
pcl::fan_mesh::FanWalkParameters
pcl::FanMeshReconstruction<PointInT>::walkParameters (std::size_t points) const
{
  fan_mesh::FanWalkParameters walk;
  walk.fan = parameters_;
  walk.k = k_;
  walk.insertion_limit = insertion_limit_;
  walk.center_use_limit = center_use_limit_;
  walk.center_rule = center_rule_;
  walk.umbrella_closure = umbrella_closure_;
  walk.use_tsr = use_tsr_;
  walk.skip_overlaps = skip_overlaps_;
  walk.threads = threads_;
  walk.points_per_batch = points_per_batch_ == automatic_batches
                              ? pointsPerBatchFor (points)
                          : points_per_batch_ > 0 ? points_per_batch_
                                                  : std::max<std::size_t> (points, 1);
  walk.progress = progress_;
  return (walk);
}

template <typename PointInT>
pcl::fan_mesh::ScreenParameters
pcl::FanMeshReconstruction<PointInT>::screenParameters (
    const PointCloudIn& cloud, const Eigen::Vector3f& sensor_origin) const
{
  fan_mesh::ScreenParameters screening;
  screening.max_edge_ratio = max_edge_ratio_;
  screening.max_view_angle = max_view_angle_;
  screening.has_sensor = fan_mesh::hasSensor (cloud);
  screening.sensor_origin = sensor_origin;
  screening.threads = threads_;
  return (screening);
}

template <typename PointInT>
void
pcl::FanMeshReconstruction<PointInT>::screenTriangles (
    const fan_mesh::ScreenParameters& screening,
    const fan_mesh::PointPositions& positions,
    TriangleList& triangles)
{
  fan_mesh::TriangleScreen screen (screening, positions, triangles);
  const std::array<std::size_t, 2> refused = screen.removeRefused (triangles);
  statistics_.spikes_removed += refused[0];
  statistics_.veils_removed += refused[1];
}

template <typename PointInT>
void
pcl::FanMeshReconstruction<PointInT>::setNumberOfThreads (unsigned int threads)
{
  threads_ = fan_mesh::acceptThreads (threads, getClassName());
}

#define PCL_INSTANTIATE_FanMeshReconstruction(T)                                       \
  template class PCL_FAN_MESH_EXPORTS pcl::FanMeshReconstruction<T>;

#endif // PCL_SURFACE_IMPL_FAN_MESH_HPP_
