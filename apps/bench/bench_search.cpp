/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * bench_search — exact k-NN searches on scan-like clouds: FLANN (pcl::search::KdTree),
 * PCL's octree search (pcl::search::Octree, resolution 2 h), nanoflann (when its header
 * is installed), pcl::search::SortedAxis (exact mode) and pcl::search::UniformGrid.
 * Build time and time per k-NN query; every time is the median of -reps interleaved
 * repetitions, one thread. Also counts the queries whose distances differ from FLANN's
 * (all searches are exact).
 *
 *   bench_search [-sizes 50000,500000,3000000] [-reps 3] [-queries 100000|all] [-views
 * 8]
 */

#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/octree.h>
#include <pcl/search/sorted_axis.h>
#include <pcl/search/uniform_grid.h>
#include <pcl/point_types.h>

#include "eval/run_timing.h"
#include "eval/scan_simulator.h"
#include "support/tool_options.h"

#if defined(FAN_MESH_HAVE_NANOFLANN)
#include <nanoflann.hpp>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Point = pcl::PointXYZ;
using Cloud = pcl::PointCloud<Point>;
using Search = pcl::search::Search<Point>;
using Clock = std::chrono::steady_clock;

double
secondsSince (Clock::time_point start)
{
  return std::chrono::duration<double> (Clock::now() - start).count();
}

#if defined(FAN_MESH_HAVE_NANOFLANN)
/** \brief nanoflann's kd-tree (its public API, default leaf size 10) behind the k-NN
 * part of pcl::search::Search, so that it is timed as the others are. */
class Nanoflann : public Search {
public:
  using Search::nearestKSearch;
  using Search::radiusSearch;

  Nanoflann() : Search ("nanoflann", true) {}

  void
  setInputCloud (const PointCloudConstPtr& cloud,
                 const pcl::IndicesConstPtr& indices = pcl::IndicesConstPtr()) override
  {
    input_ = cloud;
    indices_ = indices;
    adaptor_.cloud = cloud.get();
    tree_.reset (
        new Tree (3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams (10)));
  }

  int
  nearestKSearch (const Point& point,
                  int k,
                  pcl::Indices& k_indices,
                  std::vector<float>& k_sqr_distances) const override
  {
    k_indices.resize (k);
    k_sqr_distances.resize (k);
    const float query[3] = {point.x, point.y, point.z};
    const auto found =
        tree_->knnSearch (query,
                          k,
                          reinterpret_cast<std::uint32_t*> (k_indices.data()),
                          k_sqr_distances.data());
    k_indices.resize (found);
    k_sqr_distances.resize (found);
    return static_cast<int> (found);
  }

  int
  radiusSearch (const Point&,
                double,
                pcl::Indices& k_indices,
                std::vector<float>& k_sqr_distances,
                unsigned int = 0) const override
  {
    k_indices.clear(); // not benchmarked
    k_sqr_distances.clear();
    return 0;
  }

private:
  struct Adaptor {
    const Cloud* cloud = nullptr;
    std::size_t
    kdtree_get_point_count () const
    {
      return cloud->size();
    }
    float
    kdtree_get_pt (std::size_t i, std::size_t d) const
    {
      return (*cloud)[i].data[d];
    }
    template <class Box>
    bool
    kdtree_get_bbox (Box&) const
    {
      return false;
    }
  };
  using Tree =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>,
                                          Adaptor,
                                          3,
                                          std::uint32_t>;
  static_assert (sizeof (pcl::index_t) == sizeof (std::uint32_t), "index_t is 32-bit");
  Adaptor adaptor_;
  std::unique_ptr<Tree> tree_;
};
#endif

struct Options {
  std::vector<std::size_t> sizes{50000, 500000, 3000000};
  std::vector<int> ks{8, 16};
  int reps = 3;
  std::size_t queries = 100000; // 0: all points
  int views = 8;
};

/** \brief Median NN distance of 1001 cloud points (FLANN). */
double
spacing (const Cloud::ConstPtr& cloud)
{
  pcl::search::KdTree<Point> tree;
  tree.setInputCloud (cloud);
  std::vector<double> nearest;
  pcl::Indices k_indices;
  std::vector<float> k_sqr_distances;
  for (std::size_t s = 0; s < 1001; ++s) {
    tree.nearestKSearch (static_cast<pcl::index_t> (s * (cloud->size() - 1) / 1000),
                         2,
                         k_indices,
                         k_sqr_distances);
    nearest.push_back (std::sqrt (k_sqr_distances[1]));
  }
  return fan_mesh_tools::median (nearest);
}

struct Row {
  std::size_t points, queries;
  std::vector<double> build;                        // per search
  std::vector<std::vector<double>> query;           // per k, per search
  std::vector<std::vector<std::size_t>> mismatches; // per k, per search
};

