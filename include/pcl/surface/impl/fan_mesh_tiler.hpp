/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#ifndef PCL_SURFACE_IMPL_FAN_MESH_TILER_HPP_
#define PCL_SURFACE_IMPL_FAN_MESH_TILER_HPP_

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/fan_mesh/thread_count.h>
#include <pcl/search/uniform_grid.h>
#include <pcl/surface/fan_mesh/far_points.h>
#include <pcl/surface/fan_mesh/mesh_cloud.h>
#include <pcl/surface/fan_mesh_tiler.h>
#include <pcl/conversions.h>

#include <algorithm>
#include <unordered_map>

template <typename PointInT>
void
pcl::FanMeshTiler<PointInT>::setNumberOfThreads (unsigned int threads)
{
  threads_ = fan_mesh::acceptThreads (threads, getClassName());
}

template <typename PointInT>
void
pcl::FanMeshTiler<PointInT>::reconstruct (pcl::PolygonMesh& output)
{
  if (!input_ || !reconstruction_) {
    PCL_ERROR ("[pcl::%s::reconstruct] no %s set.\n",
               getClassName().c_str(),
               input_ ? "reconstruction" : "input cloud");
    output = pcl::PolygonMesh();
    statistics_ = Statistics();
    return;
  }
  MeshConstruction<PointInT>::reconstruct (output);
}

template <typename PointInT>
void
pcl::FanMeshTiler<PointInT>::performReconstruction (pcl::PolygonMesh& output)
{
  if (!reconstruction_->getSmoothing()) {
    performReconstruction (output.polygons);
    return;
  }
  PointCloudIn smoothed (*input_);
  runTiles (output.polygons, &smoothed);
  fan_mesh::toMeshCloud (smoothed, output.cloud);
}

template <typename PointInT>
void
pcl::FanMeshTiler<PointInT>::performReconstruction (
    std::vector<pcl::Vertices>& polygons)
{
  runTiles (polygons, nullptr);
}

template <typename PointInT>
void
pcl::FanMeshTiler<PointInT>::runTiles (std::vector<pcl::Vertices>& polygons,
                                       PointCloudIn* smoothed)
{
  polygons.clear();
  statistics_ = Statistics();
  if (!reconstruction_) {
    PCL_ERROR ("[pcl::%s::performReconstruction] no reconstruction set.\n",
               getClassName().c_str());
    return;
  }
  Indices valid;
  fan_mesh::TileGrid grid;
  Eigen::Vector3f lower, upper;
  if (!layTiles (valid, grid, lower, upper))
    return;
  statistics_.tile_size = grid.tileSize();
  statistics_.halo = grid.halo();
  const std::vector<Piece> pieces = cutPieces (valid, grid);
  valid = Indices();
  statistics_.pieces = pieces.size();
  for (const Piece& piece : pieces)
    statistics_.max_points_per_piece =
        std::max (statistics_.max_points_per_piece, piece.points.size());

  std::vector<TriangleList> kept (pieces.size());
  std::vector<PointCloudIn> piece_smoothed (smoothed ? pieces.size() : 0);
  // A search object set by the user is one object: the pieces cannot search it at once.
  const bool shared_search = static_cast<bool> (reconstruction_->getSearchMethod());
#pragma omp parallel for num_threads(                                                  \
    shared_search ? 1 : fan_mesh::threadCount(threads_)) schedule(dynamic, 1)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t> (pieces.size()); ++i)
    meshPiece (
        pieces[i], lower, upper, kept[i], smoothed ? &piece_smoothed[i] : nullptr);

  // Merge: concatenation in tile order; a triangle two pieces kept (a seam) stays once.
  const std::vector<std::size_t> removed = fan_mesh::markRepeatedTriangles (
      kept, nullptr, input_->size(), fan_mesh::threadCount (threads_));
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    statistics_.seam_duplicates_removed += removed[i];
    if (smoothed)
      for (std::size_t p = 0; p < pieces[i].points.size(); ++p)
        if (pieces[i].core[p]) {
          auto& out = (*smoothed)[pieces[i].points[p]];
          const auto& in = piece_smoothed[i][p];
          out.x = in.x;
          out.y = in.y;
          out.z = in.z;
        }
  }
  const int threads = fan_mesh::threadCount (threads_);
  if (reconstruction_->getOutputMode() == Reconstruction::OutputMode::fans)
    fan_mesh::concatenate (kept, polygons, threads, &removed);
  else {
    // The pieces' fans, merged, are the candidates of one manifold mesh: its seams are
    // no different from the rest of it.
    std::vector<TriangleList> merged (1), mesh (1);
    fan_mesh::concatenate (kept, merged[0], threads, &removed);
    fan_mesh::ManifoldParameters manifold;
    manifold.max_hole_edges = reconstruction_->getMaximumHoleSize();
    manifold.viewpoint = input_->sensor_origin_.template head<3>();
    manifold.threads = threads_;
    FanMeshStatistics figures;
    fan_mesh::buildManifoldMesh (
        manifold,
        fan_mesh::PointPositions (smoothed ? *smoothed : *input_),
        merged[0],
        TriangleList(),
        mesh[0],
        figures);
    fan_mesh::concatenate (mesh, polygons, threads);
  }
  statistics_.triangles = polygons.size();
}

