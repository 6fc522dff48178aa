/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * bench_fan_mesh: times FanMeshReconstruction side by side with PCL's GreedyProjectionTriangulation
 * (normal estimation included) on one cloud, in one run, one thread, file I/O excluded; prints the
 * medians, their ratio, triangle counts and the share of centres. With --gt, also coverage and
 * accuracy against a ground-truth mesh (the project's C++ metrics).
 */

#include "greedy_projection.h"
#include "mesh_io.h"
#include "mesh_metrics.h"
#include "run_timing.h"

#include <pcl/surface/fan_mesh.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/sorted_axis.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <cstdio>
#include <string>
#include <vector>

namespace
{
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;

  struct Row
  {
    std::string method;
    double seconds;
    const pcl::PolygonMesh* mesh;
    std::string centers;
  };

  void
  printRow (const Row& row, double reference, std::size_t points, const fan_mesh_tools::TriangleSoup* gt)
  {
    std::printf ("| %s | %.3f | %.2fx | %zu | %.2f | %s |", row.method.c_str (), row.seconds,
                 reference / row.seconds, row.mesh->polygons.size (),
                 static_cast<double> (row.mesh->polygons.size ()) / static_cast<double> (points), row.centers.c_str ());
    if (gt)
    {
      const auto q = fan_mesh_tools::evaluateAgainstMesh (fan_mesh_tools::toTriangleSoup (*row.mesh), *gt, 200000, 0.0);
      std::printf (" %.2f | %.2f | %.1f | %zu | %.3f |", q.coverage_01h_pct, q.coverage_025h_pct, q.regular_pct,
                   q.duplicate_triangles, q.accuracy_mean_h);
    }
    std::printf ("\n");
  }
} // namespace

int
main (int argc, char** argv)
{
  if (argc < 2 || pcl::console::find_switch (argc, argv, "-h") || pcl::console::find_switch (argc, argv, "--help"))
  {
    std::printf ("usage: %s cloud.{ply,pcd,obj,xyz} [--runs N (5)] [--k K (8)] [--gt mesh.ply] [--out dir] [--no-gp3]\n"
                 "Times FanMeshReconstruction and PCL GP3 (with normal estimation) on the same cloud, one thread.\n", argv[0]);
    return (argc < 2 ? 1 : 0);
  }
  int runs = 5, k = 8;
  std::string gt_path, out_dir;
  pcl::console::parse_argument (argc, argv, "--runs", runs);
  pcl::console::parse_argument (argc, argv, "--k", k);
  pcl::console::parse_argument (argc, argv, "--gt", gt_path);
  pcl::console::parse_argument (argc, argv, "--out", out_dir);
  const bool run_gp3 = !pcl::console::find_switch (argc, argv, "--no-gp3");
  if (runs < 1 || runs > 1000)
  {
    std::fprintf (stderr, "error: --runs must be 1 to 1000\n");
    return (1);
  }
  pcl::console::setVerbosityLevel (pcl::console::L_ERROR);

  Cloud::Ptr cloud (new Cloud);
  std::string error;
  if (!fan_mesh_tools::loadCloud (argv[1], *cloud, error))
  {
    std::fprintf (stderr, "error: %s\n", error.c_str ());
    return (1);
  }
  fan_mesh_tools::TriangleSoup gt;
  if (!gt_path.empty () && !fan_mesh_tools::loadTriangleMesh (gt_path, gt))
  {
    std::fprintf (stderr, "error: cannot read ground-truth mesh '%s'\n", gt_path.c_str ());
    return (1);
  }
  std::vector<Eigen::Vector3f> positions;
  for (const auto& p : *cloud)
    positions.push_back (p.getVector3fMap ());
  const double h = fan_mesh_tools::meanSpacing (positions);
  const auto gp3_parameters = fan_mesh_tools::greedyProjectionParametersFor (h);

  pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh, fan_mesh_sorted;
  fan_mesh.setInputCloud (cloud);
  fan_mesh.setK (k);
  fan_mesh_sorted.setInputCloud (cloud);
  fan_mesh_sorted.setK (k);
  fan_mesh_sorted.setSearchMethod (pcl::search::SortedAxis<pcl::PointXYZ>::Ptr (new pcl::search::SortedAxis<pcl::PointXYZ> (false)));
  pcl::PolygonMesh fm_mesh, sorted_mesh, gp3_mesh;
  // Interleaved repetitions, so that a load change on the machine hits every method alike.
  std::vector<double> fm_times, sorted_times, gp3_times;
  for (int r = 0; r < runs; ++r)
  {
    fm_times.push_back (fan_mesh_tools::secondsOf ([&] { fan_mesh.reconstruct (fm_mesh); }));
    sorted_times.push_back (fan_mesh_tools::secondsOf ([&] { fan_mesh_sorted.reconstruct (sorted_mesh); }));
    if (run_gp3)
      gp3_times.push_back (
          fan_mesh_tools::secondsOf ([&] { fan_mesh_tools::greedyProjection (cloud, gp3_parameters, gp3_mesh); }));
  }
  const double fm_seconds = fan_mesh_tools::median (fm_times), sorted_seconds = fan_mesh_tools::median (sorted_times);
  const double gp3_seconds = fan_mesh_tools::median (gp3_times);

  std::printf ("cloud %s: %zu points, h = %.6g, %d runs each (median), one thread\n\n", argv[1], cloud->size (), h, runs);
  std::printf ("| method | time s | speed-up vs GP3 | triangles | tri/point | centers |%s\n",
               gt.triangles.empty () ? "" : " cov@0.1h % | cov@0.25h % | regular % | duplicates | accuracy h |");
  std::printf ("|---|---|---|---|---|---|%s\n", gt.triangles.empty () ? "" : "---|---|---|---|---|");
  char centers[64];
  std::snprintf (centers, sizeof (centers), "%.1f %%", 100.0 * fan_mesh.getStatistics ().centerFraction ());
  const double reference = run_gp3 ? gp3_seconds : fm_seconds;
  const fan_mesh_tools::TriangleSoup* gt_ptr = gt.triangles.empty () ? nullptr : &gt;
  printRow ({"FanMeshReconstruction (FLANN)", fm_seconds, &fm_mesh, centers}, reference, cloud->size (), gt_ptr);
  printRow ({"FanMeshReconstruction (SortedAxis)", sorted_seconds, &sorted_mesh, centers}, reference, cloud->size (), gt_ptr);
  if (run_gp3)
    printRow ({"GreedyProjectionTriangulation", gp3_seconds, &gp3_mesh, "-"}, reference, cloud->size (), gt_ptr);
  std::printf ("\nFanMeshReconstruction statistics:\n");
  std::cout << fan_mesh.getStatistics ();
  if (run_gp3)
    std::printf ("\nspeed-up of FanMeshReconstruction over GP3: %.2fx with FLANN, %.2fx with SortedAxis\n",
                 gp3_seconds / fm_seconds, gp3_seconds / sorted_seconds);

  if (!out_dir.empty ())
  {
    for (const auto& [name, mesh] : {std::make_pair ("fan_mesh.ply", &fm_mesh), std::make_pair ("gp3.ply", &gp3_mesh)})
    {
      if (mesh->polygons.empty () && mesh == &gp3_mesh && !run_gp3)
        continue;
      if (!fan_mesh_tools::saveMesh (out_dir + "/" + name, *mesh, false, error))
      {
        std::fprintf (stderr, "error: %s\n", error.c_str ());
        return (1);
      }
    }
  }
  return (0);
}