Row
benchmark (const Cloud::ConstPtr& cloud,
           const std::vector<Search*>& searches,
           const Options& options)
{
  Row row;
  row.points = cloud->size();
  std::vector<std::vector<double>> builds (searches.size());
  for (int r = 0; r < options.reps;
       ++r) // interleaved: load from other processes hits all alike
    for (std::size_t s = 0; s < searches.size(); ++s) {
      const auto start = Clock::now();
      searches[s]->setInputCloud (cloud);
      builds[s].push_back (secondsSince (start));
    }
  for (const auto& b : builds)
    row.build.push_back (fan_mesh_tools::median (b));

  pcl::Indices queries (cloud->size());
  std::iota (queries.begin(), queries.end(), 0);
  std::mt19937 rng (42);
  std::shuffle (queries.begin(), queries.end(), rng);
  if (options.queries != 0 && options.queries < queries.size())
    queries.resize (options.queries);
  row.queries = queries.size();

  pcl::Indices k_indices;
  std::vector<float> k_sqr_distances;
  for (const int k : options.ks) {
    std::vector<std::vector<double>> times (searches.size());
    std::size_t checksum = 0;
    for (int r = 0; r < options.reps; ++r)
      for (std::size_t s = 0; s < searches.size(); ++s) {
        const auto start = Clock::now();
        for (const auto q : queries)
          checksum +=
              searches[s]->nearestKSearch ((*cloud)[q], k, k_indices, k_sqr_distances) +
              k_indices.back();
        times[s].push_back (secondsSince (start) /
                            static_cast<double> (queries.size()));
      }
    if (checksum == 0)
      std::printf (" ");
    std::vector<double> medians;
    for (const auto& t : times)
      medians.push_back (fan_mesh_tools::median (t));
    row.query.push_back (medians);
    // Exactness: the sorted distances of every query equal FLANN's (searches[0]).
    std::vector<std::size_t> mismatches (searches.size(), 0);
    pcl::Indices ref_i;
    std::vector<float> ref_d;
    for (const auto q : queries) {
      searches[0]->nearestKSearch ((*cloud)[q], k, ref_i, ref_d);
      for (std::size_t s = 1; s < searches.size(); ++s) {
        searches[s]->nearestKSearch ((*cloud)[q], k, k_indices, k_sqr_distances);
        bool same = k_sqr_distances.size() == ref_d.size();
        for (std::size_t i = 0; same && i < ref_d.size(); ++i)
          same = std::abs (k_sqr_distances[i] - ref_d[i]) <= 1e-5f * ref_d[i];
        mismatches[s] += !same;
      }
    }
    row.mismatches.push_back (mismatches);
    pcl::console::print_info ("  %zu points, k = %d done\n", row.points, k);
  }
  return row;
}

void
printTable (const std::vector<Row>& rows,
            const std::vector<std::string>& names,
            const Options& options)
{
  std::printf ("\n| points | queries | search | build ms |");
  for (const int k : options.ks)
    std::printf (" k=%d µs/query | k=%d vs FLANN | k=%d ≠ FLANN |", k, k, k);
  std::printf ("\n|---:|---:|---|---:|");
  for (std::size_t i = 0; i < options.ks.size(); ++i)
    std::printf ("---:|---:|---:|");
  for (const Row& row : rows)
    for (std::size_t s = 0; s < names.size(); ++s) {
      std::printf ("\n| %zu | %zu | %s | %.1f |",
                   row.points,
                   row.queries,
                   names[s].c_str(),
                   1e3 * row.build[s]);
      for (std::size_t i = 0; i < options.ks.size(); ++i)
        std::printf (" %.3f | %.2f× faster | %zu |",
                     1e6 * row.query[i][s],
                     row.query[i][0] / row.query[i][s],
                     row.mismatches[i][s]);
    }
  std::printf ("\n");
}

void
printHelp (const char* program)
{
  std::printf ("Usage: %s [-sizes 50000,500000,3000000] [-reps 3] [-queries "
               "100000|all] [-views 8] [-h, --help]\n",
               program);
}

} // namespace

int
main (int argc, char** argv)
{
  Options options;
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.list ("-sizes", options.sizes)
      .numberOr ("-queries", options.queries, "all", std::size_t (0))
      .number ("-reps", options.reps)
      .number ("-views", options.views);
  if (const std::optional<int> exit_code = line.read())
    return (*exit_code);
  if (options.reps < 1 || options.views < 1 || options.sizes.empty() ||
      std::any_of (options.sizes.cbegin(), options.sizes.cend(), [] (std::size_t n) {
        return n < 100 || n > 100000000;
      })) {
    pcl::console::print_error (
        "Bad options: reps and views must be ≥ 1, sizes in [100, 1e8].\n");
    return EXIT_FAILURE;
  }

  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  const auto views = fan_mesh_tools::viewsAround (*torus, options.views);
  std::vector<Row> rows;
  std::vector<std::string> names;
  for (const std::size_t size : options.sizes) {
    const Cloud::Ptr cloud (
        new Cloud (fan_mesh_tools::scanToSize (*torus, views, size)));
    const double h = spacing (cloud);
    pcl::console::print_highlight (
        "Scan of a torus (R = 1, r = 0.35), %d views: %zu points, spacing %.3g\n",
        options.views,
        cloud->size(),
        h);
    pcl::search::KdTree<Point> flann;
    pcl::search::Octree<Point> octree (2.0 * h);
    pcl::search::SortedAxis<Point> sorted_axis;
    pcl::search::UniformGrid<Point> grid;
    std::vector<Search*> searches{&flann, &octree};
    names = {"FLANN KdTree", "PCL Octree (2 h)"};
#if defined(FAN_MESH_HAVE_NANOFLANN)
    Nanoflann nano;
    searches.push_back (&nano);
    names.push_back ("nanoflann");
#endif
    searches.push_back (&sorted_axis);
    names.push_back ("SortedAxis");
    searches.push_back (&grid);
    names.push_back ("UniformGrid");
    rows.push_back (benchmark (cloud, searches, options));
  }
  std::printf ("\nQueries: %s cloud points (seed 42), random order; median of %d "
               "repetitions; one thread.\n"
               "≠ FLANN: queries whose sorted squared distances differ from FLANN's by "
               "more than 1e-5 (relative).\n",
               options.queries == 0 ? "all"
                                    : ("a fixed random subset of min (n, " +
                                       std::to_string (options.queries) + ")")
                                          .c_str(),
               options.reps);
  printTable (rows, names, options);
  return EXIT_SUCCESS;
}
