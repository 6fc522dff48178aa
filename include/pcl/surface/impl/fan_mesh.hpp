/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#ifndef PCL_SURFACE_IMPL_FAN_MESH_HPP_
#define PCL_SURFACE_IMPL_FAN_MESH_HPP_

#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/fan_mesh_parameters.h>
#include <pcl/surface/fan_mesh/morton_order.h>
#include <pcl/surface/fan_mesh/thread_count.h>
#include <pcl/surface/triangle_selection_record.h>
#include <pcl/common/point_tests.h>
#include <pcl/conversions.h>
#include <pcl/search/uniform_grid.h>
#include <pcl/console/print.h>


#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

template <typename PointInT> bool
pcl::FanMeshReconstruction<PointInT>::hasInput () const
{
  if (input_)
    return (true);
  PCL_ERROR ("[pcl::%s::reconstruct] no input cloud set.\n", getClassName ().c_str ());
  return (false);
}

template <typename PointInT> void
pcl::FanMeshReconstruction<PointInT>::reconstruct (pcl::PolygonMesh& output)
{
  if (!hasInput ())
  {
    output = pcl::PolygonMesh ();
    return;
  }
  // MeshConstruction::reconstruct's steps, except that performReconstruction converts the cloud
  // (alongside the search's build).
  output.header = input_->header;
  if (!this->initCompute ())
  {
    output.cloud.width = output.cloud.height = 1;
    output.cloud.data.clear ();
    output.polygons.clear ();
    return;
  }
  performReconstruction (output);
  this->deinitCompute ();
}

template <typename PointInT> void
pcl::FanMeshReconstruction<PointInT>::reconstruct (TriangleList& triangles)
{
  triangles.clear ();
  if (!hasInput () || !this->initCompute ())
    return;
  meshCloud (triangles, nullptr);
  this->deinitCompute ();
}

template <typename PointInT> void
pcl::FanMeshReconstruction<PointInT>::performReconstruction (pcl::PolygonMesh& output)
{
  meshCloud (output.polygons, &output.cloud);
}

template <typename PointInT> void
pcl::FanMeshReconstruction<PointInT>::performReconstruction (std::vector<pcl::Vertices>& polygons)
{
  meshCloud (polygons, nullptr);
}

template <typename PointInT> template <typename TriangleOutput> void
pcl::FanMeshReconstruction<PointInT>::meshCloud (TriangleOutput& triangles, pcl::PCLPointCloud2* cloud)
{
  triangles.clear ();
  statistics_ = FanMeshStatistics ();
  smoothed_.reset ();
  const auto convertCloud = [&] {
    if (!cloud)
      return;
    cloud->data.clear ();  // room mapped at once (toPCLPointCloud2 resizes, keeping the capacity)
    fan_mesh::reserveOnHugePages (cloud->data, input_->size () * sizeof (PointInT));
    pcl::toPCLPointCloud2 (*input_, *cloud);
  };
  Indices valid;
  if (!checkParameters () || !collectValidPoints (valid))
  {
    convertCloud ();
    return;
  }
  statistics_.points = valid.size ();

  // With smoothing, the steps below see the smoothed cloud as input_; the user's cloud is restored
  // on the way out, whatever happens.
  struct InputRestorer
  {
    typename PointCloudIn::ConstPtr& input;
    const typename PointCloudIn::ConstPtr original;
    ~InputRestorer () { input = original; }
  } restorer {input_, input_};
  if (smoothing_)
    input_ = smoothed_ = smoothPoints (valid);

  // The user's search is given the points taking part; without one, a local uniform grid serves
  // (tree_ is the user's parameter and is not replaced).
  SearchPtr search = tree_;
  if (!search)
    search.reset (new pcl::search::UniformGrid<PointInT> (false));
  // The search's build, the walk's order and the output cloud (the smoothed one with smoothing) are
  // independent steps: with threads, two take them in turn (the first free thread the next one), and
  // the first out of steps makes room for the output (prepareRoom) until the last step is done.
  Indices walk;
  constexpr int steps = 3;
  const auto runStep = [&] (int step)
  {
    if (step == 0)
      search->setInputCloud (input_, pcl::make_shared<const Indices> (valid));
    else if (step == 1)
      walk = spatialWalkOrder (valid);
    else
      convertCloud ();
  };
  if (fan_mesh::threadCount (threads_) > 1)
  {
    std::atomic<int> next {0}, done {0};
    std::atomic<bool> preparing {false};
#pragma omp parallel num_threads (2)
    {
      for (int step = next++; step < steps; step = next++)
      {
        runStep (step);
        ++done;
      }
      // Room for up to a triangle a point, within room for 3.5 a point (scans give 3.2 to 3.3; more
      // only moves the prepared room).
      if (!preparing.exchange (true))
        fan_mesh::prepareRoom (triangles, valid.size (), valid.size () * 7 / 2, [&] { return (done.load () < steps); });
    }
  }
  else
    for (int step = 0; step < steps; ++step)
      runStep (step);
  buildFans (*search, walk, triangles);
  statistics_.triangles = triangles.size ();
}

