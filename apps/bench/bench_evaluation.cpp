/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * bench_evaluation: the evaluation layer's hand-written spatial structures against the
 * libraries' own, side by side in one run, on torus scans (6 views) and a
 * FanMeshReconstruction mesh of one: meanSpacing (CellItemIndex) against the mean
 * nearest-neighbour distance through pcl::search::KdTree (FLANN); TriangleDistance
 * against vtkStaticCellLocator::FindClosestPoint; MeshRayCaster against
 * vtkStaticCellLocator::IntersectWithLine. Build time, query time (1 and 2 threads
 * where the structure allows it), heap held by the built structure, and the agreement
 * of the results. Times are medians of -runs runs after an untimed one (the queries' in
 * interleaved rounds); no file I/O.
 */

#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/fan_mesh.h>

#include <vtkCellArray.h>
#include <vtkGenericCell.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkSMPTools.h>
#include <vtkStaticCellLocator.h>

#include "eval/mesh_metrics.h"
#include "eval/mesh_ray_caster.h"
#include "eval/run_timing.h"
#include "eval/scan_simulator.h"
#include "support/tool_options.h"
#include <malloc.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/** One line of the table, its cells already formatted. */
struct Row {
  std::string data, method, build, query_1, query_2, heap, result, agreement;
};

std::string
format (const char* pattern, double a, double b = 0.0)
{
  char text[96];
  std::snprintf (text, sizeof (text), pattern, a, b);
  return (text);
}

/** What was timed of a structure built on one thread and queried on one and two: the
 * seconds of the build and of the queries, the MB the built structure holds. */
struct Timing {
  double build, query_1, query_2, heap;
};

/** The row of a structure timed as \a timing says. */
Row
threadedRow (const std::string& data,
             const std::string& method,
             const Timing& timing,
             const std::string& result,
             const std::string& agreement = "reference")
{
  return {data,
          method,
          format ("%.3f (serial)", timing.build),
          format ("%.3f", timing.query_1),
          format ("%.3f", timing.query_2),
          format ("%.1f", timing.heap),
          result,
          agreement};
}

/** Bytes the main arena and the mmapped blocks hold (MB). Built structures are measured
 * on one thread. */
double
heapMB ()
{
  const struct mallinfo2 m = mallinfo2();
  return (static_cast<double> (m.uordblks + m.hblkhd) / 1e6);
}

void
setThreads (int threads)
{
#ifdef _OPENMP
  omp_set_num_threads (threads);
#endif
  vtkSMPTools::Initialize (threads);
}

/** A timed job and the threads it runs in (OpenMP's and vtkSMPTools'). */
struct Job {
  int threads;
  std::function<void()> run;
};

/** Each job's median seconds over \a runs rounds of all jobs in turn (a shared
 * machine's drift falls on all alike), after an untimed round (the first touch of the
 * results' memory). */
std::vector<double>
interleaved (int runs, const std::vector<Job>& jobs)
{
  std::vector<std::vector<double>> times (jobs.size());
  for (int r = 0; r <= runs; ++r)
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      setThreads (jobs[j].threads);
      const double seconds = fan_mesh_tools::secondsOf (jobs[j].run);
      if (r > 0)
        times[j].push_back (seconds);
    }
  std::vector<double> medians;
  for (const std::vector<double>& t : times)
    medians.push_back (fan_mesh_tools::median (t));
  return (medians);
}

/** Median seconds of \a runs builds into \a out (\a make returns the structure), and
 * the heap the last one holds. An untimed build first: the timed ones reuse memory a
 * build freed (no first touch of fresh pages). */
template <typename Holder, typename Make>
double
timedBuild (int runs, Holder& out, double& heap_mb, Make make)
{
  std::vector<double> times;
  out = make();
  for (int r = 0; r < runs; ++r) {
    out = Holder();
    const double before = heapMB();
    times.push_back (fan_mesh_tools::secondsOf ([&] { out = make(); }));
    heap_mb = heapMB() - before;
  }
  return (fan_mesh_tools::median (times));
}

/** Mean distance of each point to its nearest other point, through FLANN (OpenMP's
 * threads; its queries are const). */
double
kdTreeSpacing (const pcl::search::KdTree<pcl::PointXYZ>& tree, const Cloud& cloud)
{
  const long long n = static_cast<long long> (cloud.size());
  std::vector<double> nearest (cloud.size(), 0.0);
#pragma omp parallel
  {
    pcl::Indices found;
    std::vector<float> squared;
#pragma omp for schedule(dynamic, 4096)
    for (long long i = 0; i < n; ++i)
      if (tree.nearestKSearch (cloud[i], 2, found, squared) ==
          2) // the point itself, or a duplicate
        nearest[i] =
            std::sqrt (static_cast<double> (found[0] == i ? squared[1] : squared[0]));
  }
  return (std::accumulate (nearest.begin(), nearest.end(), 0.0) /
          static_cast<double> (n));
}

