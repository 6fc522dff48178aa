/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/fan_mesh/fan_walk.h>
#include <pcl/surface/fan_mesh/image_pixels.h>
#include <pcl/surface/fan_mesh/manifold_mesh.h>
#include <pcl/surface/fan_mesh/triangle_screen.h>
#include <pcl/surface/fan_mesh_statistics.h>
#include <pcl/surface/laplacian_smoothing.h>
#include <pcl/surface/reconstruction.h>
#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/PolygonMesh.h>
#include <pcl/types.h>
#include <pcl/Vertices.h>

#include <algorithm>
#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
/** \brief Fan-Meshes surface reconstruction (Yan, Meng, Zha): a fast, local
 * triangulation of dense scanned point clouds by triangle fans around selected centre
 * points.
 *
 * For each centre P0 (chosen by the paper's rule: a point stops being a centre once it
 * has been a neighbour in K-2 fans), its K nearest neighbours are ordered by angle
 * around the best-fit plane and joined into the fan of triangles (P0, Pi, Pi+1). Local
 * remeshing drops a neighbour at a vertex angle below the minimum angle and inserts a
 * further neighbour into one above the maximum angle; a gap that cannot be closed is a
 * boundary and emits no triangle. The Triangle Selection Record then removes duplicate
 * (and, optionally, overlapping) triangles among the fans.
 *
 * Use it as pcl::GreedyProjectionTriangulation, without normals:
 * \code
 * pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
 * fan_mesh.setInputCloud (cloud);
 * fan_mesh.setK (8);
 * pcl::PolygonMesh mesh;
 * fan_mesh.reconstruct (mesh);
 * \endcode
 * Neighbours come from the search set with setSearchMethod (any pcl::search::Search,
 * e.g. pcl::search::KdTree for FLANN); without one, a pcl::search::UniformGrid is used:
 * exact, and on dense scans the fastest of those measured (README). Non-finite points,
 * and indices outside the cloud, take no part.
 *
 * \author pcl_fan_mesh developers
 * \ingroup surface
 */
template <typename PointInT>
class FanMeshReconstruction : public MeshConstruction<PointInT> {
public:
  using Ptr = shared_ptr<FanMeshReconstruction<PointInT>>;
  using ConstPtr = shared_ptr<const FanMeshReconstruction<PointInT>>;

  using MeshConstruction<PointInT>::reconstruct;
  using PointCloudIn = pcl::PointCloud<PointInT>;
  using SearchPtr = typename pcl::search::Search<PointInT>::Ptr;
  using Triangle = std::array<index_t, 3>;
  using TriangleList = fan_mesh::TriangleList;
  using Smoothing = LaplacianSmoothing<PointInT>;
  using OutputMode = fan_mesh::OutputMode;
  using SmoothingPtr = typename Smoothing::Ptr;

  FanMeshReconstruction()
  {
    check_tree_ = false;
  } // the search is set up by performReconstruction

  /** \brief Mesh the input cloud; the output cloud is the input converted, its polygons
   * the triangles. Without an input cloud: an error and an empty mesh (the base class
   * would dereference it). Otherwise as MeshConstruction::reconstruct, with the cloud
   * converted while the search is built. The polygons \a output holds are reused as
   * the new ones' storage (each keeps its allocation): frames meshed one after another
   * into one mesh, as a sensor streams them, allocate their triangles once. */
  void
  reconstruct (pcl::PolygonMesh& output) override;

  /** \brief Mesh the input cloud into plain index triples (cloud indices), in the order
   * of the polygons reconstruct (pcl::PolygonMesh&) gives, without a pcl::Vertices (one
   * allocation) per triangle: for callers that write or process the triangles
   * themselves. With smoothing the triangles are those of the smoothed points. Without
   * an input cloud: an error and no triangle. */
  void
  reconstruct (TriangleList& triangles);

  /** \brief Number of nearest neighbours of a fan (K of the paper), 3 to 64. Default 8.
   */
  inline void
  setK (int k)
  {
    k_ = k;
  }
  inline int
  getK () const
  {
    return (k_);
  }

  /** \brief Vertex angle (radians) below which a fan drops a neighbour (§4.2). Default
   * 30°. */
  inline void
  setMinimumAngle (double angle)
  {
    parameters_.min_angle = static_cast<float> (angle);
  }
  inline double
  getMinimumAngle () const
  {
    return (parameters_.min_angle);
  }