template <typename PointInT> typename pcl::PointCloud<PointInT>::ConstPtr
pcl::FanMeshReconstruction<PointInT>::smoothPoints (const Indices& valid) const
{
  Smoothing smoothing (*smoothing_);  // the caller's object keeps its own input
  smoothing.setInputCloud (input_);
  smoothing.setIndices (pcl::make_shared<Indices> (valid));
  typename PointCloudIn::Ptr smoothed (new PointCloudIn);
  smoothing.process (*smoothed);
  return (smoothed);
}

template <typename PointInT> bool
pcl::FanMeshReconstruction<PointInT>::checkParameters () const
{
  const std::string prefix = "[pcl::" + getClassName () + "::performReconstruction] ";
  // The angles are kept as float: pi and pi / 2 as given to the setters are float-rounded up, and so
  // are the highest angles of the ranges here.
  const fan_mesh::ParameterRange angles {fan_mesh::angle_range.lowest, static_cast<float> (fan_mesh::angle_range.highest)};
  const fan_mesh::ParameterRange elevations {fan_mesh::max_elevation_range.lowest,
                                             static_cast<float> (fan_mesh::max_elevation_range.highest)};
  const fan_mesh::ParameterRange& ks = fan_mesh::k_range;
  const fan_mesh::ParameterRange limits = fan_mesh::insertionLimitRange (k_);
  const fan_mesh::ParameterRange& closures = fan_mesh::umbrella_closure_range;
  const fan_mesh::ParameterRange& uses = fan_mesh::center_use_limit_range;
  const double min_angle = parameters_.min_angle, max_angle = parameters_.max_angle;
  if (!ks.contains (k_))
    PCL_ERROR ("%sK = %d is out of range: use %g to %g.\n", prefix.c_str (), k_, ks.lowest, ks.highest);
  else if (!(angles.contains (min_angle) && angles.contains (max_angle) && min_angle < max_angle))
    PCL_ERROR ("%sangle bounds [%g, %g] rad are unusable: need %g <= minimum < maximum <= pi.\n",
               prefix.c_str (), min_angle, max_angle, angles.lowest);
  else if (!limits.contains (insertion_limit_))
    PCL_ERROR ("%sinsertion limit %d is out of range: use K (%d) to %g.\n", prefix.c_str (), insertion_limit_, k_, limits.highest);
  else if (!elevations.contains (parameters_.max_elevation))
    PCL_ERROR ("%smaximum insertion elevation %g rad is out of range: use %g to pi/2.\n",
               prefix.c_str (), static_cast<double> (parameters_.max_elevation), elevations.lowest);
  else if (!closures.contains (umbrella_closure_))
    PCL_ERROR ("%sumbrella closure %g is out of range: use %g to %g turns.\n", prefix.c_str (),
               static_cast<double> (umbrella_closure_), closures.lowest, closures.highest);
  else if (!uses.contains (center_use_limit_))
    PCL_ERROR ("%scenter use limit %d is out of range: use %g (K-2) to %g.\n", prefix.c_str (), center_use_limit_, uses.lowest,
               uses.highest);
  else
    return (true);
  return (false);
}