void
compareSpacing (const Cloud::ConstPtr& cloud, int runs, std::vector<Row>& rows)
{
  double grid_h = 0.0, tree_h = 0.0, heap = 0.0;
  std::unique_ptr<pcl::search::KdTree<pcl::PointXYZ>> tree;
  setThreads (1);
  const double build = timedBuild (runs, tree, heap, [&] {
    auto made = std::make_unique<pcl::search::KdTree<pcl::PointXYZ>>();
    made->setInputCloud (cloud);
    return (made);
  });
  const auto grid = [&] { grid_h = fan_mesh_tools::meanSpacing (*cloud); };
  const auto flann = [&] { tree_h = kdTreeSpacing (*tree, *cloud); };
  const std::vector<double> t =
      interleaved (runs, {{1, grid}, {1, flann}, {2, grid}, {2, flann}});
  const std::string data = std::to_string (cloud->size()) + " scan points";
  rows.push_back ({data,
                   "CellItemIndex (meanSpacing)",
                   "in the queries",
                   format ("%.3f", t[0]),
                   format ("%.3f", t[2]),
                   "transient",
                   format ("h = %.6g", grid_h),
                   "reference"});
  rows.push_back (
      threadedRow (data,
                   "pcl::search::KdTree (FLANN), k = 2",
                   {build, t[1], t[3], heap},
                   format ("h = %.6g", tree_h),
                   format ("rel. diff %.1e", std::abs (tree_h - grid_h) / grid_h)));
}

/** The soup as VTK's triangles, with its cells built. */
vtkSmartPointer<vtkPolyData>
toPolyData (const fan_mesh_tools::TriangleSoup& soup)
{
  vtkNew<vtkPoints> points; // float, as the soup's
  points->SetNumberOfPoints (static_cast<vtkIdType> (soup.vertices.size()));
  for (std::size_t i = 0; i < soup.vertices.size(); ++i)
    points->SetPoint (static_cast<vtkIdType> (i),
                      soup.vertices[i].x(),
                      soup.vertices[i].y(),
                      soup.vertices[i].z());
  vtkNew<vtkCellArray> triangles;
  triangles->AllocateExact (static_cast<vtkIdType> (soup.triangles.size()),
                            3 * static_cast<vtkIdType> (soup.triangles.size()));
  for (const fan_mesh_tools::Triangle& t : soup.triangles)
    triangles->InsertNextCell ({vtkIdType (t[0]), vtkIdType (t[1]), vtkIdType (t[2])});
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints (points);
  poly->SetPolys (triangles);
  poly->BuildCells();
  return (poly);
}

/** The machine's load averages (1, 5, 15 minutes): other work sharing its cores. */
std::string
loadAverage ()
{
  std::string one, five, fifteen;
  std::ifstream ("/proc/loadavg") >> one >> five >> fifteen;
  return (one + " " + five + " " + fifteen);
}

void
printHelp (const char* program)
{
  std::printf ("usage: %s [-points N (200000)] [-runs R (5)] [-h, --help]\n"
               "Scans a torus from 6 views to N and 5 N points; compares meanSpacing "
               "(CellItemIndex) with FLANN on both,\n"
               "and on a FanMeshReconstruction mesh of the N-point scan "
               "TriangleDistance and MeshRayCaster with\n"
               "vtkStaticCellLocator (N jittered surface samples, N rays from one view "
               "point). Times: median of R runs.\n",
               program);
}
} // namespace

