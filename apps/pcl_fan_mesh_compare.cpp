/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl_fan_mesh_compare: meshes one cloud with FanMeshReconstruction (its manifold
 * output, and its fan set with the UniformGrid, FLANN and SortedAxis searches), PCL's
 * GreedyProjectionTriangulation (normals estimated, radius and mu from the spacing),
 * where built with CGAL, CGAL's advancing front, and on an organized cloud PCL's
 * OrganizedFastMesh, in one process, and prints one Markdown table of time, triangles
 * and the project's mesh metrics (area, veil share where the cloud has a sensor,
 * spike ratios; with a ground truth: coverage, accuracy and area ratio; with CGAL:
 * intersecting triangle pairs). Optionally writes the meshes and a side-by-side
 * picture.
 */

#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/sorted_axis.h>
#include <pcl/search/uniform_grid.h>
#include <pcl/surface/fan_mesh.h>
#include <pcl/surface/fan_mesh_parameters.h>

#include <Eigen/Geometry>

#include "eval/greedy_projection.h"
#include "eval/mesh_metrics.h"
#include "eval/organized_fast_mesh.h"
#include "eval/point_spacing.h"
#include "eval/run_timing.h"
#include "eval/scan_artifacts.h"
#ifdef PCL_FAN_MESH_WITH_CGAL
#include "eval_cgal/advancing_front.h"
#endif
#include "io/mesh_io.h"
#include "pcl_fan_mesh_compare_table.h"
#include "support/main_guard.h"
#include "support/mesh_render.h"
#include "support/tool_options.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Reconstruction = pcl::FanMeshReconstruction<pcl::PointXYZ>;

using pcl_fan_mesh_compare::kWithCgal;
using pcl_fan_mesh_compare::Method;

struct Options {
  int runs = 3, k = 8;
  std::string gt_path, out_dir, png, png_size = "1920x960", edges = "auto", cam;
  fan_mesh_tools::RenderSettings render; ///< its sensor is set after loading
};

/** -runs: 1 to 1000. */
constexpr pcl::fan_mesh::ParameterRange run_range{1.0, 1000.0};

void
printHelp (const char* name)
{
  const Options d;
  std::printf (
      "Syntax is: %s cloud.{pcd,ply,obj,xyz} [options]\n"
      "Meshes the cloud with FanMeshReconstruction (FM: its manifold output, "
      "and its fans with the UniformGrid,\n"
      "FLANN and SortedAxis searches), PCL GP3%s and, when the cloud is "
      "organized, PCL OrganizedFastMesh\n"
      "(OFM), and prints one Markdown table.\n"
      "  where options are:\n"
      "    -gt MESH.ply    ground-truth mesh: adds coverage at 0.05/0.1/0.25 "
      "h, accuracy mean/p99 and area ratio\n"
      "                    (default none)\n"
      "    -runs N         repetitions of each method, %s; times are medians "
      "(default %d)\n"
      "    -k K            neighbours per fan, %s (default %d)\n"
      "    -out DIR        write fan_mesh_manifold.ply, fan_mesh_fans.ply, "
      "fan_mesh_fans_flann.ply,\n"
      "                    fan_mesh_fans_sorted_axis.ply, gp3.ply%s (and ofm.ply) "
      "into DIR (default none)\n"
      "    -png FILE.png   render FM manifold and GP3 side by side, in the cloud's rgb "
      "colours when it has\n"
      "                    them (needs an X display; default none)\n"
      "    -png_size WxH   size of the -png image (default %s)\n"
      "    -edges E        -png: draw the triangles' edges on | off | auto: when the "
      "median triangle edge\n"
      "                    on screen is at least %g pixels (default auto)\n"
      "    -cam C          -png's camera, pcl_viewer's syntax: "
      "fx,fy,fz/px,py,pz/ux,uy,uz (focal point,\n"
      "                    position, up), or pcl_viewer's camera line "
      "near,far/focal/pos/up/fovy/w,h/x,y\n"
      "                    (fovy in radians), or a .cam file holding it (default: from "
      "the cloud's sensor,\n"
      "                    PCD VIEWPOINT, when it has one or is organized; else a "
      "fixed "
      "view)\n"
      "    -h, --help      this help\n",
      name,
      kWithCgal ? " and CGAL's advancing front (AFSR)" : "",
      fan_mesh_tools::rangeText (run_range).c_str(),
      d.runs,
      fan_mesh_tools::rangeText (pcl::fan_mesh::k_range).c_str(),
      d.k,
      kWithCgal ? ", afsr.ply" : "",
      d.png_size.c_str(),
      fan_mesh_tools::kEdgeMinimumPixels);
}

