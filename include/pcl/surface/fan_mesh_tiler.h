/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/fan_mesh/tile_grid.h>
#include <pcl/surface/reconstruction.h>
#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/PolygonMesh.h>
#include <pcl/types.h>
#include <pcl/Vertices.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
/** \brief Fan-Meshes of a large cloud by pieces (§6 of the paper): the cloud is cut
 * along a regular grid (pcl::fan_mesh::TileGrid) into pieces, each its tile's core plus
 * a halo of the neighbouring points, each piece is meshed on its own by a copy of a
 * FanMeshReconstruction, and the pieces are merged by concatenation in tile order, then
 * a Triangle Selection Record removes the duplicates at the seams. In the
 * reconstruction's manifold mode (its default) the pieces give their fans, and one
 * manifold mesh is made of the merged fans (fan_mesh::buildManifoldMesh), across the
 * seams as elsewhere; in fans mode the merged fans are the output.
 *
 * The result matches the untiled FanMeshReconstruction as far as the halo allows: each
 * piece is meshed in the untiled walk order (the pieces share the cloud's frame), and
 * with the default SeamRule::core_center a piece keeps the triangles of the fans
 * centred in its core, so every fan is kept exactly once. The output is the same for
 * any number of threads.
 *
 * \code
 * pcl::FanMeshTiler<pcl::PointXYZ> tiler;
 * tiler.setInputCloud (cloud);
 * tiler.setPointsPerTile (100000);
 * tiler.getReconstruction ()->setK (8);
 * pcl::PolygonMesh mesh;
 * tiler.reconstruct (mesh);
 * \endcode
 * \author pcl_fan_mesh developers
 * \ingroup surface
 */
template <typename PointInT>
class FanMeshTiler : public MeshConstruction<PointInT> {
public:
  using Ptr = shared_ptr<FanMeshTiler<PointInT>>;
  using ConstPtr = shared_ptr<const FanMeshTiler<PointInT>>;

  using MeshConstruction<PointInT>::reconstruct;
  using PointCloudIn = pcl::PointCloud<PointInT>;
  using Reconstruction = FanMeshReconstruction<PointInT>;
  using ReconstructionPtr = typename Reconstruction::Ptr;
  using TriangleList = typename Reconstruction::TriangleList;

  /** \brief Which triangles of a piece the merge keeps. */
  enum class SeamRule {
    core_center, ///< the triangles of fans centred in the core (the centre is a
                 ///< triangle's first vertex)
    core_vertex  ///< the triangles with at least one vertex in the core
  };

  /** \brief What the last reconstruct () did. */
  struct Statistics {
    std::size_t pieces = 0;               ///< pieces with at least one core point
    std::size_t max_points_per_piece = 0; ///< core + halo points of the largest piece
    /// triangles kept by two pieces, removed by the merge
    std::size_t seam_duplicates_removed = 0;
    std::size_t triangles = 0; ///< triangles in the output
    double tile_size = 0.0;    ///< tile side used
    double halo = 0.0;         ///< halo used
  };

  FanMeshTiler() : reconstruction_ (new Reconstruction) { check_tree_ = false; }

  /** \brief Mesh the input cloud by pieces; the output cloud is the input converted
   * (smoothed positions of the core points when the reconstruction smooths). Without an
   * input cloud or a reconstruction: an error and an empty mesh. */
  void
  reconstruct (pcl::PolygonMesh& output) override;

  /** \brief The reconstruction each piece is meshed with (copied per piece; its input,
   * indices and progress callback are not used; its automatic_batches become batches of
   * largest_batch points, as the pieces are meshed side by side already). Default: a
   * FanMeshReconstruction with its defaults. */
  inline void
  setReconstruction (const ReconstructionPtr& reconstruction)
  {
    reconstruction_ = reconstruction;
  }
  inline ReconstructionPtr
  getReconstruction () const
  {
    return (reconstruction_);
  }

  /** \brief Side of the cubic tiles (cloud units); 0 derives it from setPointsPerTile.
   * Default 0. */
  inline void
  setTileSize (double size)
  {
    tile_size_ = size;
  }
  inline double
  getTileSize () const
  {
    return (tile_size_);
  }

  /** \brief About how many points a tile's core holds when the tile size is derived.
   * Default 100000. */
  inline void
  setPointsPerTile (std::size_t points)
  {
    points_per_tile_ = points;
  }
  inline std::size_t
  getPointsPerTile () const
  {
    return (points_per_tile_);
  }

  /** \brief Width of the halo around a tile's cell (cloud units); 0 derives it:
   * getHaloScale () times the median distance to the K-th neighbour over a sample of
   * the points. Default 0. */
  inline void
  setHalo (double halo)
  {
    halo_ = halo;
  }
  inline double
  getHalo () const
  {
    return (halo_);
  }

  /** \brief The derived halo in K-th neighbour distances. The centre walk is sequential
   * (a point's status depends on the fans before it), so the truncated fans at a halo's
   * outer edge change fans further in: the wider the halo, the closer to the untiled
   * result. Measured on a torus scan (test_fan_mesh_tiler): triangles differing from
   * untiled 1.6 % at 4, 1.2 % at 8, 0.33 % at 16, 0.09 % at 32. Default 32: within 0.1
   * % of untiled, at twice the halo's cost of 16. */
  inline void
  setHaloScale (double scale)
  {
    halo_scale_ = scale;
  }
  inline double
  getHaloScale () const
  {
    return (halo_scale_);
  }

  inline void
  setSeamRule (SeamRule rule)
  {
    seam_rule_ = rule;
  }
  inline SeamRule
  getSeamRule () const
  {
    return (seam_rule_);
  }