int
main (int argc, char** argv)
{
  int runs = 5;
  std::size_t points = 200000;
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.number ("-runs", runs).number ("-points", points);
  if (const std::optional<int> exit_code = line.read())
    return (*exit_code);
  if (runs < 1 || points < 1000 || points > 20000000)
    return (
        std::fprintf (stderr,
                      "error: -runs needs at least 1, -points from 1000 to 20000000\n"),
        1);
  pcl::console::setVerbosityLevel (pcl::console::L_ERROR);
  const std::string load_before = loadAverage();
  const auto torus = fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
  const auto views = fan_mesh_tools::viewsAround (*torus, 6);
  const Cloud::ConstPtr small (
      new Cloud (fan_mesh_tools::scanToSize (*torus, views, points)));
  const Cloud::ConstPtr large (
      new Cloud (fan_mesh_tools::scanToSize (*torus, views, 5 * points)));
  std::vector<Row> rows;
  compareSpacing (small, runs, rows);
  compareSpacing (large, runs, rows);

  // The mesh; its queries: area samples jittered by h on each axis; its rays: from the
  // +x view point (2 diagonals from the centre) to uniform points of the bounding box
  // (VTK: a segment beyond it).
  pcl::PolygonMesh mesh;
  pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
  fan_mesh.setInputCloud (small);
  fan_mesh.reconstruct (mesh);
  const fan_mesh_tools::TriangleSoup soup = fan_mesh_tools::toTriangleSoup (mesh);
  setThreads (2);
  const double h = fan_mesh_tools::meanSpacing (*small);
  std::vector<Eigen::Vector3f> queries =
      fan_mesh_tools::sampleTriangles (soup, points, 7);
  std::mt19937 random (11);
  std::normal_distribution<float> jitter (0.0f, static_cast<float> (h));
  for (Eigen::Vector3f& q : queries)
    q += Eigen::Vector3f (jitter (random), jitter (random), jitter (random));
  const long long n = static_cast<long long> (queries.size());
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& v : soup.vertices)
    box.extend (v.cast<double>());
  const Eigen::Vector3d origin = fan_mesh_tools::viewsAround (box, 1).front().position;
  const double length = (origin - box.center()).norm() + box.diagonal().norm();
  std::vector<Eigen::Vector3d> directions (queries.size());
  std::uniform_real_distribution<double> unit (0.0, 1.0);
  for (Eigen::Vector3d& d : directions)
    d = (box.min() +
         box.diagonal().cwiseProduct (
             Eigen::Vector3d (unit (random), unit (random), unit (random))) -
         origin)
            .normalized();

  // The builds: each structure built -runs times on one thread (VTK's locator also on
  // two).
  double heap = 0.0, heap_distance = 0.0, heap_caster = 0.0, heap_locator = 0.0;
  setThreads (1);
  vtkSmartPointer<vtkPolyData> poly;
  const double convert =
      timedBuild (runs, poly, heap, [&] { return (toPolyData (soup)); });
  const std::string mesh_name = std::to_string (soup.triangles.size()) + " triangles";
  rows.push_back ({mesh_name,
                   "TriangleSoup to vtkPolyData (VTK's input)",
                   format ("%.3f (serial)", convert),
                   "",
                   "",
                   format ("%.1f", heap),
                   "",
                   ""});
  std::unique_ptr<fan_mesh_tools::TriangleDistance> distance;
  const double distance_build = timedBuild (runs, distance, heap_distance, [&] {
    return (std::make_unique<fan_mesh_tools::TriangleDistance> (soup));
  });
  std::unique_ptr<fan_mesh_tools::MeshRayCaster> caster;
  const double caster_build = timedBuild (runs, caster, heap_caster, [&] {
    return (std::make_unique<fan_mesh_tools::MeshRayCaster> (soup));
  });
  vtkSmartPointer<vtkStaticCellLocator> locator;
  double locator_build[3] = {0.0, 0.0, 0.0};
  for (int threads = 2; threads >= 1;
       --threads) // the 1-thread build last: its heap is measured
  {
    setThreads (threads);
    locator_build[threads] = timedBuild (runs, locator, heap_locator, [&] {
      auto made = vtkSmartPointer<vtkStaticCellLocator>::New();
      return (made->SetDataSet (poly), made->BuildLocator(), made);
    });
  }
  const std::string vtk_build =
      format ("%.3f / %.3f", locator_build[1], locator_build[2]);

  // The queries, interleaved.
  std::vector<double> ours (queries.size()), theirs (queries.size()),
      our_t (queries.size()), their_t (queries.size());
  std::vector<char> our_hit (queries.size()), their_hit (queries.size());
  const auto triangle_distance = [&] {
#pragma omp parallel for schedule(dynamic, 1024)
    for (long long i = 0; i < n; ++i)
      ours[i] = distance->distance (queries[i]);
  };
  const auto closest_point = [&] {
    vtkNew<vtkGenericCell> cell;
    for (long long i = 0; i < n; ++i) {
      double x[3] = {queries[i].x(), queries[i].y(), queries[i].z()}, closest[3],
             squared = 0.0;
      vtkIdType cell_id = -1;
      int sub_id = 0;
      locator->FindClosestPoint (x, closest, cell, cell_id, sub_id, squared);
      theirs[i] = std::sqrt (squared);
    }
  };
  const auto ray_caster = [&] {
#pragma omp parallel for schedule(dynamic, 1024)
    for (long long i = 0; i < n; ++i)
      our_hit[i] = caster->firstHit (origin, directions[i], our_t[i]);
  };
  const auto intersect_with_line = [&] {
    vtkNew<vtkGenericCell> cell;
    const double a[3] = {origin.x(), origin.y(), origin.z()};
    for (long long i = 0; i < n; ++i) {
      const Eigen::Vector3d end = origin + length * directions[i];
      double b[3] = {end.x(), end.y(), end.z()}, t = 0.0, x[3], pcoords[3];
      int sub_id = 0;
      vtkIdType cell_id = -1;
      their_hit[i] = locator->IntersectWithLine (
                         a, b, 0.0, t, x, pcoords, sub_id, cell_id, cell) != 0;
      their_t[i] = t * length;
    }
  };
  const std::vector<double> t = interleaved (runs,
                                             {{1, triangle_distance},
                                              {1, closest_point},
                                              {2, triangle_distance},
                                              {1, ray_caster},
                                              {1, intersect_with_line},
                                              {2, ray_caster}});

  double worst = 0.0, worst_t = 0.0;
  long long same = 0, our_hits = 0, their_hits = 0;
  for (long long i = 0; i < n; ++i) {
    worst = std::max (worst, std::abs (ours[i] - theirs[i]));
    same += our_hit[i] == their_hit[i];
    our_hits += our_hit[i];
    their_hits += their_hit[i];
    if (our_hit[i] && their_hit[i])
      worst_t = std::max (worst_t, std::abs (our_t[i] - their_t[i]));
  }
  const auto mean = [n] (const std::vector<double>& v) {
    return (std::accumulate (v.begin(), v.end(), 0.0) / static_cast<double> (n));
  };
  // VTK's locator: built on 1 and 2 threads, queried on one.
  const auto locatorRow = [&] (const std::string& data,
                               const std::string& method,
                               double query,
                               const std::string& result,
                               const std::string& agreement) {
    return (Row{data,
                method,
                vtk_build,
                format ("%.3f", query),
                "not documented thread-safe",
                format ("%.1f", heap_locator),
                result,
                agreement});
  };
  const std::string query_name = std::to_string (n) + " queries, jitter h";
  rows.push_back (threadedRow (query_name,
                               "TriangleDistance",
                               {distance_build, t[0], t[2], heap_distance},
                               format ("mean d = %.4g h", mean (ours) / h)));
  rows.push_back (locatorRow (query_name,
                              "vtkStaticCellLocator::FindClosestPoint",
                              t[1],
                              format ("mean d = %.4g h", mean (theirs) / h),
                              format ("max abs. diff %.1e h", worst / h)));
  const std::string ray_name = std::to_string (n) + " rays, one view point";
  const auto share = [n] (long long count) {
    return (100.0 * static_cast<double> (count) / static_cast<double> (n));
  };
  rows.push_back (threadedRow (ray_name,
                               "MeshRayCaster",
                               {caster_build, t[3], t[5], heap_caster},
                               format ("%.2f %% hit", share (our_hits))));
  rows.push_back (
      locatorRow (ray_name,
                  "vtkStaticCellLocator::IntersectWithLine",
                  t[4],
                  format ("%.2f %% hit", share (their_hits)),
                  format ("same hit/miss %.3f %%, max abs. diff of t %.1e h",
                          share (same),
                          worst_t / h)));

  std::printf ("torus (R 1, r 0.35) scanned from 6 views; mesh: FanMeshReconstruction "
               "(defaults) of the %zu-point scan,\n"
               "h = %.6g (its mean spacing); times in seconds, median of %d runs after "
               "an untimed one (queries: interleaved\n"
               "rounds of the methods compared); build '1 / 2 thr' = vtkSMPTools "
               "threads; heap = what the built structure\n"
               "holds (glibc mallinfo2, after a 1-thread build; the locator's row: the "
               "locator alone, besides the\n"
               "vtkPolyData); CellItemIndex's grid lives inside meanSpacing only; "
               "'queries' of meanSpacing = its whole call;\n"
               "load average (1, 5, 15 min) %s at the start, %s at the end\n\n",
               small->size(),
               h,
               runs,
               load_before.c_str(),
               loadAverage().c_str());
  std::printf ("| data | method | build s (1 / 2 thr) | queries s, 1 thread | queries "
               "s, 2 threads | heap MB | result | agreement |\n"
               "|---|---|---:|---:|---:|---:|---|---|\n");
  for (const Row& r : rows)
    std::printf ("| %s | %s | %s | %s | %s | %s | %s | %s |\n",
                 r.data.c_str(),
                 r.method.c_str(),
                 r.build.c_str(),
                 r.query_1.c_str(),
                 r.query_2.c_str(),
                 r.heap.c_str(),
                 r.result.c_str(),
                 r.agreement.c_str());
  return (0);
}