  /** \brief Vertex angle (radians) above which a fan inserts a further neighbour (§4.3)
   * and, failing that, leaves the gap open. Default 135°. */
  inline void
  setMaximumAngle (double angle)
  {
    parameters_.max_angle = static_cast<float> (angle);
  }
  inline double
  getMaximumAngle () const
  {
    return (parameters_.max_angle);
  }

  /** \brief How many nearest neighbours (counting the K of the fan) are searched for a
   * neighbour to insert into a wide vertex angle: the paper's "threshold number of
   * neighbours". Default 200 (reaches about 10 h on a scan). */
  inline void
  setInsertionLimit (int limit)
  {
    insertion_limit_ = limit;
  }
  inline int
  getInsertionLimit () const
  {
    return (insertion_limit_);
  }

  /** \brief Largest angle (radians) to the fan's plane at which a neighbour may be
   * inserted, so that an insertion never reaches across to another sheet of the
   * surface. Default 45°. */
  inline void
  setMaximumInsertionElevation (double angle)
  {
    parameters_.max_elevation = static_cast<float> (angle);
  }
  inline double
  getMaximumInsertionElevation () const
  {
    return (parameters_.max_elevation);
  }

  /** \brief A point is no longer a centre once fans gave it this many edges (§3.2: a
   * neighbour gains one to three edges per fan); 0 means the paper's K-2. Default 0. */
  inline void
  setCenterUseLimit (int limit)
  {
    center_use_limit_ = limit;
  }
  inline int
  getCenterUseLimit () const
  {
    return (center_use_limit_);
  }

  /** \brief When a point stops being a centre (§3.2). */
  using CenterRule = fan_mesh::CenterRule;
  inline void
  setCenterRule (CenterRule rule)
  {
    center_rule_ = rule;
  }
  inline CenterRule
  getCenterRule () const
  {
    return (center_rule_);
  }

  /** \brief closed_umbrella: the corner angles (in turns of 2 pi) that a point's
   * triangles must sum to before the umbrella pass spends it. Above one turn because
   * overlapping triangles of neighbouring fans count twice. 0.5 to 4. Default 1.2. */
  inline void
  setUmbrellaClosure (double turns)
  {
    umbrella_closure_ = static_cast<float> (turns);
  }
  inline double
  getUmbrellaClosure () const
  {
    return (umbrella_closure_);
  }

  /** \brief How a wide vertex angle is filled (§4.3). Default empty_circle. */
  inline void
  setInsertionRule (fan_mesh::InsertionRule rule)
  {
    parameters_.insertion_rule = rule;
  }
  inline fan_mesh::InsertionRule
  getInsertionRule () const
  {
    return (parameters_.insertion_rule);
  }

  /** \brief Retry a fan whose gap cannot be closed on the plane of the largest
   * eigenvalue (the paper's sharp-edge rule, §4.3). Default on. */
  inline void
  setSharpEdgeRebuild (bool enabled)
  {
    parameters_.sharp_edge_rebuild = enabled;
  }
  inline bool
  getSharpEdgeRebuild () const
  {
    return (parameters_.sharp_edge_rebuild);
  }

  /** \brief Remove duplicate triangles among the fans with the Triangle Selection
   * Record. Default on. */
  inline void
  setUseTriangleSelectionRecord (bool enabled)
  {
    use_tsr_ = enabled;
  }
  inline bool
  getUseTriangleSelectionRecord () const
  {
    return (use_tsr_);
  }

  /** \brief Also skip a triangle that shares its first edge with a recorded one on the
   * same side (the paper's partial overlap step, §5). Default off: it costs coverage
   * (see README). */
  inline void
  setSkipOverlaps (bool enabled)
  {
    skip_overlaps_ = enabled;
  }
  inline bool
  getSkipOverlaps () const
  {
    return (skip_overlaps_);
  }