/** FanMeshReconstruction as the table runs it: its manifold output, and its fans with
 * each exact search (UniformGrid; FLANN; SortedAxis). */
struct FanMeshRuns {
  Reconstruction manifold, fans, fans_flann, fans_sorted_axis;

  /** The four, in the table's order. */
  std::vector<Reconstruction*>
  all ()
  {
    return {&manifold, &fans, &fans_flann, &fans_sorted_axis};
  }
};

/** Row of GP3 in the table: after the four FanMeshReconstruction rows; AFSR follows. */
constexpr std::size_t kGp3Row = 4;

/** Sets \a fm up for \a cloud with \a k neighbours, one thread each (as GP3). */
void
setUpFanMeshRuns (FanMeshRuns& fm, const Cloud::Ptr& cloud, int k)
{
  fm.manifold.setOutputMode (pcl::fan_mesh::OutputMode::manifold);
  for (Reconstruction* r : {&fm.fans, &fm.fans_flann, &fm.fans_sorted_axis})
    r->setOutputMode (pcl::fan_mesh::OutputMode::fans);
  // The manifold output as a user gets it (an organized cloud meshed by its image
  // grid, any other with the UniformGrid); the fans with each search, by the walk.
  fm.fans.setSearchMethod (pcl::search::UniformGrid<pcl::PointXYZ>::Ptr (
      new pcl::search::UniformGrid<pcl::PointXYZ> (false)));
  fm.fans_flann.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (
      new pcl::search::KdTree<pcl::PointXYZ> (false)));
  fm.fans_sorted_axis.setSearchMethod (pcl::search::SortedAxis<pcl::PointXYZ>::Ptr (
      new pcl::search::SortedAxis<pcl::PointXYZ> (false)));
  for (Reconstruction* r : fm.all()) {
    r->setInputCloud (cloud);
    r->setK (k);
    r->setNumberOfThreads (1);
  }
}

/** The table's methods, in its order: the runs of \a fm, GP3 with \a gp3, with CGAL
 * the advancing front with its defaults and, given \a organized (the cloud as its
 * image of pixels), OrganizedFastMesh on it. */
std::vector<Method>
makeMethods (FanMeshRuns& fm,
             const Cloud::Ptr& cloud,
             const fan_mesh_tools::GreedyProjectionParameters& gp3,
             const Cloud::ConstPtr& organized)
{
  std::vector<Method> methods = {
      {"FM manifold",
       "fan_mesh_manifold.ply",
       [&fm] (pcl::PolygonMesh& m) { fm.manifold.reconstruct (m); }},
      {"FM fans",
       "fan_mesh_fans.ply",
       [&fm] (pcl::PolygonMesh& m) { fm.fans.reconstruct (m); }},
      {"FM fans (FLANN)",
       "fan_mesh_fans_flann.ply",
       [&fm] (pcl::PolygonMesh& m) { fm.fans_flann.reconstruct (m); }},
      {"FM fans (SortedAxis)",
       "fan_mesh_fans_sorted_axis.ply",
       [&fm] (pcl::PolygonMesh& m) { fm.fans_sorted_axis.reconstruct (m); }},
      {"GP3", "gp3.ply", [cloud, gp3] (pcl::PolygonMesh& m) {
         fan_mesh_tools::greedyProjection (cloud, gp3, m);
       }}};
#ifdef PCL_FAN_MESH_WITH_CGAL
  methods.emplace_back ("AFSR", "afsr.ply", [cloud] (pcl::PolygonMesh& m) {
    fan_mesh_tools::advancingFront (
        cloud, fan_mesh_tools::AdvancingFrontParameters(), m);
  });
#endif
  if (organized)
    methods.emplace_back ("OFM", "ofm.ply", [organized] (pcl::PolygonMesh& m) {
      fan_mesh_tools::organizedFastMesh (
          organized, fan_mesh_tools::OrganizedFastMeshParameters(), m);
    });
  return (methods);
}

/** The lines above the table: the cloud, the runs, each method's parameters (OFM's
 * when \a organized), the sensor of the veil share and, with a ground truth and
 * CGAL, its own intersecting pairs. */