template <typename PointInT> bool
pcl::FanMeshReconstruction<PointInT>::collectValidPoints (Indices& valid) const
{
  const std::string name = getClassName ();
  valid.clear ();
  fan_mesh::reserveOnHugePages (valid, indices_->size ());
  std::size_t out_of_range = 0;
  for (const index_t index : *indices_)
  {
    if (index < 0 || static_cast<std::size_t> (index) >= input_->size ())
      ++out_of_range;
    else if (pcl::isXYZFinite ((*input_)[index]))
      valid.push_back (index);
  }
  if (out_of_range > 0)
  {
    PCL_ERROR ("[pcl::%s::performReconstruction] %zu of %zu indices lie outside the cloud of %zu points.\n",
               name.c_str (), out_of_range, indices_->size (), static_cast<std::size_t> (input_->size ()));
    return (false);
  }
  if (valid.empty ())
  {
    PCL_ERROR ("[pcl::%s::performReconstruction] no finite point to mesh (%zu points given).\n",
               name.c_str (), indices_->size ());
    return (false);
  }
  return (true);
}

template <typename PointInT> pcl::Indices
pcl::FanMeshReconstruction<PointInT>::spatialWalkOrder (const Indices& valid) const
{
  return (fan_mesh::mortonOrder (*input_, valid));
}

template <typename PointInT> void
pcl::FanMeshReconstruction<PointInT>::setNumberOfThreads (unsigned int threads)
{
  threads_ = fan_mesh::acceptThreads (threads, getClassName ());
}

template <typename PointInT> template <typename TriangleOutput> void
pcl::FanMeshReconstruction<PointInT>::buildFans (const pcl::search::Search<PointInT>& search,
                                                 const Indices& walk, TriangleOutput& triangles)
{
  const std::size_t tile_points = points_per_tile_ == automatic_tiles ? pointsPerTileFor (walk.size ())
                                 : points_per_tile_ > 0 ? points_per_tile_ : std::max<std::size_t> (walk.size (), 1);
  const std::size_t tiles = (walk.size () + tile_points - 1) / tile_points;
  WalkPositions position_of (input_->size (), std::numeric_limits<std::uint32_t>::max ());
  for (std::size_t w = 0; w < walk.size (); ++w)
    position_of[walk[w]] = static_cast<std::uint32_t> (w);
  std::vector<TriangleList> tile_triangles (tiles);
  std::vector<FanMeshStatistics> tile_statistics (tiles);
  std::atomic<std::size_t> steps_done {0};
  FinishedTiles finished;
  const std::size_t passes = center_rule_ == CenterRule::closed_umbrella ? 2 : 1;
  // A tile's result depends on the tile alone, so any thread may mesh it: the output does not
  // depend on the thread count. Each thread keeps its own state; tiles write only their own slots.
  const auto meshTiles = [&] (bool reports_progress, bool shared)
  {
    TileState state (std::min (walk.size (), tile_points), parameters_);
    state.position_of = &position_of;
    state.steps_done = &steps_done;
    state.total_steps = passes * walk.size ();
    state.reports_progress = reports_progress;
    state.selection.reserve (input_->size (), std::min (walk.size (), tile_points) * 4);
    const auto meshOne = [&] (long long t)
    {
      // Counted and stored in the thread's own objects, moved to the tile's slots when it is done:
      // neighbouring slots share cache lines, and threads mesh neighbouring tiles at the same time.
      FanMeshStatistics statistics;
      TriangleList tile;
      state.workspace.statistics = &statistics;
      const std::size_t begin = static_cast<std::size_t> (t) * tile_points;
      const std::size_t end = std::min (begin + tile_points, walk.size ());
      meshTile (search, walk, begin, end, state, tile);
      tile_statistics[t] = statistics;
      tile_triangles[t].swap (tile);
      finished.add (end - begin, tile_triangles[t].size ());
    };
    if (!shared)
    {
      for (long long t = 0; t < static_cast<long long> (tiles); ++t)
        meshOne (t);
      return;
    }
#pragma omp for schedule (dynamic, 1) nowait
    for (long long t = 0; t < static_cast<long long> (tiles); ++t)
      meshOne (t);
    // The first thread out of tiles, while the others still mesh, makes room for the output.
    if (!finished.preparing.exchange (true))
    {
      const std::size_t expected = finished.expectedTriangles (walk.size ());
      fan_mesh::prepareRoom (triangles, expected, expected + expected / 16,
                             [&] { return (finished.tiles.load () < tiles); });
    }
  };
  // One thread runs outside any OpenMP region: a search that opens regions of its own per query
  // (FLANN does) would pay for nested ones at every query.
  const int team = std::min<int> (fan_mesh::threadCount (threads_), static_cast<int> (std::max<std::size_t> (tiles, 1)));
  if (team <= 1)
    meshTiles (true, false);
  else
  {
#pragma omp parallel num_threads (team)
    {
#ifdef _OPENMP
      meshTiles (omp_get_thread_num () == 0, true);
#endif
    }
  }
  mergeTiles (position_of, tile_points, tile_triangles, tile_statistics, triangles);
}