  /** \brief Threads meshing pieces at once; 0 means all cores. Default 0. With a search
   * method set on the reconstruction the pieces run one at a time (a search object
   * cannot be shared). */
  void
  setNumberOfThreads (unsigned int threads = 0);
  inline unsigned int
  getNumberOfThreads () const
  {
    return (threads_);
  }

  inline const Statistics&
  getStatistics () const
  {
    return (statistics_);
  }

  /** \brief The distance to the K-th nearest neighbour (median over up to \a samples
   * points spread over the cloud order) of the finite points of \a cloud listed in \a
   * indices; 0 when unknown. */
  static double
  estimateNeighborDistance (const typename PointCloudIn::ConstPtr& cloud,
                            const Indices& indices,
                            int k,
                            std::size_t samples = 2000);

  /** \brief Mesh one piece as the tiler does, for a caller holding the pieces itself
   * (e.g. on disk): \a piece holds the piece's points in cloud order, \a core tells
   * which are its core, \a lower and \a upper are the bounds of the whole cloud. \a
   * kept gets the triangles \a rule keeps, in indices into \a piece; \a smoothed, when
   * not null, the piece's points as \a reconstruction smoothed them. The piece is
   * meshed in OutputMode::fans whatever \a reconstruction's mode: in manifold mode the
   * tiler makes one manifold mesh of the merged pieces' fans. */
  static void
  meshPiece (const Reconstruction& reconstruction,
             const PointCloudIn& piece,
             const std::vector<std::uint8_t>& core,
             const Eigen::Vector3f& lower,
             const Eigen::Vector3f& upper,
             SeamRule rule,
             TriangleList& kept,
             PointCloudIn* smoothed = nullptr);

  /** \brief The manifold mesh of one piece (laid out as meshPiece lays it) built around
   * \a fixed (FanMeshReconstruction::setFixedTriangles, in indices into \a piece; null:
   * none), for a caller that makes one mesh of its pieces itself: every triangle of it
   * into \a mesh, in indices into \a piece, the fixed ones first. */
  static void
  meshPieceAround (const Reconstruction& reconstruction,
                   const PointCloudIn& piece,
                   const Eigen::Vector3f& lower,
                   const Eigen::Vector3f& upper,
                   const std::shared_ptr<const fan_mesh::FixedTriangles>& fixed,
                   TriangleList& mesh);

protected:
  using MeshConstruction<PointInT>::input_;
  using MeshConstruction<PointInT>::indices_;
  using MeshConstruction<PointInT>::check_tree_;

  std::string
  getClassName () const override
  {
    return ("FanMeshTiler");
  }

  void
  performReconstruction (pcl::PolygonMesh& output) override;
  void
  performReconstruction (std::vector<pcl::Vertices>& polygons) override;

private:
  /** \brief The cloud indices of a piece, ascending, and which of them are its core. */
  struct Piece {
    Indices points;
    std::vector<std::uint8_t> core;
  };

  /** \brief The finite points of indices_, their bounds, and the grid over them. */
  bool
  layTiles (Indices& valid,
            fan_mesh::TileGrid& grid,
            Eigen::Vector3f& lower,
            Eigen::Vector3f& upper) const;

  /** \brief Each point into its core piece and into the halos it falls in (tile order).
   */
  std::vector<Piece>
  cutPieces (const Indices& valid, const fan_mesh::TileGrid& grid) const;

  /** \brief Mesh one piece, keep the triangles of the seam rule, in cloud indices. */
  void
  meshPiece (const Piece& piece,
             const Eigen::Vector3f& lower,
             const Eigen::Vector3f& upper,
             TriangleList& triangles,
             PointCloudIn* smoothed) const;

  /** \brief \a piece, meshed by a copy of \a reconstruction in \a mode into \a
   * triangles (in indices into \a piece; none touches the frame anchors the copy's
   * cloud holds after the piece's points, so that the piece is walked in the whole
   * cloud's order); \a smoothed as meshPiece's. */
  static void
  meshInFrame (const Reconstruction& reconstruction,
               const PointCloudIn& piece,
               const Eigen::Vector3f& lower,
               const Eigen::Vector3f& upper,
               typename Reconstruction::OutputMode mode,
               const std::shared_ptr<const fan_mesh::FixedTriangles>& fixed,
               TriangleList& triangles,
               PointCloudIn* smoothed);

  /** \brief Lay the tiles, mesh the pieces (in parallel), merge; \a smoothed (the
   * input's copy) gets the smoothed positions of the core points when not null. */
  void
  runTiles (std::vector<pcl::Vertices>& polygons, PointCloudIn* smoothed);

  ReconstructionPtr reconstruction_;
  double tile_size_{0.0};
  std::size_t points_per_tile_{100000};
  double halo_{0.0};
  double halo_scale_{32.0};
  SeamRule seam_rule_{SeamRule::core_center};
  unsigned int threads_{0};
  Statistics statistics_;
};

namespace fan_mesh {
/** \brief The points appended to a piece so that it is meshed in the frame of the whole
 * cloud: FanMeshReconstruction orders its walk over the centres by a Morton code in the
 * bounds of its input, so a piece holding the cloud's corners \a lower and \a upper is
 * walked in the order of the untiled walk. Each corner is k + 1 coincident points, of
 * which the copies take no part; far from the surface, a corner is nobody's neighbour,
 * and triangles touching it are dropped. */
PCL_FAN_MESH_EXPORTS std::vector<Eigen::Vector3f>
frameAnchors (const Eigen::Vector3f& lower, const Eigen::Vector3f& upper, int k);
} // namespace fan_mesh
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/surface/impl/fan_mesh_tiler.hpp>
#endif
