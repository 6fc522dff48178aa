/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * bench_sorted_axis — the paper's sorted-axis k-NN search (pcl::search::SortedAxis)
 * against FLANN (pcl::search::KdTree) on scan-like clouds: build time, time per k-NN
 * query, recall of the paper's fixed window. Prints Markdown tables; every time is the
 * median of -reps repetitions.
 *
 *   bench_sorted_axis [cloud.pcd|cloud.ply] [-sizes 50000,500000,3000000] [-reps 3]
 *                     [-queries 100000|all] [-order random|cloud]
 *                     [-windows 128,256,512,1024,2048] [-views 8]
 */

#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/sorted_axis.h>
#include <pcl/point_types.h>

#include "eval/run_timing.h"
#include "eval/scan_simulator.h"
#include "io/mesh_io.h"
#include "support/tool_options.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Clock = std::chrono::steady_clock;

struct Options {
  std::vector<std::size_t> sizes{50000, 500000, 3000000};
  std::vector<int> windows{128, 256, 512, 1024, 2048};
  std::vector<int> ks{8, 16};
  int reps = 3;
  std::size_t queries = 100000; // 0: all points
  bool cloud_order =
      false; // queries in ascending cloud index (a reconstruction's walk)
  int views = 8;
  std::string input;
};

double
secondsSince (Clock::time_point start)
{
  return std::chrono::duration<double> (Clock::now() - start).count();
}

using Search = pcl::search::Search<pcl::PointXYZ>;

/** \brief Median seconds of building each search over cloud. Repetitions are
 * interleaved (A, B, A, B, ...) so that load from other processes on the machine hits
 * all alike. */
std::vector<double>
timeBuilds (const std::vector<Search*>& searches,
            const Cloud::ConstPtr& cloud,
            int reps)
{
  std::vector<std::vector<double>> times (searches.size());
  for (int r = 0; r < reps; ++r)
    for (std::size_t s = 0; s < searches.size(); ++s) {
      const auto start = Clock::now();
      searches[s]->setInputCloud (cloud);
      times[s].push_back (secondsSince (start));
    }
  std::vector<double> medians;
  for (const auto& t : times)
    medians.push_back (fan_mesh_tools::median (t));
  return medians;
}

/** \brief Median seconds per k-NN query of each search over the queries (cloud
 * indices), repetitions interleaved as in timeBuilds. */
std::vector<double>
timeQueries (const std::vector<const Search*>& searches,
             const pcl::Indices& queries,
             int k,
             int reps)
{
  pcl::Indices k_indices;
  std::vector<float> k_sqr_distances;
  std::vector<std::vector<double>> times (searches.size());
  std::size_t checksum = 0;
  for (int r = 0; r < reps; ++r)
    for (std::size_t s = 0; s < searches.size(); ++s) {
      const auto start = Clock::now();
      for (const auto q : queries)
        checksum += searches[s]->nearestKSearch (q, k, k_indices, k_sqr_distances) +
                    k_indices.back();
      times[s].push_back (secondsSince (start) / static_cast<double> (queries.size()));
    }
  if (checksum == 0) // keeps the loop observable
    std::printf (" ");
  std::vector<double> medians;
  for (const auto& t : times)
    medians.push_back (fan_mesh_tools::median (t));
  return medians;
}

/** \brief Truth for recall: per query, the k-th smallest squared distance (exact
 * search). */
std::vector<float>
kthDistances (const pcl::search::Search<pcl::PointXYZ>& exact,
              const pcl::Indices& queries,
              int k)
{
  std::vector<float> kth (queries.size());
  pcl::Indices k_indices;
  std::vector<float> k_sqr_distances;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    exact.nearestKSearch (queries[i], k, k_indices, k_sqr_distances);
    kth[i] = k_sqr_distances.back();
  }
  return kth;
}

/** \brief Share of returned neighbours that are true k nearest (ties at the k-th
 * distance count). */
double
recall (const pcl::search::Search<pcl::PointXYZ>& search,
        const pcl::Indices& queries,
        int k,
        const std::vector<float>& kth)
{
  pcl::Indices k_indices;
  std::vector<float> k_sqr_distances;
  std::size_t hits = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    search.nearestKSearch (queries[i], k, k_indices, k_sqr_distances);
    hits += std::count_if (k_sqr_distances.cbegin(),
                           k_sqr_distances.cend(),
                           [&] (float d) { return d <= kth[i]; });
  }
  return static_cast<double> (hits) / (static_cast<double> (queries.size()) * k);
}