template <typename PointInT>
bool
pcl::FanMeshTiler<PointInT>::layTiles (Indices& valid,
                                       fan_mesh::TileGrid& grid,
                                       Eigen::Vector3f& lower,
                                       Eigen::Vector3f& upper) const
{
  const std::string prefix = "[pcl::" + getClassName() + "::performReconstruction] ";
  if (!(tile_size_ >= 0.0) || !(halo_ >= 0.0) || !(halo_scale_ > 0.0) ||
      (tile_size_ == 0.0 && points_per_tile_ == 0)) {
    PCL_ERROR (
        "%sunusable layout: tile size %g, points per tile %zu, halo %g, halo scale %g "
        "(need a tile size >= 0, points per tile > 0 without one, halo >= 0, halo "
        "scale > 0).\n",
        prefix.c_str(),
        tile_size_,
        points_per_tile_,
        halo_,
        halo_scale_);
    return (false);
  }
  valid.reserve (indices_->size());
  lower = Eigen::Vector3f::Constant (std::numeric_limits<float>::max());
  upper = -lower;
  for (const index_t index : *indices_) {
    if (index < 0 || static_cast<std::size_t> (index) >= input_->size()) {
      PCL_ERROR ("%sindex %d lies outside the cloud of %zu points.\n",
                 prefix.c_str(),
                 index,
                 static_cast<std::size_t> (input_->size()));
      return (false);
    }
    if (!pcl::isXYZFinite ((*input_)[index]))
      continue;
    valid.push_back (index);
    lower = lower.cwiseMin ((*input_)[index].getVector3fMap());
    upper = upper.cwiseMax ((*input_)[index].getVector3fMap());
  }
  if (valid.empty()) {
    PCL_ERROR ("%sno finite point to mesh (%zu points given).\n",
               prefix.c_str(),
               indices_->size());
    return (false);
  }
  // The tiles cover the bulk of the cloud; far points (a stray return) fall in the
  // outer tiles, which reach to infinity, and are meshed apart there.
  const fan_mesh::PointPositions positions (*input_);
  const fan_mesh::FarPointRule far = fan_mesh::farPointRule (positions, valid);
  if (far.separates()) {
    lower = far.bulkLower();
    upper = far.bulkUpper();
  }
  double tile_size = tile_size_;
  if (tile_size == 0.0) {
    const std::size_t stride = std::max<std::size_t> (1, valid.size() / 50000);
    std::vector<Eigen::Vector3f> sample;
    for (std::size_t i = 0; i < valid.size(); i += stride)
      if (!far.isFar (positions[valid[i]]))
        sample.push_back (positions[valid[i]]);
    const double sampled_per_tile =
        static_cast<double> (points_per_tile_) * sample.size() / valid.size();
    tile_size = fan_mesh::TileGrid::tileSizeFor (sample, sampled_per_tile);
    if (tile_size == 0.0) // all points at one place: one tile
      tile_size = 1.0;
  }
  const double halo = halo_ > 0.0
                          ? halo_
                          : halo_scale_ * estimateNeighborDistance (
                                              input_, valid, reconstruction_->getK());
  if (!grid.setup (lower, upper, tile_size, halo)) {
    PCL_ERROR ("%scannot lay tiles of %g with a halo of %g over the cloud's bounds (at "
               "most %zu tiles).\n",
               prefix.c_str(),
               tile_size,
               halo,
               fan_mesh::TileGrid::maxTiles());
    return (false);
  }
  return (true);
}