  /** \brief What reconstruct returns. OutputMode::manifold (default): a mesh, made of
   * the fans' triangles (fan_mesh::buildManifoldMesh): every edge in at most two
   * triangles running along it in opposite directions, one fan around each vertex, no
   * surface covered twice, holes up to the maximum hole size closed, closed components
   * facing outward and open ones the cloud's sensor origin (sensor_origin_, a PCD's
   * VIEWPOINT; PCL's default (0, 0, 0) when the cloud sets none). OutputMode::fans: the
   * paper's fans after the Triangle Selection Record, which overlap. */
  inline void
  setOutputMode (OutputMode mode)
  {
    output_mode_ = mode;
  }
  inline OutputMode
  getOutputMode () const
  {
    return (output_mode_);
  }

  /** \brief In manifold mode, boundary loops of up to this many edges are closed with
   * triangles over their points (no point is added); longer loops, the true borders,
   * stay open. 0 closes none; up to 1000. Default 80 (doc/manifold.md). */
  inline void
  setMaximumHoleSize (int edges)
  {
    max_hole_edges_ = edges;
  }
  inline int
  getMaximumHoleSize () const
  {
    return (max_hole_edges_);
  }

  /** \brief Triangles the manifold mesh is built around (fan_mesh::FixedTriangles, in
   * input cloud indices): for a cloud meshed in pieces, the triangles the pieces meshed
   * before gave at the seams. They lead the output, as they run there unless their
   * whole component is turned, and the rest is built so that the whole stays a mesh.
   * Manifold output of a cloud not meshed on its image grid; null (the default): none.
   * A triangle with an index outside the cloud, a repeated or a non-finite vertex, or
   * component and reversal lists of another size than the triangles' (when not empty)
   * is refused with an error and no output. */
  inline void
  setFixedTriangles (const std::shared_ptr<const fan_mesh::FixedTriangles>& fixed)
  {
    fixed_ = fixed;
  }
  inline std::shared_ptr<const fan_mesh::FixedTriangles>
  getFixedTriangles () const
  {
    return (fixed_);
  }

  /** \brief Spikes: a triangle whose longest edge is over this many times the local
   * spacing of one of its points (the median length of the point's edges in the fans)
   * is refused, in both output modes; as GP3's mu, for merged scans with no sensor.
   * 0 refuses none; 1 to 100 otherwise. Default 12 (doc/sensor_scans.md). */
  inline void
  setMaximumEdgeRatio (double ratio)
  {
    max_edge_ratio_ = static_cast<float> (ratio);
  }
  inline double
  getMaximumEdgeRatio () const
  {
    return (max_edge_ratio_);
  }

  /** \brief Near copies: a point within this ratio of the distance from a point of a
   * smaller index to its K-th neighbour is a near copy of it, and takes no part, as
   * an exact copy takes none (a lidar's first and last returns off one spot; a
   * position rounded twice). The output's cloud keeps it. A cloud where fewer than 1 %
   * of a 1,024-point sample have a near copy keeps its near copies in the mesh: finding
   * them would cost more than they do. 0 finds none; up to 0.5 otherwise. Default 0.05
   * (doc/sensor_scans.md). Not for a range image meshed on its grid, whose pixels are
   * rays of their own. */
  inline void
  setNearCopyRatio (double ratio)
  {
    near_copy_ratio_ = static_cast<float> (ratio);
  }
  inline double
  getNearCopyRatio () const
  {
    return (near_copy_ratio_);
  }

  /** \brief Veils across depth jumps, for a cloud with a sensor (organized, or with a
   * sensor_origin_ or sensor_orientation_ set, a PCD's VIEWPOINT): a triangle seen at
   * more than this angle (radians) from the sensor's ray to it, whose longest edge is
   * over three times the local spacing of one of its points, is refused. 0 refuses
   * none; up to pi/2. Default 80 degrees (doc/sensor_scans.md). */
  inline void
  setMaximumViewAngle (double angle)
  {
    max_view_angle_ = static_cast<float> (angle);
  }
  inline double
  getMaximumViewAngle () const
  {
    return (max_view_angle_);
  }

  /** \brief Whether an organized cloud (a range image, isOrganized ()) is meshed by
   * its image grid (fan_mesh::imageGridFans): centres on a lattice of pixels, each fan
   * the ring of pixels around it, with no search, and no edge across a depth jump (an
   * edge within pi/2 less the maximum view angle of the sensor's ray) nor a triangle
   * seen beyond the maximum view angle. In manifold mode fan_mesh::imageGridMesh makes
   * them the mesh: a pixel where two fans meet keeps its larger one, all face the
   * sensor, and the holes, where the sensor saw nothing, stay open. A search set with
   * setSearchMethod makes it a cloud like any other. Default true. */
  inline void
  setUseImageGrid (bool enabled)
  {
    use_image_grid_ = enabled;
  }
  inline bool
  getUseImageGrid () const
  {
    return (use_image_grid_);
  }