template <typename PointInT> void
pcl::FanMeshReconstruction<PointInT>::meshTile (const pcl::search::Search<PointInT>& search, const Indices& walk,
                                                std::size_t begin, std::size_t end, TileState& state,
                                                TriangleList& triangles)
{
  CenterRecord& record = state.record;
  state.begin = begin;
  state.size = end - begin;
  triangles.reserve ((end - begin) * 4);
  const std::size_t passes = center_rule_ == CenterRule::closed_umbrella ? 2 : 1;
  const std::size_t steps = passes * (end - begin);
  const std::size_t report_every = std::max<std::size_t> (state.total_steps / 100, 1);
  // closed_umbrella walks twice: the paper's rule first, then only where umbrellas are still open,
  // so that no fan is built at a point the first pass would still have closed.
  for (std::size_t step = 0; step < steps; ++step)
  {
    const std::size_t slot = step % (end - begin);
    const index_t center = walk[begin + slot];
    if (progress_ && (step + 1) % report_every == 0)
    {
      const std::size_t done = state.steps_done->fetch_add (report_every) + report_every;
      if (state.reports_progress)
        progress_ (std::min (1.0f, static_cast<float> (done) / static_cast<float> (state.total_steps)));
    }
    if (record.is_center[slot] || !isCenterCandidate (record, slot, step >= end - begin) ||
        !buildFan (search, center, state.workspace))
      continue;
    record.is_center[slot] = 1;
    ++state.workspace.statistics->centers;
    recordEdges (state);
    selectTriangles (center, state, triangles);
  }
  // Reset the record for the thread's next tile.
  std::fill_n (record.edges.begin (), end - begin, 0);
  std::fill_n (record.umbrella.begin (), end - begin, 0.0f);
  std::fill_n (record.near_sparse.begin (), end - begin, std::uint8_t (0));
  std::fill_n (record.is_center.begin (), end - begin, std::uint8_t (0));
  state.selection.clear ();
}

template <typename PointInT> template <typename TriangleOutput> void
pcl::FanMeshReconstruction<PointInT>::mergeTiles (const WalkPositions& position_of, std::size_t tile_points,
                                                  std::vector<TriangleList>& tiles,
                                                  const std::vector<FanMeshStatistics>& statistics,
                                                  TriangleOutput& triangles)
{
  for (const FanMeshStatistics& s : statistics)
    statistics_ += s;
  statistics_.tiles = tiles.size ();
  // Only a triangle with a vertex outside its tile can also come from another tile (every triangle
  // holds the centre of its fan): the threads find those seam triangles, then Triangle Selection
  // Records take them in tile order (markRepeatedTriangles); the first of a duplicate is kept.
  const int threads = fan_mesh::threadCount (threads_);
  std::vector<std::vector<std::uint32_t> > seam_of (tiles.size ());
#pragma omp parallel for schedule (dynamic, 1) num_threads (threads)
  for (long long t = 0; t < static_cast<long long> (tiles.size ()); ++t)
    for (std::size_t i = 0; i < tiles[t].size (); ++i)
    {
      const Triangle& v = tiles[t][i];
      const auto tile = static_cast<std::size_t> (t);
      if (position_of[v[0]] / tile_points != tile || position_of[v[1]] / tile_points != tile ||
          position_of[v[2]] / tile_points != tile)
        seam_of[t].push_back (static_cast<std::uint32_t> (i));
    }
  std::vector<std::size_t> removed (tiles.size (), 0);
  if (use_tsr_)
    removed = fan_mesh::markRepeatedTriangles (tiles, &seam_of, input_->size (), threads);
  for (const std::size_t r : removed)
    statistics_.seam_duplicates_removed += r;
  fan_mesh::concatenate (tiles, triangles, threads, &removed);
  if (progress_)
    progress_ (1.0f);
}

