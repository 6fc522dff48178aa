/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Exact k-NN and radius search for dense scans through a uniform grid of the points.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/fan_mesh/finite_points.h>
#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/search/search.h>
#include <pcl/point_cloud.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace pcl {
namespace search {
namespace detail {
/** \brief A finite input point of a UniformGrid and its cloud index. */
using UniformGridPoint = SearchPoint;

/** \brief The point-type independent engine of UniformGrid (src/uniform_grid.cpp).
 *
 * Cubic cells of side cellSize () over coordinates relative to an origin; a cell is
 * (ix, iy, iz). Cells are grouped in columns (ix, iy); an open-addressing hash table
 * maps an occupied column to its cells, sorted by iz. The points are stored
 * contiguously by column and by cell (counting sort), as float x, y, z arrays plus
 * their cloud indices, so a column's run of cells iz0..iz1 is one contiguous range of
 * points. 16 bytes per point, 8 per occupied cell, about 32 per occupied column.
 *
 * Positions are "ids" (the rank in that storage order); index () maps them to cloud
 * indices.
 */
class PCL_FAN_MESH_EXPORTS UniformGridIndex {
public:
  /** \brief Replace the grid by one over points (finite, nonempty), cell side cell_size
   * (0: chosen from the points). O(n) expected. */
  void
  build (const SearchPoints& points, double cell_size);

  void
  clear ();

  inline std::size_t
  size () const
  {
    return (index_.size());
  }

  /** \brief The cell side in use (0 before a build). */
  inline double
  cellSize () const
  {
    return (cell_size_);
  }

  /** \brief Number of occupied cells. */
  inline std::size_t
  cells () const
  {
    return (cell_z_.size());
  }

  /** \brief The k (1 ≤ k ≤ size ()) nearest points strictly closer than sqrt
   * (sqr_bound), ascending. \return their number */
  int
  nearestK (const float point[3],
            int k,
            float sqr_bound,
            Indices& k_indices,
            std::vector<float>& k_sqr_distances) const;

  /** \brief Appends every point strictly closer than sqrt (sqr_radius), in storage
   * order. */
  void
  collectRadius (const float point[3],
                 float sqr_radius,
                 Indices& k_indices,
                 std::vector<float>& k_sqr_distances) const;

private:
  /** \brief An occupied column (ix, iy): its cells [cell_begin, cell_end). A slot of
   * the hash table; key == empty_key marks a free slot. */
  struct Column {
    std::uint64_t key;
    std::uint32_t cell_begin;
    std::uint32_t cell_end;
  };

  /** \brief A query in cell units: its cell and its position in it (f in [0, 1]); slack
   * (cells) absorbs the rounding of f, so that every lower bound is a true one. */
  struct QueryCell {
    std::int64_t cell[3];
    double f[3];
    double slack;
    bool far; ///< too far outside the occupied cells for the ring search
  };

  /** \brief Coordinate \a axis (0 x, 1 y, 2 z) of every id, relative to origin_. */
  inline const float*
  coordinates (int axis) const
  {
    return (xyz_.data() + static_cast<std::size_t> (axis) * size());
  }

  QueryCell
  locate (const float point[3]) const;

  void
  assignCells (const SearchPoints& points, double cell_size);

  double
  automaticCellSize (const SearchPoints& points) const;

  /** \brief Point-weighted mean number of points per occupied cell. */
  double
  meanOccupancy () const;

  const Column*
  findColumn (std::int64_t ix, std::int64_t iy) const;

  /** \brief Lower bound of the distance in cell units from the query to cell offset d
   * along an axis whose query position is f (0 for d = 0). */
  static inline double
  gap (std::int64_t d, double f, double slack);

  /** \brief The offsets [lo, hi] of the cells along an axis within budget (cell units)
   * of the query, as far as the range [-limit, limit] allows. */
  static inline void
  withinBudget (
      double f, double budget, std::int64_t limit, std::int64_t& lo, std::int64_t& hi);

  /** \brief The cell offsets [lo, hi] along z, within [-limit, limit], of the cells of
   * a column at lower-bound gaps gx and gy (cell units) from the query q that may hold
   * points at squared distances below sqr_bound. \return false when the whole column
   * lies beyond the bound. */
  inline bool
  columnCells (const QueryCell& q,
               double gx,
               double gy,
               float sqr_bound,
               std::int64_t limit,
               std::int64_t& lo,
               std::int64_t& hi) const;

  template <typename BestT>
  void
  scanRange (std::size_t begin,
             std::size_t end,
             const float point[3],
             BestT& best) const;

  /** \brief The cells iz0..iz1 (absolute) of column into best. */
  template <typename BestT>
  void
  scanColumn (const Column& column,
              std::int64_t iz0,
              std::int64_t iz1,
              const float point[3],
              BestT& best) const;

  /** \brief Rings of columns and cells of growing Chebyshev radius around the query's
   * cell. \return false if max_ring rings did not suffice (best is then incomplete). */
  template <typename BestT>
  bool
  searchRings (const float point[3], const QueryCell& cell, BestT& best) const;

  /** \brief Every occupied column in order of its lower bound (a heap): for far queries
   * and sparse regions. */
  template <typename BestT>
  void
  searchAllColumns (const float point[3], const QueryCell& cell, BestT& best) const;