template <typename PointInT>
std::vector<typename pcl::FanMeshTiler<PointInT>::Piece>
pcl::FanMeshTiler<PointInT>::cutPieces (const Indices& valid,
                                        const fan_mesh::TileGrid& grid) const
{
  // Only tiles with a core point make a piece; pieces in tile order.
  std::vector<std::uint32_t> occupied;
  occupied.reserve (valid.size());
  for (const index_t index : valid)
    occupied.push_back (grid.coreTile ((*input_)[index].getVector3fMap()));
  std::sort (occupied.begin(), occupied.end());
  occupied.erase (std::unique (occupied.begin(), occupied.end()), occupied.end());
  std::unordered_map<std::uint32_t, std::size_t> slot;
  for (std::size_t i = 0; i < occupied.size(); ++i)
    slot.emplace (occupied[i], i);
  std::vector<Piece> pieces (occupied.size());
  // valid is ascending, so every piece lists its points in cloud order.
  for (const index_t index : valid)
    grid.forEachPiece ((*input_)[index].getVector3fMap(),
                       [&] (std::uint32_t tile, bool core) {
                         const auto found = slot.find (tile);
                         if (found == slot.end())
                           return;
                         pieces[found->second].points.push_back (index);
                         pieces[found->second].core.push_back (core);
                       });
  return (pieces);
}

template <typename PointInT>
void
pcl::FanMeshTiler<PointInT>::meshPiece (const Piece& piece,
                                        const Eigen::Vector3f& lower,
                                        const Eigen::Vector3f& upper,
                                        TriangleList& triangles,
                                        PointCloudIn* smoothed) const
{
  PointCloudIn cloud;
  cloud.reserve (piece.points.size());
  for (const index_t index : piece.points)
    cloud.push_back ((*input_)[index]);
  meshPiece (*reconstruction_,
             cloud,
             piece.core,
             lower,
             upper,
             seam_rule_,
             triangles,
             smoothed);
  for (auto& triangle : triangles)
    for (index_t& i : triangle)
      i = piece.points[i];
}

template <typename PointInT>
void
pcl::FanMeshTiler<PointInT>::meshInFrame (
    const Reconstruction& reconstruction,
    const PointCloudIn& piece,
    const Eigen::Vector3f& lower,
    const Eigen::Vector3f& upper,
    typename Reconstruction::OutputMode mode,
    const std::shared_ptr<const fan_mesh::FixedTriangles>& fixed,
    TriangleList& triangles,
    PointCloudIn* smoothed)
{
  triangles.clear();
  const std::size_t size = piece.size();
  Reconstruction copy (reconstruction);
  copy.setProgressCallback ({});
  copy.setOutputMode (mode);
  copy.setFixedTriangles (fixed);
  // The pieces are meshed side by side already: a piece is not cut into more walk
  // batches than its size needs (automatic_batches would cut small pieces for the
  // threads).
  if (copy.getPointsPerBatch() == Reconstruction::automatic_batches)
    copy.setPointsPerBatch (Reconstruction::largest_batch);
  typename PointCloudIn::Ptr cloud (new PointCloudIn);
  fan_mesh::reserveOnHugePages (cloud->points, size + 2 * (copy.getK() + 1));
  *cloud += piece;
  for (const Eigen::Vector3f& anchor :
       fan_mesh::frameAnchors (lower, upper, copy.getK())) {
    PointInT point = piece.front();
    point.getVector3fMap() = anchor;
    cloud->push_back (point);
  }
  copy.setInputCloud (cloud);
  copy.setIndices (IndicesPtr());
  copy.reconstruct (triangles);
  if (smoothed) {
    // The smoothed positions, or the piece's own when the reconstruction stopped before
    // smoothing (it refused its parameters).
    const typename PointCloudIn::ConstPtr positions = copy.getSmoothedCloud();
    smoothed->resize (size);
    std::copy_n ((positions ? *positions : piece).begin(), size, smoothed->begin());
  }
  cloud.reset();
  triangles.erase (
      std::remove_if (triangles.begin(),
                      triangles.end(),
                      [size] (const typename Reconstruction::Triangle& v) {
                        return (std::any_of (v.begin(), v.end(), [size] (index_t i) {
                          return (static_cast<std::size_t> (i) >= size);
                        }));
                      }),
      triangles.end());
}

