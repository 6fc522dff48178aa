/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/surface/fan_mesh_exports.h>
#include <pcl/surface/fan_mesh/fan_mesh_statistics.h>
#include <pcl/surface/fan_mesh/huge_pages.h>
#include <pcl/surface/fan_mesh/triangle_lists.h>
#include <pcl/surface/fan_mesh/triangle_fan.h>
#include <pcl/surface/triangle_selection_record.h>
#include <pcl/surface/laplacian_smoothing.h>
#include <pcl/surface/reconstruction.h>
#include <pcl/PolygonMesh.h>
#include <pcl/Vertices.h>
#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <array>
#include <atomic>
#include <algorithm>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace pcl
{
  /** \brief Fan-Meshes surface reconstruction (Yan, Meng, Zha): a fast, local triangulation of dense
    * scanned point clouds by triangle fans around selected centre points.
    *
    * For each centre P0 (chosen by the paper's rule: a point stops being a centre once it has been a
    * neighbour in K-2 fans), its K nearest neighbours are ordered by angle around the best-fit plane
    * and joined into the fan of triangles (P0, Pi, Pi+1). Local remeshing drops a neighbour at a vertex
    * angle below the minimum angle and inserts a further neighbour into one above the maximum angle;
    * a gap that cannot be closed is a boundary and emits no triangle. The Triangle Selection Record
    * then removes duplicate (and, optionally, overlapping) triangles among the fans.
    *
    * Use it as pcl::GreedyProjectionTriangulation, without normals:
    * \code
    * pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
    * fan_mesh.setInputCloud (cloud);
    * fan_mesh.setK (8);
    * pcl::PolygonMesh mesh;
    * fan_mesh.reconstruct (mesh);
    * \endcode
    * Neighbours come from the search set with setSearchMethod (any pcl::search::Search, e.g.
    * pcl::search::KdTree for FLANN); without one, a pcl::search::UniformGrid is used: exact, and on
    * dense scans the fastest of those measured (README). Non-finite points, and indices outside the cloud, take no part.
    *
    * \author pcl_fan_mesh developers
    * \ingroup surface
    */
  template <typename PointInT>
  class FanMeshReconstruction : public MeshConstruction<PointInT>
  {
    public:
      using Ptr = shared_ptr<FanMeshReconstruction<PointInT> >;
      using ConstPtr = shared_ptr<const FanMeshReconstruction<PointInT> >;

      using MeshConstruction<PointInT>::reconstruct;
      using PointCloudIn = pcl::PointCloud<PointInT>;
      using SearchPtr = typename pcl::search::Search<PointInT>::Ptr;
      using Triangle = std::array<index_t, 3>;
      using TriangleList = fan_mesh::TriangleList;
      using WalkPositions = fan_mesh::LargeVector<std::uint32_t>;
      using Smoothing = LaplacianSmoothing<PointInT>;
      using SmoothingPtr = typename Smoothing::Ptr;

      FanMeshReconstruction () { check_tree_ = false; }  // the search is set up by performReconstruction

      /** \brief Mesh the input cloud; the output cloud is the input converted, its polygons the triangles.
        * Without an input cloud: an error and an empty mesh (the base class would dereference it).
        * Otherwise as MeshConstruction::reconstruct, with the cloud converted while the search is built. */
      void reconstruct (pcl::PolygonMesh& output) override;

      /** \brief Mesh the input cloud into plain index triples (cloud indices), in the order of the
        * polygons reconstruct (pcl::PolygonMesh&) gives, without a pcl::Vertices (one allocation) per
        * triangle: for callers that write or process the triangles themselves. With smoothing the
        * triangles are those of the smoothed points. Without an input cloud: an error and no triangle. */
      void reconstruct (TriangleList& triangles);

      /** \brief Number of nearest neighbours of a fan (K of the paper), 3 to 64. Default 8. */
      inline void setK (int k) { k_ = k; }
      inline int getK () const { return (k_); }

      /** \brief Vertex angle (radians) below which a fan drops a neighbour (§4.2). Default 30°. */
      inline void setMinimumAngle (double angle) { parameters_.min_angle = static_cast<float> (angle); }
      inline double getMinimumAngle () const { return (parameters_.min_angle); }

      /** \brief Vertex angle (radians) above which a fan inserts a further neighbour (§4.3) and, failing
        * that, leaves the gap open. Default 135°. */
      inline void setMaximumAngle (double angle) { parameters_.max_angle = static_cast<float> (angle); }
      inline double getMaximumAngle () const { return (parameters_.max_angle); }

      /** \brief How many nearest neighbours (counting the K of the fan) are searched for a neighbour to
        * insert into a wide vertex angle: the paper's "threshold number of neighbours". Default 200 (reaches about 10 h on a scan). */
      inline void setInsertionLimit (int limit) { insertion_limit_ = limit; }
      inline int getInsertionLimit () const { return (insertion_limit_); }

      /** \brief Largest angle (radians) to the fan's plane at which a neighbour may be inserted, so that
        * an insertion never reaches across to another sheet of the surface. Default 45°. */
      inline void setMaximumInsertionElevation (double angle) { parameters_.max_elevation = static_cast<float> (angle); }
      inline double getMaximumInsertionElevation () const { return (parameters_.max_elevation); }

      /** \brief A point is no longer a centre once fans gave it this many edges (§3.2: a neighbour gains
        * one to three edges per fan); 0 means the paper's K-2. Default 0. */
      inline void setCenterUseLimit (int limit) { center_use_limit_ = limit; }
      inline int getCenterUseLimit () const { return (center_use_limit_); }

      /** \brief When a point stops being a centre (§3.2). */
      enum class CenterRule
      {
        edge_count,      ///< the paper: once fans gave it the centre-use limit (K-2) of edges
        closed_umbrella  ///< edge_count, then a second walk where umbrellas are still open or next to a sparse patch
      };
      inline void setCenterRule (CenterRule rule) { center_rule_ = rule; }
      inline CenterRule getCenterRule () const { return (center_rule_); }

      /** \brief closed_umbrella: the corner angles (in turns of 2 pi) that a point's triangles must sum to
        * before the umbrella pass spends it. Above one turn because overlapping triangles of
        * neighbouring fans count twice. 0.5 to 4. Default 1.2. */
      inline void setUmbrellaClosure (double turns) { umbrella_closure_ = static_cast<float> (turns); }
      inline double getUmbrellaClosure () const { return (umbrella_closure_); }

      /** \brief How a wide vertex angle is filled (§4.3). Default empty_circle. */
      inline void setInsertionRule (fan_mesh::InsertionRule rule) { parameters_.insertion_rule = rule; }
      inline fan_mesh::InsertionRule getInsertionRule () const { return (parameters_.insertion_rule); }

      /** \brief Retry a fan whose gap cannot be closed on the plane of the largest eigenvalue (the
        * paper's sharp-edge rule, §4.3). Default on. */
      inline void setSharpEdgeRebuild (bool enabled) { parameters_.sharp_edge_rebuild = enabled; }
      inline bool getSharpEdgeRebuild () const { return (parameters_.sharp_edge_rebuild); }

      /** \brief Remove duplicate triangles among the fans with the Triangle Selection Record. Default on. */
      inline void setUseTriangleSelectionRecord (bool enabled) { use_tsr_ = enabled; }
      inline bool getUseTriangleSelectionRecord () const { return (use_tsr_); }

      /** \brief Also skip a triangle that shares its first edge with a recorded one on the same side
        * (the paper's partial overlap step, §5). Default off: it costs coverage (see README). */
      inline void setSkipOverlaps (bool enabled) { skip_overlaps_ = enabled; }
      inline bool getSkipOverlaps () const { return (skip_overlaps_); }

      /** \brief Threads that build the tiles' fans (OpenMP); 0 means all cores. Default 0. The
        * triangles are the same for any number of threads. */
      void setNumberOfThreads (unsigned int threads = 0);
      inline unsigned int getNumberOfThreads () const { return (threads_); }

      /** \brief The walk over the centres (§3.2) is cut into tiles of this many consecutive points of
        * its spatial order, meshed independently (in parallel) and merged with the Triangle Selection
        * Record; a tile's fans see every point, but its centre rule counts only its own fans. The
        * triangles depend on this size (and the cloud's), never on the thread count. 0 means one tile.
        * Default automatic_tiles: the size pointsPerTileFor () picks for the cloud. */
      inline void setPointsPerTile (std::size_t points) { points_per_tile_ = points; }
      inline std::size_t getPointsPerTile () const { return (points_per_tile_); }

      /** \brief setPointsPerTile's value that lets the cloud's size choose the tiles (pointsPerTileFor). */
      static constexpr std::size_t automatic_tiles = std::numeric_limits<std::size_t>::max ();

      /** \brief The tile size of automatic_tiles for large clouds. */
      static constexpr std::size_t largest_tile = 131072;

      /** \brief The tile size of automatic_tiles for a walk of \a points points: tiles of largest_tile points,
        * but a cloud of fewer than 16 such tiles is cut into up to 16 tiles of equal size, each of at
        * least 4096 points, so that small clouds are meshed in parallel, in tiles small enough to
        * balance unequal cores (one tile under 8192 points). Each tile adds a seam; at 4096 points and
        * up its share of the triangles is small (README: the horse's coverage is unchanged). */
      static std::size_t
      pointsPerTileFor (std::size_t points)
      {
        constexpr std::size_t smallest = 4096, tiles_wanted = 16;
        const std::size_t tiles = (points + largest_tile - 1) / largest_tile;
        if (tiles >= tiles_wanted)
          return (largest_tile);
        const std::size_t count = std::max<std::size_t> ({tiles, std::min (tiles_wanted, points / smallest), 1});
        return (std::max<std::size_t> ((points + count - 1) / count, 1));
      }

      /** \brief Smooth the points first (§4.1) with a copy of \a smoothing, configured by the caller;
        * null turns smoothing off. Default off. The fans are built on the smoothed positions, and the
        * output mesh's cloud holds them (the triangles' indices are still the input's). */
      inline void setSmoothing (const SmoothingPtr& smoothing) { smoothing_ = smoothing; }
      inline SmoothingPtr getSmoothing () const { return (smoothing_); }

      /** \brief Called on the thread running reconstruct () with the share of the walk over the
        * centres done, rising from 0 to 1 about 100 times a run (e.g. for a progress bar); empty
        * (default) for none. */
      using ProgressCallback = std::function<void (float fraction)>;
      inline void setProgressCallback (const ProgressCallback& callback) { progress_ = callback; }

      /** \brief The smoothed cloud of the last reconstruction (the input's size; what the output
        * PolygonMesh's cloud holds), or null when it did not smooth. */
      inline typename PointCloudIn::ConstPtr getSmoothedCloud () const { return (smoothed_); }

      /** \brief Figures of the last reconstruction. */
      inline const FanMeshStatistics& getStatistics () const { return (statistics_); }

    protected:
      using MeshConstruction<PointInT>::input_;
      using MeshConstruction<PointInT>::indices_;
      using MeshConstruction<PointInT>::tree_;
      using MeshConstruction<PointInT>::check_tree_;

      std::string getClassName () const override { return ("FanMeshReconstruction"); }

      void performReconstruction (pcl::PolygonMesh& output) override;
      void performReconstruction (std::vector<pcl::Vertices>& polygons) override;

    private:
      /** \brief Scratch space of one fan under construction, reused from fan to fan. */
      struct FanWorkspace
      {
        explicit FanWorkspace (const fan_mesh::FanParameters& parameters) : fan (parameters) {}
        fan_mesh::TriangleFan fan;
        std::vector<fan_mesh::Neighbor> neighbors;
        Indices search_indices;
        std::vector<float> search_sqr_distances;
        bool searched_far = false;  ///< the fan searched up to the insertion limit
        bool has_earlier_twin = false;  ///< the centre has an exact copy of a smaller index
        FanMeshStatistics* statistics = nullptr;  ///< of the tile being meshed
      };

      /** \brief What the walk knows of the points of a tile, to tell whether one may still be a centre
        * (§3.2); by slot: the point's position in the walk less the tile's first. */
      struct CenterRecord
      {
        explicit CenterRecord (std::size_t n) : edges (n, 0), umbrella (n, 0.0f), near_sparse (n, 0), is_center (n, 0) {}
        std::vector<std::int32_t> edges;       ///< edges that fans gave it
        std::vector<float> umbrella;           ///< angle its fans' triangles cover there
        std::vector<std::uint8_t> near_sparse; ///< in a fan that searched far
        std::vector<std::uint8_t> is_center;   ///< a centre already
      };

      /** \brief One thread's state while it meshes tiles; the record is reset tile by tile. */
      struct TileState
      {
        TileState (std::size_t tile_points, const fan_mesh::FanParameters& parameters) : record (tile_points), workspace (parameters) {}
        CenterRecord record;
        TriangleSelectionRecord selection;
        FanWorkspace workspace;
        const WalkPositions* position_of = nullptr;           ///< per cloud index: its position in the walk
        std::size_t begin = 0, size = 0;                      ///< the tile being meshed: walk[begin, begin + size)
        std::atomic<std::size_t>* steps_done = nullptr;       ///< walk steps of all tiles, for the progress
        std::size_t total_steps = 0;
        bool reports_progress = false;                        ///< the thread that runs reconstruct ()

        /** \brief The slot of \a point in the record, or none when it is not in the tile. */
        inline std::size_t
        slotOf (index_t point) const
        {
          const std::size_t slot = static_cast<std::size_t> ((*position_of)[point]) - begin;  // wraps below begin
          return (slot < size ? slot : none);
        }
        static constexpr std::size_t none = std::numeric_limits<std::size_t>::max ();
      };

      /** \brief What the threads have meshed so far (buildFans). */
      struct FinishedTiles
      {
        std::atomic<std::size_t> tiles {0}, points {0}, triangles {0};
        std::atomic<bool> preparing {false};  ///< a thread is making room for the output

        void
        add (std::size_t tile_points, std::size_t tile_triangles)
        {
          points += tile_points;
          triangles += tile_triangles;
          ++tiles;
        }

        /** \brief The output's size, extrapolated from the tiles done to a walk of \a walk_points. */
        std::size_t
        expectedTriangles (std::size_t walk_points) const
        {
          const std::size_t done = points.load ();
          return (done == 0 ? 0 : static_cast<std::size_t> (static_cast<double> (triangles.load ()) / static_cast<double> (done) * static_cast<double> (walk_points)));
        }
      };

      /** \brief Whether an input cloud is set; an error when not (both reconstruct overloads). */
      bool hasInput () const;

      /** \brief Every reconstruct: the triangles (pcl::Vertices or a TriangleList), and into \a cloud
        * (when not null) the input converted, or with smoothing the smoothed cloud. */
      template <typename TriangleOutput> void
      meshCloud (TriangleOutput& triangles, pcl::PCLPointCloud2* cloud);

      /** \brief §4.1: the input with the valid points smoothed by a copy of smoothing_. */
      typename PointCloudIn::ConstPtr smoothPoints (const Indices& valid) const;

      /** \brief Reject parameters out of range with a PCL_ERROR; true when all are usable. */
      bool checkParameters () const;

      /** \brief Cloud indices of the points taking part: indices_ (or all) that are in range and finite. */
      bool collectValidPoints (Indices& valid) const;

      /** \brief The order in which centres are tried: a Morton (Z-order) walk, cache friendly and
        * independent of the input order's quirks; deterministic. */
      Indices spatialWalkOrder (const Indices& valid) const;

      /** \brief §3.2-§5 over the tiles of the walk, in parallel, then mergeTiles. */
      template <typename TriangleOutput> void
      buildFans (const pcl::search::Search<PointInT>& search, const Indices& walk, TriangleOutput& triangles);

      /** \brief §3.2-§5 for one tile (walk[begin, end)): walk its points, build a fan at each point
        * still eligible as a centre, and keep the triangles the Triangle Selection Record accepts. */
      void meshTile (const pcl::search::Search<PointInT>& search, const Indices& walk, std::size_t begin,
                     std::size_t end, TileState& state, TriangleList& triangles);

      /** \brief Concatenate the tiles' triangles in tile order, dropping the duplicates between tiles
        * (only a triangle with a vertex outside its tile can have one) and summing the statistics. */
      template <typename TriangleOutput> void
      mergeTiles (const WalkPositions& position_of, std::size_t tile_points, std::vector<TriangleList>& tiles,
                  const std::vector<FanMeshStatistics>& statistics, TriangleOutput& triangles);

      /** \brief §3.2: whether \a point may still be a centre: the paper's edge count, and in the
        * umbrella pass of closed_umbrella also an open umbrella or a sparse neighbourhood. */
      bool isCenterCandidate (const CenterRecord& record, std::size_t slot, bool umbrella_pass) const;

      /** \brief §3.2: count the edges the fan just built gives its neighbours in the tile. */
      void recordEdges (TileState& state) const;

      /** \brief §3.3: the \a count nearest neighbours of \a center (itself excluded) with their offsets,
        * sorted by (distance, index) whatever order the search returns. Exact copies of a point
        * count once, as the copy of the smallest index (the search is widened for the copies left
        * out), so that no two triangles of the mesh lie on the same three positions; copies of the
        * centre are left out, and whether one has a smaller index is kept in the workspace. */
      void searchNeighbors (const pcl::search::Search<PointInT>& search, index_t center, int count,
                            FanWorkspace& workspace) const;

      /** \brief §3.4-§4.3 for one centre: organise, remesh, adjust neighbours, rebuild the plane,
        * mark the boundary. \return false when no fan could be built. */
      bool buildFan (const pcl::search::Search<PointInT>& search, index_t center, FanWorkspace& workspace) const;

      /** \brief §5: offer the fan's triangles to the Triangle Selection Record; keep the accepted ones
        * and add their corner angles to the umbrellas of their vertices in the tile. */
      void selectTriangles (index_t center, TileState& state, TriangleList& triangles) const;

      int k_ {8};
      unsigned int threads_ {0};
      std::size_t points_per_tile_ {automatic_tiles};
      int insertion_limit_ {200};
      int center_use_limit_ {0};
      CenterRule center_rule_ {CenterRule::closed_umbrella};
      float umbrella_closure_ {1.2f};
      bool use_tsr_ {true};
      bool skip_overlaps_ {false};
      fan_mesh::FanParameters parameters_;
      SmoothingPtr smoothing_;
      ProgressCallback progress_;
      typename PointCloudIn::ConstPtr smoothed_;  ///< the smoothed cloud of the last reconstruction
      FanMeshStatistics statistics_;

      /** \brief Neighbours fetched in the first search beyond the K of the fan, for cheap insertions. */
      static constexpr int first_search_margin_ = 4;

  };
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/surface/impl/fan_mesh.hpp>
#endif
