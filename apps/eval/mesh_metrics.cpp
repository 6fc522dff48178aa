/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Mesh quality metrics, the C++ twin of tools/eval_mesh.py.
 */

#include "eval/mesh_metrics.h"

#include <pcl/common/point_tests.h>

#include "eval/cell_item_index.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <numeric>
#include <random>

namespace fan_mesh_tools {
using namespace detail;
namespace {

constexpr double kPi = 3.14159265358979323846;

double
triangleArea (const std::vector<Eigen::Vector3f>& v, const Triangle& t)
{
  const Eigen::Vector3d a = vertex (v, t[0]);
  return 0.5 * (vertex (v, t[1]) - a).cross (vertex (v, t[2]) - a).norm();
}

double
sequentialMean (const std::vector<double>& values)
{
  double sum = 0.0;
  for (const double v : values)
    sum += v;
  return values.empty() ? kInf : sum / static_cast<double> (values.size());
}

/** numpy angle of triangle corner p (in degrees), with eval_mesh.py's 1e-300 guard. */
double
cornerAngle (const Eigen::Vector3d& p,
             const Eigen::Vector3d& q,
             const Eigen::Vector3d& r)
{
  const Eigen::Vector3d u = q - p, w = r - p;
  const double c = u.dot (w) / (u.norm() * w.norm() + 1e-300);
  return std::acos (std::clamp (c, -1.0, 1.0)) * (180.0 / kPi);
}

Triangle
sortedKey (const Triangle& t)
{
  Triangle k = t;
  std::sort (k.begin(), k.end());
  return k;
}

/** The points in a grid of the given cell size, filled in cell order. */
CellItemIndex
bucketPoints (const std::vector<Eigen::Vector3f>& points,
              const Eigen::AlignedBox3d& box,
              double cell)
{
  CellItemIndex g (box, cell);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed (points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i)
    keyed[i] = {packKey (g.cellOf (points[i].cast<double>())), i};
  std::sort (keyed.begin(), keyed.end());
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < keyed.size(); ++i)
    distinct += (i == 0 || keyed[i].first != keyed[i - 1].first) ? 1 : 0;
  g.fill (
      [&keyed] (auto visit) {
        for (const auto& [key, i] : keyed)
          visit (key, i);
      },
      distinct);
  return g;
}

/** Cells of the points with 4 to 32 points per occupied cell where possible; starts
 * from the spacing of a surface, about extent / sqrt (n). */
CellItemIndex
spacingCells (const std::vector<Eigen::Vector3f>& points)
{
  Eigen::AlignedBox3d box;
  for (const auto& p : points)
    box.extend (p.cast<double>());
  const double extent = box.diagonal().maxCoeff(), min_cell = extent / (1 << 20);
  double cell = std::max (
      4.0 * extent / std::sqrt (static_cast<double> (points.size())), min_cell);
  if (!(cell > 0.0))
    cell = 1.0; // all points equal
  CellItemIndex g = bucketPoints (points, box, cell);
  int direction = 0;
  for (int i = 0; i < 12; ++i) {
    const auto occupied = std::count_if (
        g.keys.begin(), g.keys.end(), [] (std::uint64_t k) { return k != kEmptyKey; });
    const double per_cell = static_cast<double> (points.size()) / occupied;
    if (per_cell < 4.0 && direction >= 0)
      direction = 1, cell *= 2.0;
    else if (per_cell > 32.0 && direction <= 0 && cell > 2.0 * min_cell)
      direction = -1, cell *= 0.5;
    else
      break;
    g = bucketPoints (points, box, cell);
  }
  return g;
}

/** Lengths of the runs of equal (first, rest) keys produced by emit (sink), which is
 * called twice: a counting sort by first (a vertex index below n), then a sort of the
 * few rests under each. */
template <typename Emit, typename Run>
void
countRuns (std::size_t n, Emit emit, Run run)
{
  std::vector<std::uint32_t> start (n + 1, 0);
  emit ([&start] (std::uint32_t first, std::uint64_t) { ++start[first + 1]; });
  std::partial_sum (start.begin(), start.end(), start.begin());
  std::vector<std::uint64_t> rest (start[n]);
  std::vector<std::uint32_t> cursor (start.begin(), start.end() - 1);
  emit ([&] (std::uint32_t first, std::uint64_t r) { rest[cursor[first]++] = r; });
  for (std::size_t v = 0; v < n; ++v) {
    std::sort (rest.begin() + start[v], rest.begin() + start[v + 1]);
    for (std::uint32_t i = start[v], j; i < start[v + 1]; i = j) {
      for (j = i + 1; j < start[v + 1] && rest[j] == rest[i]; ++j) {
      }
      run (j - i);
    }
  }
}

/** Duplicates (same vertex set) and degenerate triangles (a repeated vertex index). */
void
countDuplicates (const std::vector<Triangle>& triangles, MeshQuality& q)
{
  std::uint32_t n = 0;
  for (const auto& t : triangles) {
    n = std::max ({n, t[0] + 1, t[1] + 1, t[2] + 1});
    q.degenerate_triangles += (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ? 1 : 0;
  }
  countRuns (
      n,
      [&triangles] (auto sink) {
        for (const auto& t : triangles) {
          const Triangle k = sortedKey (t);
          sink (k[0], (static_cast<std::uint64_t> (k[1]) << 32) | k[2]);
        }
      },
      [&q] (std::uint32_t run) { q.duplicate_triangles += run - 1; });
}

/** Regular share and median of the smallest angles. */
void
measureAngles (const TriangleSoup& mesh, MeshQuality& q)
{
  const long long n = static_cast<long long> (mesh.triangles.size());
  std::vector<double> min_angle (n);
  std::vector<unsigned char> regular (n);
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < n; ++i) {
    const Triangle& t = mesh.triangles[i];
    const Eigen::Vector3d a = vertex (mesh.vertices, t[0]),
                          b = vertex (mesh.vertices, t[1]),
                          c = vertex (mesh.vertices, t[2]);
    const double angles[3] = {
        cornerAngle (a, b, c), cornerAngle (b, c, a), cornerAngle (c, a, b)};
    const auto [lo, hi] = std::minmax ({angles[0], angles[1], angles[2]});
    regular[i] = (lo >= 30.0 && hi <= 135.0) ? 1 : 0;
    min_angle[i] = lo;
  }
  std::size_t regular_count = 0;
  for (long long i = 0; i < n; ++i)
    regular_count += regular[i];
  q.regular_pct = 100.0 * regular_count / n;
  q.min_angle_median_deg = percentile (min_angle, 50.0);
}

/** eval_mesh.py's figures for a reconstruction without triangles. */
void
setNothingReconstructed (MeshQuality& q)
{
  q.coverage_005h_pct = q.coverage_01h_pct = q.coverage_025h_pct = 0.0;
  q.accuracy_mean_h = q.accuracy_p99_h = q.accuracy_max_h = q.completeness_p99_h = kInf;
}

/** Accuracy (recon samples to truth) and coverage / completeness (truth samples to
 * recon), in h. */
void
fillSampleFigures (std::vector<double>& accuracy,
                   std::vector<double>& completeness,
                   MeshQuality& q)
{
  q.accuracy_mean_h = sequentialMean (accuracy);
  q.accuracy_max_h =
      accuracy.empty() ? kInf : *std::max_element (accuracy.begin(), accuracy.end());
  q.accuracy_p99_h = percentile (accuracy, 99.0);
  const auto share = [&] (double t) {
    const auto hits = std::count_if (
        completeness.begin(), completeness.end(), [t] (double d) { return d <= t; });
    return completeness.empty() ? 0.0 : 100.0 * hits / completeness.size();
  };
  q.coverage_005h_pct = share (0.05);
  q.coverage_01h_pct = share (0.1);
  q.coverage_025h_pct = share (0.25);
  q.completeness_p99_h = percentile (completeness, 99.0);
}

/** Distances of points to a triangle set, in units of h. */
std::vector<double>
distancesInH (const TriangleDistance& surface,
              const std::vector<Eigen::Vector3f>& points,
              double h)
{
  const long long n = static_cast<long long> (points.size());
  std::vector<double> d (points.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (long long i = 0; i < n; ++i)
    d[i] = surface.distance (points[i]) / h;
  return d;
}

} // namespace

double
percentile (std::vector<double>& values, double q)
{
  if (values.empty())
    return kInf;
  const double pos = q / 100.0 * static_cast<double> (values.size() - 1);
  const std::size_t lo = static_cast<std::size_t> (std::floor (pos));
  std::nth_element (values.begin(), values.begin() + lo, values.end());
  const double v_lo = values[lo];
  if (lo + 1 >= values.size())
    return v_lo;
  const double v_hi = *std::min_element (values.begin() + lo + 1, values.end());
  return v_lo + (v_hi - v_lo) * (pos - static_cast<double> (lo));
}

double
meanSpacing (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  std::vector<Eigen::Vector3f> positions;
  positions.reserve (cloud.size());
  for (const auto& p : cloud)
    if (pcl::isFinite (p))
      positions.push_back (p.getVector3fMap());
  return meanSpacing (positions);
}

std::vector<double>
nearestDistances (const std::vector<Eigen::Vector3f>& points)
{
  if (points.size() < 2)
    return std::vector<double> (points.size(), kInf);
  const CellItemIndex g = spacingCells (points);
  std::vector<Eigen::Vector3f> sorted (
      points.size()); // in cell order: cells are contiguous
  for (std::size_t k = 0; k < sorted.size(); ++k)
    sorted[k] = points[g.items[k]];
  std::once_flag tree_once;
  std::unique_ptr<const CellTree> tree; // for isolated points only
  std::vector<double> nn (points.size());
  const long long n = static_cast<long long> (points.size());
#pragma omp parallel for schedule(dynamic, 4096)
  for (long long k = 0; k < n; ++k) {
    const Eigen::Vector3d p = sorted[k].cast<double>();
    const auto visit = [&] (std::int64_t slot, double& best) {
      for (std::uint32_t j = slot < 0 ? 0 : g.begin[slot]; slot >= 0 && j < g.end[slot];
           ++j)
        if (j != k)
          best = std::min (best, (sorted[j].cast<double>() - p).squaredNorm());
    };
    double best_squared = kInf;
    if (ringSearch (g, p, 3, best_squared, visit)) {
      nn[g.items[k]] = std::sqrt (best_squared);
      continue;
    }
    std::call_once (tree_once, [&] { tree = std::make_unique<const CellTree> (g); });
    nn[g.items[k]] = farSearch (g, *tree, p, best_squared, visit);
  }
  return nn;
}

double
meanSpacing (const std::vector<Eigen::Vector3f>& points)
{
  return points.size() < 2 ? 0.0 : sequentialMean (nearestDistances (points));
}

std::vector<Eigen::Vector3f>
sampleTriangles (const TriangleSoup& mesh, std::size_t n, std::uint32_t seed)
{
  std::vector<double> cdf (mesh.triangles.size());
  double total = 0.0;
  for (std::size_t i = 0; i < cdf.size(); ++i)
    cdf[i] = total += triangleArea (mesh.vertices, mesh.triangles[i]);
  std::vector<Eigen::Vector3f> out;
  if (!(total > 0.0))
    return out;
  out.reserve (n);
  std::mt19937 rng (seed);
  const auto uniform = [&rng] { return (rng() + 0.5) * 0x1.0p-32; }; // (0, 1)
  std::vector<double> pick (
      n); // sorted: one walk over the cdf, samples in triangle order
  for (auto& u : pick)
    u = uniform() * total;
  std::sort (pick.begin(), pick.end());
  std::size_t t = 0;
  for (const double u : pick) {
    while (t + 1 < cdf.size() && !(u < cdf[t]))
      ++t;
    const double s = std::sqrt (uniform()), r2 = uniform();
    const Triangle& tri = mesh.triangles[t];
    const Eigen::Vector3d p = vertex (mesh.vertices, tri[0]) * (1.0 - s) +
                              vertex (mesh.vertices, tri[1]) * (s * (1.0 - r2)) +
                              vertex (mesh.vertices, tri[2]) * (s * r2);
    out.emplace_back (p.cast<float>());
  }
  return out;
}

MeshQuality
evaluateTopology (const TriangleSoup& mesh)
{
  MeshQuality q;
  q.vertices = mesh.vertices.size();
  q.triangles = mesh.triangles.size();
  q.topology = measureTopology (mesh);
  if (mesh.triangles.empty())
    return q;
  q.tri_per_point = static_cast<double> (q.triangles) / q.vertices;
  countDuplicates (mesh.triangles, q);
  measureAngles (mesh, q);
  return q;
}

MeshQuality
evaluateAgainstMesh (const TriangleSoup& recon,
                     const TriangleSoup& ground_truth,
                     std::size_t samples,
                     double h_override)
{
  MeshQuality q = evaluateTopology (recon);
  q.spacing_h = h_override > 0.0 ? h_override : meanSpacing (ground_truth.vertices);
  const double gt_area = surfaceArea (ground_truth);
  q.topology.area_ratio = gt_area > 0.0 ? q.topology.area / gt_area : 0.0;
  if (recon.triangles.empty()) {
    setNothingReconstructed (q);
    return q;
  }
  const TriangleDistance truth (ground_truth), output (recon);
  std::vector<double> accuracy =
      distancesInH (truth, sampleTriangles (recon, samples, 1), q.spacing_h);
  std::vector<double> completeness =
      distancesInH (output, sampleTriangles (ground_truth, samples, 2), q.spacing_h);
  fillSampleFigures (accuracy, completeness, q);
  return q;
}

MeshQuality
evaluateAgainstShape (const TriangleSoup& recon,
                      const Shape& shape,
                      double h,
                      std::size_t samples)
{
  MeshQuality q = evaluateTopology (recon);
  q.spacing_h = h;
  q.topology.area_ratio = q.topology.area / shape.area();
  if (recon.triangles.empty()) {
    setNothingReconstructed (q);
    return q;
  }
  const std::vector<Eigen::Vector3f> recon_samples =
      sampleTriangles (recon, samples, 1);
  std::vector<double> accuracy (recon_samples.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < recon_samples.size(); ++i)
    accuracy[i] = std::abs (shape.signedDistance (recon_samples[i].cast<double>())) / h;
  std::vector<Eigen::Vector3f> truth_samples;
  truth_samples.reserve (samples);
  for (const auto& p : shape.sampleSurface (samples, 2))
    truth_samples.emplace_back (p.cast<float>());
  std::vector<double> completeness =
      distancesInH (TriangleDistance (recon), truth_samples, h);
  fillSampleFigures (accuracy, completeness, q);
  return q;
}

} // namespace fan_mesh_tools