template <typename PointInT>
void
pcl::FanMeshTiler<PointInT>::meshPiece (const Reconstruction& reconstruction,
                                        const PointCloudIn& piece,
                                        const std::vector<std::uint8_t>& core,
                                        const Eigen::Vector3f& lower,
                                        const Eigen::Vector3f& upper,
                                        SeamRule rule,
                                        TriangleList& kept,
                                        PointCloudIn* smoothed)
{
  kept.clear();
  if (piece.empty() || core.size() != piece.size())
    return;
  // In fans mode: the merge's candidates.
  meshInFrame (reconstruction,
               piece,
               lower,
               upper,
               Reconstruction::OutputMode::fans,
               nullptr,
               kept,
               smoothed);
  kept.erase (std::remove_if (kept.begin(),
                              kept.end(),
                              [&] (const typename Reconstruction::Triangle& v) {
                                return (rule == SeamRule::core_center
                                            ? core[v[0]] == 0
                                            : std::none_of (
                                                  v.begin(), v.end(), [&] (index_t i) {
                                                    return (core[i] != 0);
                                                  }));
                              }),
              kept.end());
}

template <typename PointInT>
void
pcl::FanMeshTiler<PointInT>::meshPieceAround (
    const Reconstruction& reconstruction,
    const PointCloudIn& piece,
    const Eigen::Vector3f& lower,
    const Eigen::Vector3f& upper,
    const std::shared_ptr<const fan_mesh::FixedTriangles>& fixed,
    TriangleList& mesh)
{
  mesh.clear();
  if (!piece.empty())
    meshInFrame (reconstruction,
                 piece,
                 lower,
                 upper,
                 Reconstruction::OutputMode::manifold,
                 fixed,
                 mesh,
                 nullptr);
}

template <typename PointInT>
double
pcl::FanMeshTiler<PointInT>::estimateNeighborDistance (
    const typename PointCloudIn::ConstPtr& cloud,
    const Indices& indices,
    int k,
    std::size_t samples)
{
  Indices finite;
  if (!cloud)
    return (0.0);
  for (const index_t index : indices)
    if (index >= 0 && static_cast<std::size_t> (index) < cloud->size() &&
        pcl::isXYZFinite ((*cloud)[index]))
      finite.push_back (index);
  if (finite.size() < 2 || k < 1 || samples == 0)
    return (0.0);
  pcl::search::UniformGrid<PointInT> search (false);
  search.setInputCloud (cloud, pcl::make_shared<const Indices> (finite));
  const int count = std::min<int> (k + 1, static_cast<int> (finite.size()));
  const std::size_t stride = std::max<std::size_t> (1, finite.size() / samples);
  std::vector<float> distances;
  Indices found;
  std::vector<float> sqr_distances;
  for (std::size_t i = 0; i < finite.size(); i += stride)
    if (search.nearestKSearch ((*cloud)[finite[i]], count, found, sqr_distances) > 0)
      distances.push_back (sqr_distances.back());
  if (distances.empty())
    return (0.0);
  std::nth_element (
      distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  return (std::sqrt (static_cast<double> (distances[distances.size() / 2])));
}

#define PCL_INSTANTIATE_FanMeshTiler(T)                                                \
  template class PCL_FAN_MESH_EXPORTS pcl::FanMeshTiler<T>;

#endif // PCL_SURFACE_IMPL_FAN_MESH_TILER_HPP_
