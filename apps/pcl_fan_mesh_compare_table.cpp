/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "pcl_fan_mesh_compare_table.h"

#include "eval/mesh_metrics.h"
#include "eval/run_timing.h"
#include "eval/scan_artifacts.h"
#ifdef PCL_FAN_MESH_WITH_CGAL
#include "eval_cgal/intersecting_triangle_pairs.h"
#endif

#include <cmath>
#include <cstdio>
#include <limits>

namespace pcl_fan_mesh_compare {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/** The table's columns after the method's: always, with a ground truth (\a with_gt),
 * with CGAL. */
std::vector<std::string>
columnTitles (bool with_gt)
{
  std::vector<std::string> titles = {"time s",
                                     "speed-up vs GP3",
                                     "triangles",
                                     "tri/point",
                                     "centers",
                                     "regular %",
                                     "duplicates",
                                     "non-manifold edge %",
                                     "boundary edge %",
                                     "non-manifold vertex %",
                                     "inconsistent edge %",
                                     "components",
                                     "boundary loops",
                                     "area",
                                     "veil %",
                                     "spike p99",
                                     "spike max"};
  if (with_gt)
    titles.insert (titles.end(),
                   {"cov@0.05h %",
                    "cov@0.1h %",
                    "cov@0.25h %",
                    "accuracy mean h",
                    "accuracy p99 h",
                    "area ratio"});
  if (kWithCgal)
    titles.emplace_back ("intersecting pairs");
  return (titles);
}

/** The table's header and separator lines. */
void
printHeader (bool with_gt)
{
  std::string header = "| method |", separator = "|---|";
  for (const std::string& title : columnTitles (with_gt)) {
    header += " " + title + " |";
    separator += "---:|";
  }
  std::printf ("%s\n%s\n", header.c_str(), separator.c_str());
}

/** " value |" appended to \a row, \a value printed by \a format. */
template <typename Value>
void
appendCell (std::string& row, const char* format, Value value)
{
  char cell[64];
  std::snprintf (cell, sizeof (cell), format, value);
  row += " ";
  row += cell;
  row += " |";
}

/** " value |" appended to \a row, \a value printed by \a format, or kNoFigure when it
 * is not finite. */
void
appendFigure (std::string& row, const char* format, double value)
{
  if (std::isfinite (value))
    appendCell (row, format, value);
  else
    appendCell (row, "%s", kNoFigure);
}

/** One table row: time, speed-up, counts and the metrics of fan_mesh_tools against
 * \a reference (with its ground truth, against it; with CGAL, the intersecting pairs).
 */
void
printRow (const Method& method, double gp3_seconds, const Reference& reference)
{
  const fan_mesh_tools::TriangleSoup* gt = reference.gt;
  const double seconds = fan_mesh_tools::median (method.times);
  const fan_mesh_tools::TriangleSoup soup =
      fan_mesh_tools::toTriangleSoup (method.mesh);
  const auto q = gt ? fan_mesh_tools::evaluateAgainstMesh (soup, *gt)
                    : fan_mesh_tools::evaluateTopology (soup);
  const fan_mesh_tools::MeshTopology& t = q.topology;
  std::string row = "| " + method.name + " |";
  appendCell (row, "%.3f", seconds);
  appendCell (row, "%.2fx", gp3_seconds / seconds);
  appendCell (row, "%zu", q.triangles);
  appendCell (row, "%.2f", static_cast<double> (q.triangles) / reference.points);
  appendCell (row, "%s", method.centers.c_str());
  appendCell (row, "%.1f", q.regular_pct);
  appendCell (row, "%zu", q.duplicate_triangles);
  appendCell (row, "%.3f", t.nonmanifold_edge_pct);
  appendCell (row, "%.3f", t.boundary_edge_pct);
  appendCell (row, "%.3f", t.nonmanifold_vertex_pct);
  appendCell (row, "%.3f", t.inconsistent_edge_pct);
  appendCell (row, "%zu", t.components);
  appendCell (row, "%zu", t.boundary_loops);
  appendCell (row, "%.4g", t.area);
  appendFigure (row,
                "%.2f",
                reference.sensor
                    ? 100.0 * fan_mesh_tools::veilShare (soup, *reference.sensor)
                    : kNaN);
  const fan_mesh_tools::SpikeRatios spikes =
      reference.spacing ? fan_mesh_tools::spikeRatios (soup, *reference.spacing)
                        : fan_mesh_tools::SpikeRatios{kNaN, kNaN, 0};
  appendFigure (row, "%.2f", spikes.p99);
  appendFigure (row, "%.2f", spikes.max);
  if (gt) {
    appendCell (row, "%.2f", q.coverage_005h_pct);
    appendCell (row, "%.2f", q.coverage_01h_pct);
    appendCell (row, "%.2f", q.coverage_025h_pct);
    appendCell (row, "%.3f", q.accuracy_mean_h);
    appendCell (row, "%.3f", q.accuracy_p99_h);
    appendCell (row, "%.4f", t.area_ratio);
  }
  if (kWithCgal)
    appendCell (row, "%zu", intersectingPairs (soup));
  std::printf ("%s\n", row.c_str());
}

} // namespace

std::size_t
intersectingPairs ([[maybe_unused]] const fan_mesh_tools::TriangleSoup& soup)
{
#ifdef PCL_FAN_MESH_WITH_CGAL
  return (fan_mesh_tools::countIntersectingTrianglePairs (soup).pairs);
#else
  return (0);
#endif
}

void
printTable (const std::vector<Method>& methods,
            std::size_t gp3_row,
            const Reference& reference)
{
  printHeader (reference.gt != nullptr);
  const double gp3_seconds = fan_mesh_tools::median (methods[gp3_row].times);
  for (const Method& method : methods)
    printRow (method, gp3_seconds, reference);
}
} // namespace pcl_fan_mesh_compare