void
printPreamble (const char* path,
               const Cloud& cloud,
               double h,
               const Options& o,
               const Eigen::Vector3d& origin,
               const pcl_fan_mesh_compare::Reference& reference,
               bool organized)
{
  std::printf ("cloud %s: %zu points, h = %.6g; median of %d run%s each, one process, "
               "one thread, file I/O excluded%s\n",
               path,
               cloud.size(),
               h,
               o.runs,
               o.runs == 1 ? "" : "s",
               origin.isZero()
                   ? ""
                   : ("; meshed relative to (" + std::to_string (origin.x()) + ", " +
                      std::to_string (origin.y()) + ", " + std::to_string (origin.z()) +
                      ")")
                         .c_str());
  std::printf ("FM: FanMeshReconstruction, K = %d, defaults (manifold: the image grid "
               "on an organized cloud), UniformGrid search unless named; GP3: PCL "
               "GreedyProjectionTriangulation, %s\n",
               o.k,
               fan_mesh_tools::greedyProjectionParametersFor (h).describe (h).c_str());
#ifdef PCL_FAN_MESH_WITH_CGAL
  std::printf ("AFSR: CGAL advancing_front_surface_reconstruction, %s\n",
               fan_mesh_tools::AdvancingFrontParameters().describe().c_str());
  if (reference.gt)
    std::printf ("ground truth: %zu vertex-disjoint triangle pairs intersect\n",
                 pcl_fan_mesh_compare::intersectingPairs (*reference.gt));
#endif
  if (organized)
    std::printf ("OFM: PCL OrganizedFastMesh on the %u x %u pixels, %s\n",
                 cloud.width,
                 cloud.height,
                 fan_mesh_tools::OrganizedFastMeshParameters().describe().c_str());
  if (reference.sensor)
    std::printf (
        "veil: share of the area seen at more than %.0f deg from the sensor at "
        "(%g, %g, %g)\n",
        fan_mesh_tools::kVeilAngleDeg,
        reference.sensor->x(),
        reference.sensor->y(),
        reference.sensor->z());
  else
    std::printf ("veil: none, the cloud has no sensor (not organized, no VIEWPOINT or "
                 "PLY camera)\n");
  std::printf ("\n");
}

/** Reads the command line into \a o and checks it. \return nothing when the tool goes
 * on, else its exit code (1 after a message: an option is bad, or -png is asked for
 * without a display) */
std::optional<int>
parseOptions (int argc, char** argv, Options& o)
{
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.positionals (1, 1, "no input cloud")
      .text ("-gt", o.gt_path)
      .number ("-runs", o.runs)
      .number ("-k", o.k)
      .text ("-out", o.out_dir)
      .text ("-png", o.png)
      .text ("-png_size", o.png_size)
      .text ("-edges", o.edges)
      .anyText ("-cam", o.cam);
  if (const std::optional<int> exit_code = line.read())
    return (exit_code);
  std::string error;
  if (!fan_mesh_tools::checkRange ("-runs", o.runs, run_range) ||
      !fan_mesh_tools::checkRange ("-k", o.k, pcl::fan_mesh::k_range))
    return (1);
  if (!fan_mesh_tools::checkPngOptions (
          {o.png, o.png_size, o.edges, o.cam}, o.render, error)) {
    std::fprintf (stderr, "error: %s\n", error.c_str());
    return (1);
  }
  std::error_code ec;
  if (!o.out_dir.empty() && !std::filesystem::is_directory (o.out_dir, ec)) {
    std::fprintf (stderr, "error: -out '%s' is not a folder\n", o.out_dir.c_str());
    return (1);
  }
  if (!fan_mesh_tools::checkCanShow (o.png, false, error)) {
    std::fprintf (stderr, "error: %s\n", error.c_str());
    return (1);
  }
  return (std::nullopt);
}

/** The x, y, z fields of \a cloud alone, as the file stores them (float or double):
 * what the meshes written with a cloud's own values carry, as the others carry x, y, z
 * only. */
pcl::PCLPointCloud2
positionsOnly (const pcl::PCLPointCloud2& cloud)
{
  pcl::PCLPointCloud2 out;
  out.header = cloud.header;
  out.width = cloud.width;
  out.height = cloud.height;
  std::vector<const pcl::PCLPointField*> from;
  for (const char* name : {"x", "y", "z"})
    if (const pcl::PCLPointField* field = fan_mesh_tools::realField (cloud, name)) {
      pcl::PCLPointField copy = *field;
      copy.offset = out.point_step;
      copy.count = 1;
      out.point_step += static_cast<pcl::uindex_t> (pcl::getFieldSize (copy.datatype));
      out.fields.push_back (copy);
      from.push_back (field);
    }
  out.row_step = out.point_step * out.width;
  const std::size_t n = static_cast<std::size_t> (cloud.width) * cloud.height;
  out.data.resize (n * out.point_step);
  for (std::size_t i = 0; i < n && (i + 1) * cloud.point_step <= cloud.data.size(); ++i)
    for (std::size_t f = 0; f < from.size(); ++f)
      std::memcpy (out.data.data() + i * out.point_step + out.fields[f].offset,
                   cloud.data.data() + i * cloud.point_step + from[f]->offset,
                   pcl::getFieldSize (from[f]->datatype));
  return (out);
}