template <typename PointInT> bool
pcl::FanMeshReconstruction<PointInT>::isCenterCandidate (const CenterRecord& record, std::size_t slot,
                                                         bool umbrella_pass) const
{
  const int use_limit = center_use_limit_ > 0 ? center_use_limit_ : k_ - 2;
  if (record.edges[slot] < use_limit)
    return (true);
  // The umbrella pass: a point is spent only once the triangles around it close its umbrella (their
  // corner angles there sum to umbrella_closure_ turns: more than one, since overlapping triangles of
  // neighbouring fans count twice), and a point next to a sparse patch (in a fan that had to reach
  // far) stays a centre.
  return (umbrella_pass && (record.near_sparse[slot] || record.umbrella[slot] < static_cast<float> (2.0 * M_PI) * umbrella_closure_));
}

template <typename PointInT> void
pcl::FanMeshReconstruction<PointInT>::recordEdges (TileState& state) const
{
  const fan_mesh::TriangleFan& fan = state.workspace.fan;
  for (std::size_t i = 0; i < fan.size (); ++i)
  {
    const std::size_t slot = state.slotOf (fan.neighborIndex (i));
    if (slot == TileState::none)
      continue;  // never a centre of this tile
    state.record.edges[slot] += static_cast<std::int32_t> (fan.edgesAt (i));
    state.record.near_sparse[slot] |= state.workspace.searched_far;
  }
}

template <typename PointInT> void
pcl::FanMeshReconstruction<PointInT>::searchNeighbors (const pcl::search::Search<PointInT>& search,
                                                       index_t center, int count, FanWorkspace& workspace) const
{
  const PointInT& query = (*input_)[center];
  const Eigen::Vector3f origin = query.getVector3fMap ();
  std::vector<fan_mesh::Neighbor>& neighbors = workspace.neighbors;
  const auto same = [&] (index_t index, const Eigen::Vector3f& position) {
    return ((*input_)[index].getVector3fMap () == position);
  };
  // Wider while copies left out leave fewer than count, up to 8 times as many as asked for.
  for (int wanted = count + 1;;)
  {
    search.nearestKSearch (query, wanted, workspace.search_indices, workspace.search_sqr_distances);
    neighbors.clear ();
    workspace.has_earlier_twin = false;
    for (const index_t index : workspace.search_indices)
    {
      if (index == center)
        continue;
      if (same (index, origin))
      {
        workspace.has_earlier_twin = workspace.has_earlier_twin || index < center;
        continue;
      }
      const Eigen::Vector3f offset = (*input_)[index].getVector3fMap () - origin;
      neighbors.push_back ({index, offset, offset.squaredNorm ()});
    }
    // Distances are recomputed from the offsets and ties broken by index, so that every search
    // method that finds the same neighbours yields the same fan.
    std::sort (neighbors.begin (), neighbors.end (), [] (const fan_mesh::Neighbor& a, const fan_mesh::Neighbor& b)
               { return (a.sqr_distance < b.sqr_distance || (a.sqr_distance == b.sqr_distance && a.index < b.index)); });
    // Copies share a distance: each is dropped after the copy of a smaller index in its run of ties.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < neighbors.size (); ++i)
    {
      bool copy = false;
      for (std::size_t j = kept; j-- > 0 && neighbors[j].sqr_distance == neighbors[i].sqr_distance && !copy;)
        copy = same (neighbors[j].index, (*input_)[neighbors[i].index].getVector3fMap ());
      if (!copy)
        neighbors[kept++] = neighbors[i];
    }
    neighbors.resize (kept);
    const bool all_found = workspace.search_indices.size () < static_cast<std::size_t> (wanted);
    if (kept >= static_cast<std::size_t> (count) || all_found || wanted >= 8 * (count + 1))
      break;
    wanted = std::min (8 * (count + 1), wanted + (count - static_cast<int> (kept)));
  }
  if (neighbors.size () > static_cast<std::size_t> (count))
    neighbors.resize (count);
}