/** \brief count (0: all) cloud indices drawn without repetition, in random or ascending
 * order. */
pcl::Indices
pickQueries (std::size_t n, std::size_t count, bool cloud_order)
{
  pcl::Indices all (n);
  std::iota (all.begin(), all.end(), 0);
  std::mt19937 rng (42);
  std::shuffle (all.begin(), all.end(), rng);
  if (count != 0 && count < n)
    all.resize (count);
  if (cloud_order)
    std::sort (all.begin(), all.end());
  return all;
}

struct Row {
  std::size_t points, queries;
  double build_flann, build_sa;
  std::vector<double> query_flann, query_sa, recall_sa;       // per k
  std::vector<std::vector<double>> ratio_paper, recall_paper; // per k, per window
};

Row
benchmark (const Cloud::ConstPtr& cloud, const Options& options)
{
  using Mode = pcl::search::SortedAxis<pcl::PointXYZ>::Mode;
  Row row;
  row.points = cloud->size();
  pcl::search::KdTree<pcl::PointXYZ> flann;
  pcl::search::SortedAxis<pcl::PointXYZ> sorted_axis;
  const std::vector<double> builds =
      timeBuilds ({&flann, &sorted_axis}, cloud, options.reps);
  row.build_flann = builds[0];
  row.build_sa = builds[1];
  const pcl::Indices queries =
      pickQueries (cloud->size(), options.queries, options.cloud_order);
  row.queries = queries.size();
  for (const int k : options.ks) {
    sorted_axis.setMode (Mode::exact);
    const std::vector<double> times =
        timeQueries ({&flann, &sorted_axis}, queries, k, options.reps);
    row.query_flann.push_back (times[0]);
    row.query_sa.push_back (times[1]);
    const std::vector<float> kth = kthDistances (flann, queries, k);
    row.recall_sa.push_back (recall (sorted_axis, queries, k, kth));
    std::vector<double> ratios, recalls;
    sorted_axis.setMode (Mode::paper);
    for (const int w : options.windows) {
      sorted_axis.setWindowSize (w);
      const std::vector<double> paper =
          timeQueries ({&flann, &sorted_axis}, queries, k, options.reps);
      ratios.push_back (paper[1] / paper[0]);
      recalls.push_back (recall (sorted_axis, queries, k, kth));
    }
    row.ratio_paper.push_back (ratios);
    row.recall_paper.push_back (recalls);
    pcl::console::print_info ("  %zu points, k = %d done\n", row.points, k);
  }
  return row;
}

void
printTables (const std::vector<Row>& rows, const Options& options)
{
  std::printf ("\n| points | queries | build FLANN ms | build SortedAxis ms | ratio |");
  for (const int k : options.ks)
    std::printf (" k=%d FLANN µs | k=%d exact µs | ratio | recall |", k, k);
  std::printf ("\n|---:|---:|---:|---:|---:|");
  for (std::size_t i = 0; i < options.ks.size(); ++i)
    std::printf ("---:|---:|---:|---:|");
  for (const Row& row : rows) {
    std::printf ("\n| %zu | %zu | %.1f | %.1f | %.2f |",
                 row.points,
                 row.queries,
                 1e3 * row.build_flann,
                 1e3 * row.build_sa,
                 row.build_sa / row.build_flann);
    for (std::size_t i = 0; i < options.ks.size(); ++i)
      std::printf (" %.2f | %.2f | %.2f | %.4f |",
                   1e6 * row.query_flann[i],
                   1e6 * row.query_sa[i],
                   row.query_sa[i] / row.query_flann[i],
                   row.recall_sa[i]);
  }
  std::printf ("\n\nPaper mode (fixed window W in each table): time per query as a "
               "ratio to FLANN's "
               "(measured alongside), recall\n");
  std::printf ("\n| points | k |");
  for (const int w : options.windows)
    std::printf (" W=%d |", w);
  std::printf ("\n|---:|---:|");
  for (std::size_t i = 0; i < options.windows.size(); ++i)
    std::printf ("---|");
  for (const Row& row : rows)
    for (std::size_t i = 0; i < options.ks.size(); ++i) {
      std::printf ("\n| %zu | %d |", row.points, options.ks[i]);
      for (std::size_t j = 0; j < options.windows.size(); ++j)
        std::printf (" ×%.2f, %.4f |", row.ratio_paper[i][j], row.recall_paper[i][j]);
    }
  std::printf ("\n");
}

