/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The sorted-axis K-nearest-neighbour search of the Fan-Meshes paper (§3.3).
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/fan_mesh/finite_points.h>
#include <pcl/search/search.h>
#include <pcl/point_cloud.h>

#include <array>
#include <vector>

namespace pcl {
namespace search {
namespace detail {
/** \brief A finite point of a SortedAxis and its cloud index. */
using SortedAxisRecord = SearchPoint;

/** \brief Stable sort of records by coordinate xyz[axis], ascending (LSD radix sort:
 * O(n), several times faster than std::sort on millions of points); buffer is scratch.
 */
PCL_FAN_MESH_EXPORTS void
sortByCoordinate (SearchPoints& records, int axis, SearchPoints& buffer);
} // namespace detail

/** \brief K-nearest-neighbour and radius search over three tables of the points sorted
 * by x, y and z (Yan, Meng, Zha: "Fan-Meshes", §3.3).
 *
 * Build: every table holds all finite points (of the cloud, or of the given indices)
 * sorted by one coordinate, in structure-of-arrays layout (x, y, z, cloud index), plus
 * a bucket table that turns a coordinate into a rank in O(1) expected time. O(n) time
 * (radix sort), 51 bytes per point.
 *
 * Cost of an exact query: the points of one slab, which on a surface of n points grows
 * as sqrt (n) (a kd-tree's as log n): faster than FLANN on dense scans up to some 10^5
 * points, slower beyond (see bench_sorted_axis).
 *
 * Two k-NN modes:
 *  - Mode::exact (default): the query's rank is found in the table whose slab around
 * the query holds the fewest points; the table is scanned outward from that rank in
 * order of increasing gap along its axis until the squared gap reaches the current K-th
 * squared distance. The result equals a brute-force search (and pcl::search::KdTree).
 *  - Mode::paper: the paper's fixed window: the W ranks around the query's rank in each
 * of the three tables (at most 3W distinct points) are the candidates, the K closest of
 * them are returned. Approximate; its recall falls as the cloud grows (a window of
 * fixed rank width covers a shrinking slab), see setWindowSize ().
 *
 * radiusSearch is exact in both modes: it scans the slab [q - r, q + r] of the table
 * whose slab holds the fewest points.
 *
 * The contract of the project's searches is pcl::search::KdTree's
 * (pcl/fan_mesh/finite_points.h).
 */
template <typename PointT>
class SortedAxis : public detail::FinitePointSearch<PointT, SortedAxis<PointT>> {
public:
  using Ptr = shared_ptr<SortedAxis<PointT>>;
  using ConstPtr = shared_ptr<const SortedAxis<PointT>>;

  /** \brief How nearestKSearch picks its candidates. */
  enum class Mode {
    exact, ///< provably exact: the window grows until no closer point can exist
    paper  ///< the paper's fixed window of W ranks in each table: approximate
  };

  /** \brief Default window W of the paper mode, measured with bench_sorted_axis: recall
   * ≥ 0.998 for k ≤ 16 on the 48k-point horse and a 50k-point torus scan (W = 512: 0.96
   * at k = 8, 0.83 at k = 16). The W needed grows as the square root of the cloud size.
   */
  static constexpr int default_window_size = 1024;

  /** \param[in] sorted whether radiusSearch sorts its results (k-NN results always are)
   */
  explicit SortedAxis (bool sorted = true);

  ~SortedAxis() override = default;

  /** \brief Choose exact (default) or the paper's fixed-window k-NN. */
  inline void
  setMode (Mode mode)
  {
    mode_ = mode;
  }

  inline Mode
  getMode () const
  {
    return (mode_);
  }

  /** \brief Window W of Mode::paper: the W ranks around the query in each table
   * (W/2 below, W - W/2 above). Values < 1 are refused with a PCL_ERROR. */
  void
  setWindowSize (int window_size);

  inline int
  getWindowSize () const
  {
    return (window_size_);
  }

  /** \brief Number of finite points in the tables. */
  inline std::size_t
  size () const
  {
    return (tables_[0].index.size());
  }

  /** \brief Median nearest-neighbour distance of a sample of the points (0 if < 2). */
  inline float
  getSpacingEstimate () const
  {
    return (spacing_);
  }

private:
  using Base = detail::FinitePointSearch<PointT, SortedAxis<PointT>>;
  friend Base;

  // The engine of FinitePointSearch (see there).
  void
  clearPoints ();

  /** \brief The three sorted tables over the points, O(n) (radix sort). */
  void
  buildFrom (detail::SearchPoints& points);

  int
  nearestFinite (const float query[3],
                 int k,
                 Indices& k_indices,
                 std::vector<float>& k_sqr_distances) const;

  /** \brief An exact k-NN bounded by the radius, in either mode. */
  int
  nearestWithin (const float query[3],
                 double radius,
                 float sqr_radius,
                 int max_nn,
                 Indices& k_indices,
                 std::vector<float>& k_sqr_distances) const;

  /** \brief The slab [q - radius, q + radius] of the table where it holds fewest
   * points, in table order. */
  void
  collectWithin (const float query[3],
                 double radius,
                 float sqr_radius,
                 Indices& k_indices,
                 std::vector<float>& k_sqr_distances) const;

  /** \brief The points sorted by one coordinate (the table's axis), with a bucket index
   * over that coordinate: bucket_start[b] is the first rank whose bucket is ≥ b. */
  struct AxisTable {
    std::array<std::vector<float>, 3> coord; ///< x, y, z in the table's order
    Indices index;                           ///< cloud index of each rank
    std::vector<uindex_t> bucket_start;
    float origin{0.0f};
    float inv_bucket_width{0.0f};
  };

  /** \brief Table axis from the finite points, sorted by that axis. */
  void
  buildTable (int axis, const detail::SearchPoints& sorted);

  void
  estimateSpacing ();

  std::size_t
  bucketOf (const AxisTable& table, float value) const;

  /** \brief First rank of the axis's table whose coordinate is ≥ value. */
  std::size_t
  rankOf (int axis, float value) const;

  /** \brief Upper estimate of the number of points with coordinate axis in [lo, hi]. */
  std::size_t
  slabPopulation (int axis, float lo, float hi) const;

  /** \brief The axis whose slab [q - half_width, q + half_width] holds fewest points.
   */
  int
  chooseAxis (const float query[3], float half_width) const;

  /** \brief Run scan (best) on a k-best container (detail::SortedBest or BufferedBest
   * by k) accepting squared distances below sqr_bound; write its ids, mapped through
   * id_to_index unless null, to the outputs. \return the number of neighbours */
  template <typename ScanT>
  int
  keepBest (int k,
            float sqr_bound,
            const index_t* id_to_index,
            Indices& k_indices,
            std::vector<float>& k_sqr_distances,
            const ScanT& scan) const;

  /** \brief Exact k-NN: scan the axis's table outward from the query's rank; ids are
   * ranks in that table. */
  template <typename BestT>
  void
  scanOutward (const float query[3], int axis, BestT& best) const;

  /** \brief The paper's fixed window in each of the three tables; ids are cloud
   * indices. */
  template <typename BestT>
  void
  scanWindows (const float query[3], BestT& best) const;

  std::array<AxisTable, 3> tables_;
  float spacing_{0.0f};
  Mode mode_{Mode::exact};
  int window_size_{default_window_size};
};
} // namespace search
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/search/impl/sorted_axis.hpp>
#endif