template <typename PointInT> bool
pcl::FanMeshReconstruction<PointInT>::buildFan (const pcl::search::Search<PointInT>& search, index_t center,
                                                FanWorkspace& workspace) const
{
  FanMeshStatistics& statistics = *workspace.statistics;
  fan_mesh::TriangleFan& fan = workspace.fan;
  const std::vector<fan_mesh::Neighbor>& neighbors = workspace.neighbors;
  searchNeighbors (search, center, std::min (k_ + first_search_margin_, insertion_limit_), workspace);
  // An exact copy of a point with a smaller index stands for this one: no second fan at one place.
  if (workspace.has_earlier_twin)
    return (false);
  if (!fan.organizeNeighbors (neighbors, static_cast<std::size_t> (k_)))
    return (false);
  const bool dropped = fan.remeshWithinFan ();
  std::size_t inserted = 0;
  workspace.searched_far = false;
  if (fan.hasWideGap ())
  {
    inserted += fan.adjustNeighbors (neighbors, static_cast<std::size_t> (k_));
    const std::size_t searched = neighbors.size ();
    if (fan.hasWideGap () && insertion_limit_ > k_ + first_search_margin_)
    {
      searchNeighbors (search, center, insertion_limit_, workspace);
      workspace.searched_far = true;
      ++statistics.fans_searched_far;
      inserted += fan.adjustNeighbors (neighbors, std::min (searched, neighbors.size ()));
    }
  }
  const bool sharp_edge_tried = parameters_.sharp_edge_rebuild && fan.hasWideGap ();
  const bool sharp_edge = sharp_edge_tried && fan.rebuildPlane ();
  if (sharp_edge)
    fan.remeshWithinFan ();
  const bool boundary = fan.markBoundary () > 0;
  statistics.fans_dropped += dropped;
  statistics.fans_inserted += inserted > 0;
  statistics.fans_sharp_edge_tried += sharp_edge_tried;
  statistics.fans_sharp_edge += sharp_edge;
  statistics.fans_boundary += boundary;
  return (true);
}

template <typename PointInT> void
pcl::FanMeshReconstruction<PointInT>::selectTriangles (index_t center, TileState& state,
                                                       TriangleList& triangles) const
{
  const fan_mesh::TriangleFan& fan = state.workspace.fan;
  FanMeshStatistics& statistics = *state.workspace.statistics;
  for (std::size_t i = 0; i < fan.size (); ++i)
  {
    if (!fan.emits (i))
      continue;
    ++statistics.triangles_before_tsr;
    const Triangle t = fan.triangle (center, i);
    auto outcome = TriangleSelectionRecord::Outcome::inserted;
    if (use_tsr_)
      outcome = state.selection.insert (t[0], t[1], t[2], *input_, skip_overlaps_);
    statistics.duplicates_removed += outcome == TriangleSelectionRecord::Outcome::duplicate;
    statistics.overlaps_skipped += outcome == TriangleSelectionRecord::Outcome::overlap;
    if (outcome != TriangleSelectionRecord::Outcome::inserted)
      continue;
    // Only a triangle new to the mesh adds to the umbrellas of its corners.
    const std::array<float, 3> corners = fan.cornerAngles (i);
    for (int c = 0; c < 3; ++c)
    {
      const std::size_t slot = state.slotOf (t[c]);
      if (slot != TileState::none)
        state.record.umbrella[slot] += corners[c];
    }
    triangles.push_back (t);
  }
}

#define PCL_INSTANTIATE_FanMeshReconstruction(T) template class PCL_FAN_MESH_EXPORTS pcl::FanMeshReconstruction<T>;

#endif  // PCL_SURFACE_IMPL_FAN_MESH_HPP_