  /** \brief Threads that build the batches' fans (OpenMP); 0 means all cores. Default
   * 0. The triangles are the same for any number of threads. */
  void
  setNumberOfThreads (unsigned int threads = 0);
  inline unsigned int
  getNumberOfThreads () const
  {
    return (threads_);
  }

  /** \brief The walk over the centres (§3.2) is cut into batches of this many
   * consecutive points of its spatial order, meshed independently (in parallel) and
   * merged with the Triangle Selection Record; a batch's fans see every point, but its
   * centre rule counts only its own fans. The triangles depend on this size (and the
   * cloud's), never on the thread count. 0 means one batch. Default automatic_batches:
   * the size pointsPerBatchFor () picks for the cloud. The manifold mesh is taken in
   * parts of up to fan_mesh::manifold_part_points points of a batch. */
  inline void
  setPointsPerBatch (std::size_t points)
  {
    points_per_batch_ = points;
  }
  inline std::size_t
  getPointsPerBatch () const
  {
    return (points_per_batch_);
  }

  /** \brief setPointsPerBatch's value that lets the cloud's size choose the batches
   * (pointsPerBatchFor). */
  static constexpr std::size_t automatic_batches =
      std::numeric_limits<std::size_t>::max();

  /** \brief The batch size of automatic_batches for large clouds. */
  static constexpr std::size_t largest_batch = 131072;

  /** \brief The batch size of automatic_batches for a walk of \a points points: batches
   * of largest_batch points, but a cloud of fewer than 16 such batches is cut into up
   * to 16 batches of equal size, each of at least 4096 points, so that small clouds are
   * meshed in parallel, in batches small enough to balance unequal cores (one batch
   * under 8192 points). Each batch adds a seam; at 4096 points and up its share of the
   * triangles is small (doc/parameters.md: the horse's coverage is unchanged). */
  static std::size_t
  pointsPerBatchFor (std::size_t points)
  {
    constexpr std::size_t smallest = 4096, batches_wanted = 16;
    const std::size_t batches = (points + largest_batch - 1) / largest_batch;
    if (batches >= batches_wanted)
      return (largest_batch);
    const std::size_t count = std::max<std::size_t> (
        {batches, std::min (batches_wanted, points / smallest), 1});
    return (std::max<std::size_t> ((points + count - 1) / count, 1));
  }

  /** \brief Smooth the points first (§4.1) with a copy of \a smoothing, configured by
   * the caller; null turns smoothing off. Default off. The fans are built on the
   * smoothed positions, and the output mesh's cloud holds them (the triangles' indices
   * are still the input's). */
  inline void
  setSmoothing (const SmoothingPtr& smoothing)
  {
    smoothing_ = smoothing;
  }
  inline SmoothingPtr
  getSmoothing () const
  {
    return (smoothing_);
  }

  /** \brief Called on the thread running reconstruct () with the share of the walk over
   * the centres done, rising from 0 to 1 about 100 times a run (e.g. for a progress
   * bar); empty (default) for none. */
  using ProgressCallback = std::function<void (float fraction)>;
  inline void
  setProgressCallback (const ProgressCallback& callback)
  {
    progress_ = callback;
  }

  /** \brief The smoothed cloud of the last reconstruction (the input's size; what the
   * output PolygonMesh's cloud holds), or null when it did not smooth. */
  inline typename PointCloudIn::ConstPtr
  getSmoothedCloud () const
  {
    return (smoothed_);
  }

  /** \brief Figures of the last reconstruction. */
  inline const FanMeshStatistics&
  getStatistics () const
  {
    return (statistics_);
  }

protected:
  using MeshConstruction<PointInT>::input_;
  using MeshConstruction<PointInT>::indices_;
  using MeshConstruction<PointInT>::tree_;
  using MeshConstruction<PointInT>::check_tree_;

  std::string
  getClassName () const override
  {
    return ("FanMeshReconstruction");
  }