/** Writes the meshes into -out and the picture of the first (the default
 * FanMeshReconstruction) and GP3 into -png, when asked. */
bool
writeOutputs (const Options& o,
              std::vector<Method>& methods,
              pcl::PCLPointCloud2* file_points,
              const pcl::PCLPointCloud2& fields)
{
  std::string error;
  // All or nothing: when one output fails, the ones this run wrote are removed.
  std::vector<std::string> written;
  const auto fail = [&] {
    std::fprintf (stderr, "error: %s\n", error.c_str());
    for (const std::string& path : written)
      std::remove (path.c_str());
    return (false);
  };
  for (std::size_t i = 0; i < methods.size() && !o.out_dir.empty(); ++i) {
    const std::string path =
        (std::filesystem::path (o.out_dir) / methods[i].file).string();
    // With file_points (a cloud meshed relative to an origin), the meshes are written
    // with the file's own values in place of their cloud, swapped in and back (the
    // triangles index the input's points in its order; the picture below shows the
    // meshed positions).
    if (file_points)
      std::swap (methods[i].mesh.cloud, *file_points);
    const bool saved = fan_mesh_tools::saveMesh (path, methods[i].mesh, false, error);
    if (file_points)
      std::swap (methods[i].mesh.cloud, *file_points);
    if (!saved)
      return (fail());
    written.push_back (path);
  }
  // The meshes index the input's points, so that the file's fields colour them.
  if (!o.png.empty() && !fan_mesh_tools::renderToPng (
                            {{&methods.front().mesh, methods.front().name, &fields},
                             {&methods[kGp3Row].mesh, methods[kGp3Row].name, &fields}},
                            o.render,
                            o.png,
                            error))
    return (fail());
  return (true);
}