  /** \brief Appends points at infinite squared distance until there are k. */
  void
  appendInfinite (const float query[3],
                  int k,
                  Indices& k_indices,
                  std::vector<float>& k_sqr_distances) const;

  float origin_[3]{0.0f, 0.0f, 0.0f}; ///< stored coordinates are input - origin_, exact
  double cell_size_{0.0};
  double inv_cell_size_{0.0};
  std::int64_t cell_min_[3]{0, 0, 0}; ///< bounding box of the occupied cells
  std::int64_t cell_max_[3]{0, 0, 0};
  /** \brief Every id's x, then every id's y, then every z: one buffer, so that the grid
   * of a cloud of some ten thousand points is one huge-page mapping, not three buffers
   * of 4 KiB pages. */
  fan_mesh::LargeVector<float> xyz_;
  fan_mesh::LargeVector<index_t> index_;       ///< cloud index of each id
  fan_mesh::LargeVector<std::int32_t> cell_z_; ///< iz of each cell, by column then iz
  fan_mesh::LargeVector<std::uint32_t>
      cell_start_; ///< first id of each cell; one past the end last
  fan_mesh::LargeVector<Column>
      table_; ///< hash table of the columns, power-of-two size
  int hash_shift_{64};
  std::size_t columns_{0};
};
} // namespace detail

/** \brief Exact k-nearest-neighbour and radius search for dense scans (near-constant
 * spacing) through a uniform grid of the points.
 *
 * Build: the finite points (of the cloud, or of the given indices) are sorted into
 * cubic cells by counting sort, O(n); a hash table over the occupied columns of cells
 * makes memory proportional to the points, whatever the extent of the cloud (huge
 * outliers, UTM-like coordinates). The cell side is chosen from the points so that a
 * cell holds about 36 points of a surface (setCellSize () overrides it). Coordinates
 * are stored relative to an origin chosen so that the subtraction is exact: distances
 * equal pcl::search::KdTree's to the bit for queries among the points.
 *
 * k-NN: cells are visited in rings of growing Chebyshev radius around the query's cell,
 * skipping cells whose lower-bound distance already exceeds the K-th best; the search
 * stops when the K-th best squared distance is at most the squared distance from the
 * query to the boundary of the visited block. Queries far outside the cells, or in
 * regions so sparse that a few rings do not suffice, visit all occupied columns in
 * order of their distance instead. The result equals a brute-force search.
 *
 * radiusSearch visits the cells that meet the ball (all occupied columns when that is
 * fewer).
 *
 * The contract of the project's searches is pcl::search::KdTree's
 * (pcl/fan_mesh/finite_points.h).
 */
template <typename PointT>
class UniformGrid : public detail::FinitePointSearch<PointT, UniformGrid<PointT>> {
public:
  using Ptr = shared_ptr<UniformGrid<PointT>>;
  using ConstPtr = shared_ptr<const UniformGrid<PointT>>;

  /** \param[in] sorted whether radiusSearch sorts its results (k-NN results always are)
   */
  explicit UniformGrid (bool sorted = true);

  ~UniformGrid() override = default;

  /** \brief Cell side; 0 (default) chooses it from the points. A cell side too small
   * for the extent of the cloud is raised (at most 2^29 cells along an axis). Rebuilds
   * the grid if an input is set. Negative or non-finite values are refused with a
   * PCL_ERROR. */
  void
  setCellSize (double cell_size);

  /** \brief The cell side asked for (0: automatic). */
  inline double
  getCellSize () const
  {
    return (cell_size_);
  }

  /** \brief The cell side of the current grid (0 without one). */
  inline double
  getEffectiveCellSize () const
  {
    return (grid_.cellSize());
  }

  /** \brief Number of finite points in the grid. */
  inline std::size_t
  size () const
  {
    return (grid_.size());
  }

private:
  using Base = detail::FinitePointSearch<PointT, UniformGrid<PointT>>;
  friend Base;
  using Base::indices_;
  using Base::input_;

  // The engine of FinitePointSearch: the grid's build (O(n)) and queries.
  inline void
  clearPoints ()
  {
    grid_.clear();
  }

  inline void
  buildFrom (const detail::SearchPoints& points)
  {
    grid_.build (points, cell_size_);
  }

  inline int
  nearestFinite (const float query[3],
                 int k,
                 Indices& k_indices,
                 std::vector<float>& k_sqr_distances) const
  {
    return (grid_.nearestK (
        query, k, std::numeric_limits<float>::infinity(), k_indices, k_sqr_distances));
  }

  inline int
  nearestWithin (const float query[3],
                 double,
                 float sqr_radius,
                 int max_nn,
                 Indices& k_indices,
                 std::vector<float>& k_sqr_distances) const
  {
    return (grid_.nearestK (query, max_nn, sqr_radius, k_indices, k_sqr_distances));
  }

  inline void
  collectWithin (const float query[3],
                 double,
                 float sqr_radius,
                 Indices& k_indices,
                 std::vector<float>& k_sqr_distances) const
  {
    grid_.collectRadius (query, sqr_radius, k_indices, k_sqr_distances);
  }

  detail::UniformGridIndex grid_;
  double cell_size_{0.0};
};
} // namespace search
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/search/impl/uniform_grid.hpp>
#endif