void
printHelp (const char* program)
{
  std::printf (
      "Usage: %s [cloud.pcd|cloud.ply] [options]\n"
      "  -sizes a,b,c     scan-like torus clouds of about these sizes (default "
      "50000,500000,3000000)\n"
      "  -reps n          repetitions, the median is reported (default 3, at least 1)\n"
      "  -queries n|all   fixed random subset of n cloud points as queries (default "
      "100000)\n"
      "  -order o         random (default): queries in random order; cloud: ascending "
      "index\n"
      "  -windows a,b     paper-mode windows W (default 128,256,512,1024,2048)\n"
      "  -views n         scanner views around the torus (default 8)\n"
      "  -h, --help       this help\n"
      "With a cloud file, that cloud is measured instead of the generated ones.\n",
      program);
}

/** \brief Reads the command line into \a options. \return nothing when the program goes
 * on, else its exit code */
std::optional<int>
parseOptions (int argc, char** argv, Options& options)
{
  std::string order = "random";
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.positionals (0, 1, "")
      .list ("-sizes", options.sizes)
      .list ("-windows", options.windows)
      .numberOr ("-queries", options.queries, "all", std::size_t (0))
      .text ("-order", order)
      .number ("-reps", options.reps)
      .number ("-views", options.views);
  if (const std::optional<int> exit_code = line.read())
    return (exit_code);
  if (order != "random" && order != "cloud") {
    pcl::console::print_error ("error: -order must be random or cloud, not '%s'\n",
                               order.c_str());
    return (EXIT_FAILURE);
  }
  options.cloud_order = order == "cloud";
  if (!line.arguments().empty())
    options.input = line.arguments().front();
  if (options.reps < 1 || options.views < 1 || options.sizes.empty() ||
      options.windows.empty() ||
      std::any_of (options.windows.cbegin(),
                   options.windows.cend(),
                   [] (int w) { return w < 1; }) ||
      std::any_of (options.sizes.cbegin(), options.sizes.cend(), [] (std::size_t n) {
        return n < 100 || n > 100000000;
      })) {
    pcl::console::print_error (
        "Bad options: reps, views and windows must be ≥ 1, sizes in [100, 1e8].\n");
    return (EXIT_FAILURE);
  }
  return (std::nullopt);
}

} // namespace

int
main (int argc, char** argv)
{
  Options options;
  if (const std::optional<int> exit_code = parseOptions (argc, argv, options))
    return (*exit_code);

  std::vector<Row> rows;
  if (!options.input.empty()) {
    Cloud::Ptr cloud (new Cloud);
    std::string error;
    if (!fan_mesh_tools::loadCloud (options.input, *cloud, error) || cloud->empty()) {
      pcl::console::print_error (
          "error: %s\n",
          error.empty() ? ("'" + options.input + "' holds no points").c_str()
                        : error.c_str());
      return EXIT_FAILURE;
    }
    pcl::console::print_highlight (
        "Cloud %s: %zu points\n", options.input.c_str(), cloud->size());
    rows.push_back (benchmark (cloud, options));
  }
  else {
    const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
    const auto views = fan_mesh_tools::viewsAround (*torus, options.views);
    for (const std::size_t size : options.sizes) {
      const auto start = Clock::now();
      Cloud::Ptr cloud (new Cloud (fan_mesh_tools::scanToSize (*torus, views, size)));
      pcl::console::print_highlight (
          "Scan of a torus (R = 1, r = 0.35), %d views: %zu points [%.1f s]\n",
          options.views,
          cloud->size(),
          secondsSince (start));
      rows.push_back (benchmark (cloud, options));
    }
  }
  std::printf ("\nQueries: %s cloud points (column queries; seed 42), in %s order; "
               "median of %d repetitions; one thread.\n",
               options.queries == 0 ? "all"
                                    : ("a fixed random subset of min (n, " +
                                       std::to_string (options.queries) + ")")
                                          .c_str(),
               options.cloud_order ? "ascending index" : "random",
               options.reps);
  printTables (rows, options);
  return EXIT_SUCCESS;
}