int
run (int argc, char** argv)
{
  Options o;
  if (const std::optional<int> exit_code = parseOptions (argc, argv, o))
    return (*exit_code);
  std::string error;
  pcl::console::setVerbosityLevel (
      pcl::console::L_ALWAYS); // GP3's and the readers' own messages

  // An axis stored as double (UTM coordinates) is meshed relative to an origin,
  // subtracted in double, as pcl_fan_mesh does; the ground truth is moved by the same,
  // and the meshes written with the file's own values.
  Cloud::Ptr cloud (new Cloud);
  pcl::PCLPointCloud2 fields;
  Eigen::Vector3d origin;
  if (!fan_mesh_tools::loadCloud (argv[1], fields, *cloud, error, &origin)) {
    std::fprintf (stderr, "error: %s\n", error.c_str());
    return (EXIT_FAILURE);
  }
  // The picture shows the meshed positions, relative to the origin: so are the sensor
  // and the -cam camera (given in the file's coordinates).
  o.render.sensor.origin = cloud->sensor_origin_.head<3>().cast<double>();
  o.render.sensor.frame_origin = -origin;
  o.render.sensor.orientation = cloud->sensor_orientation_;
  o.render.sensor.organized = fields.height > 1;
  if (o.render.camera) {
    o.render.camera->focal -= origin;
    o.render.camera->position -= origin;
  }
  fan_mesh_tools::TriangleSoup gt;
  pcl::PolygonMesh gt_mesh;
  std::string gt_error;
  if (!o.gt_path.empty() &&
      (!fan_mesh_tools::loadMesh (o.gt_path, gt_mesh, gt_error) ||
       (gt = fan_mesh_tools::toTriangleSoup (gt_mesh, origin)).triangles.empty() ||
       !std::all_of (gt.vertices.begin(),
                     gt.vertices.end(),
                     [] (const Eigen::Vector3f& v) { return (v.allFinite()); }))) {
    std::fprintf (
        stderr,
        "error: cannot read '%s' as a PLY mesh with triangles and finite vertices\n",
        o.gt_path.c_str());
    return (EXIT_FAILURE);
  }
  std::vector<Eigen::Vector3f> positions;
  for (const auto& p : *cloud)
    if (pcl::isFinite (p))
      positions.push_back (p.getVector3fMap());
  // The spacing of the distinct points: a scan merged with a copy of itself has the
  // same surface.
  const fan_mesh_tools::PointSpacing spacing (positions);
  const std::vector<Eigen::Vector3f>& distinct = spacing.distinctPoints();
  const double h = spacing.meanSpacing();
  if (distinct.size() < 3 || !(h > 0.0)) {
    std::fprintf (
        stderr, "error: '%s' holds fewer than three distinct finite points\n", argv[1]);
    return (EXIT_FAILURE);
  }
  if (!o.gt_path.empty()) {
    // A ground truth apart from the cloud (another frame, other units) makes no metric,
    // and its distance searches would each visit a whole face of it.
    Eigen::AlignedBox3d cloud_box, gt_box;
    for (const Eigen::Vector3f& p : distinct)
      cloud_box.extend (p.cast<double>());
    for (const auto& t : gt.triangles)
      for (const std::uint32_t v : t)
        if (v < gt.vertices.size())
          gt_box.extend (gt.vertices[v].cast<double>());
    const double size =
        std::max (cloud_box.diagonal().norm(), gt_box.diagonal().norm());
    const double gap = (cloud_box.min() - gt_box.max())
                           .cwiseMax (gt_box.min() - cloud_box.max())
                           .cwiseMax (0.0)
                           .norm();
    if (!(gap <= 0.1 * size)) {
      std::fprintf (stderr,
                    "error: the -gt mesh '%s' lies %g away from the cloud's bounding "
                    "box, %.3g times the larger "
                    "diagonal: is it in another frame or unit?\n",
                    o.gt_path.c_str(),
                    gap,
                    gap / std::max (size, 1e-300));
      return (EXIT_FAILURE);
    }
  }

  // OrganizedFastMesh meshes the image of pixels: the cloud with the file's width and
  // height (loadCloud keeps every point in the file's order, NaN ones included).
  Cloud::Ptr organized;
  if (fields.height > 1 &&
      static_cast<std::size_t> (fields.width) * fields.height == cloud->size()) {
    organized.reset (new Cloud (*cloud));
    organized->width = fields.width;
    organized->height = fields.height;
  }
  FanMeshRuns fan_mesh;
  setUpFanMeshRuns (fan_mesh, cloud, o.k);
  std::vector<Method> methods = makeMethods (
      fan_mesh, cloud, fan_mesh_tools::greedyProjectionParametersFor (h), organized);
  for (const Method& method : methods) // no output may replace an input
  {
    const std::string target =
        (std::filesystem::path (o.out_dir) / method.file).string();
    if (!o.out_dir.empty() &&
        (fan_mesh_tools::sameFile (target, argv[1]) ||
         (!o.gt_path.empty() && fan_mesh_tools::sameFile (target, o.gt_path)))) {
      std::fprintf (
          stderr, "error: -out would overwrite the input '%s'\n", target.c_str());
      return (EXIT_FAILURE);
    }
  }
  // Interleaved repetitions, so that a load change on the machine hits every method
  // alike.
  for (int r = 0; r < o.runs; ++r)
    for (Method& method : methods)
      method.times.push_back (
          fan_mesh_tools::secondsOf ([&] { method.run (method.mesh); }));
  if (methods[0].mesh.polygons.empty()) {
    std::fprintf (stderr,
                  "error: no triangle could be built from '%s' (too few, collinear or "
                  "non-finite points)\n",
                  argv[1]);
    return (EXIT_FAILURE);
  }
  const std::vector<Reconstruction*> fan_mesh_runs = fan_mesh.all();
  for (std::size_t i = 0; i < fan_mesh_runs.size(); ++i) {
    char centers[32];
    std::snprintf (centers,
                   sizeof (centers),
                   "%.1f %%",
                   100.0 * fan_mesh_runs[i]->getStatistics().centerFraction());
    methods[i].centers = centers;
  }
  pcl_fan_mesh_compare::Reference reference;
  reference.points = cloud->size();
  reference.spacing = &spacing;
  if (o.render.sensor.looksFromSensor())
    reference.sensor = o.render.sensor.origin;
  reference.gt = o.gt_path.empty() ? nullptr : &gt;
  printPreamble (argv[1],
                 organized ? *organized : *cloud,
                 h,
                 o,
                 origin,
                 reference,
                 organized != nullptr);
  pcl_fan_mesh_compare::printTable (methods, kGp3Row, reference);
  std::fflush (stdout);

  pcl::PCLPointCloud2 file_points =
      origin.isZero() ? pcl::PCLPointCloud2() : positionsOnly (fields);
  return (writeOutputs (o, methods, origin.isZero() ? nullptr : &file_points, fields)
              ? EXIT_SUCCESS
              : EXIT_FAILURE);
}
} // namespace

int
main (int argc, char** argv)
{
  return (fan_mesh_tools::guardedMain (argc, argv, run));
}