  void
  performReconstruction (pcl::PolygonMesh& output) override;
  void
  performReconstruction (std::vector<pcl::Vertices>& polygons) override;

private:
  /** \brief Whether an input cloud is set; an error when not (both reconstruct
   * overloads). */
  bool
  hasInput () const;

  /** \brief Every reconstruct: the triangles (pcl::Vertices or a TriangleList), and
   * into \a cloud (when not null) the input converted, or with smoothing the smoothed
   * cloud. */
  template <typename TriangleOutput>
  void
  meshCloud (TriangleOutput& triangles, pcl::PCLPointCloud2* cloud);

  /** \brief §4.1: the input with the valid points smoothed by a copy of smoothing_. */
  typename PointCloudIn::Ptr
  smoothPoints (const Indices& valid) const;

  /** \brief A copy of \a cloud with its positions and sensor origin times \a scale (a
   * power of two: exact). */
  typename PointCloudIn::Ptr
  scaledCopy (const PointCloudIn& cloud, float scale) const;

  /** \brief Whether \a cloud is meshed on its image grid (setUseImageGrid). */
  bool
  usesImageGrid (const PointCloudIn& cloud) const;

  /** \brief The triangles of the points \a far (far out from the bulk:
   * fan_mesh::FarPointRule), meshed apart by a copy of this object (which separates
   * their own far points in turn): \a statistics gets that run's, and with smoothing \a
   * smoothed its smoothed cloud (the far points' positions in a cloud like the input).
   */
  TriangleList
  meshApart (const Indices& far,
             typename PointCloudIn::ConstPtr& smoothed,
             FanMeshStatistics& statistics) const;

  /** \brief Reject parameters out of range with a PCL_ERROR; true when all are usable.
   */
  bool
  checkParameters () const;

  /** \brief Whether the fixed triangles (setFixedTriangles) are usable; a PCL_ERROR
   * starting with \a prefix when not. */
  bool
  checkFixedTriangles (const std::string& prefix) const;

  /** \brief Cloud indices of the points taking part: indices_ (or all) that are in
   * range and finite. */
  bool
  collectValidPoints (Indices& valid) const;

  /** \brief The order in which centres are tried: a Morton (Z-order) walk, cache
   * friendly and independent of the input order's quirks; deterministic. The copies of
   * a point (the same position as a point of a smaller index) are left out, and counted
   * in \a copies. */
  Indices
  spatialWalkOrder (const Indices& valid, std::size_t& copies) const;

  /** \brief What the triangle screen is told for \a cloud (the user's: whether it has
   * a sensor), whose sensor is at \a sensor_origin where the points are meshed. */
  fan_mesh::ScreenParameters
  screenParameters (const PointCloudIn& cloud,
                    const Eigen::Vector3f& sensor_origin) const;

  /** \brief Remove the spikes and veils of \a triangles (counted in the statistics). */
  void
  screenTriangles (const fan_mesh::ScreenParameters& screening,
                   const fan_mesh::PointPositions& positions,
                   TriangleList& triangles);

  /** \brief What the walk over the centres (fan_mesh::walkFans) is told, for a walk of
   * \a points points. */
  fan_mesh::FanWalkParameters
  walkParameters (std::size_t points) const;

  int k_{8};
  unsigned int threads_{0};
  std::size_t points_per_batch_{automatic_batches};
  int insertion_limit_{200};
  int center_use_limit_{0};
  CenterRule center_rule_{CenterRule::closed_umbrella};
  float umbrella_closure_{1.2f};
  bool use_tsr_{true};
  bool skip_overlaps_{false};
  OutputMode output_mode_{OutputMode::manifold};
  int max_hole_edges_{80};
  std::shared_ptr<const fan_mesh::FixedTriangles> fixed_;
  float max_edge_ratio_{12.0f};
  float near_copy_ratio_{0.05f};
  bool use_image_grid_{true};
  float max_view_angle_{static_cast<float> (80.0 * M_PI / 180.0)};
  fan_mesh::FanParameters parameters_;
  SmoothingPtr smoothing_;
  ProgressCallback progress_;
  typename PointCloudIn::ConstPtr
      smoothed_; ///< the smoothed cloud of the last reconstruction
  FanMeshStatistics statistics_;
};
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/surface/impl/fan_mesh.hpp>
#endif
