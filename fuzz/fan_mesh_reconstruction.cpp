/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * libFuzzer target: pcl::FanMeshReconstruction on small clouds decoded from the input.
 * The first values choose the options, each within its valid range (output mode, K,
 * smoothing, an organized layout, a sensor origin, an index subset, ...); the rest are
 * points: lattice points, grids (planes and paraboloids, so that the fans have surfaces
 * to follow), rows, copies, near-copies, raw float bits and NaN, infinities, huge and
 * tiny values. For any input the mesh must hold what the class promises (checkMesh);
 * a property that does not hold aborts.
 */

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/surface/fan_mesh.h>
#include <pcl/point_types.h>

#include "temporary_input.h"
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Reconstruction = pcl::FanMeshReconstruction<pcl::PointXYZ>;

/** \brief The most points a decoded cloud has: a run stays fast. */
constexpr std::size_t max_points = 1024;

/** \brief The options of one run, decoded first. */
struct Options {
  bool manifold = true;
  int k = 8;
  bool smoothing = false;
  int smoothing_k = 12;
  int smoothing_iterations = 1;
  bool organized = false;
  int width = 1;
  bool sensor = false;
  bool image_grid = true;
  bool tsr = true;
  int max_hole_edges = 80;
  bool subset = false;
  bool both_overloads = false;
  float scale = 1.0f;
  std::array<float, 3> offset{0.0f, 0.0f, 0.0f};
};

Options
decodeOptions (FuzzedDataProvider& in)
{
  Options o;
  o.manifold = in.ConsumeBool();
  o.k = in.ConsumeIntegralInRange<int> (3, 64);
  o.smoothing = in.ConsumeBool();
  o.smoothing_k = in.ConsumeIntegralInRange<int> (2, 16);
  o.smoothing_iterations = in.ConsumeIntegralInRange<int> (0, 3);
  o.organized = in.ConsumeBool();
  o.width = in.ConsumeIntegralInRange<int> (1, 64);
  o.sensor = in.ConsumeBool();
  o.image_grid = in.ConsumeBool();
  o.tsr = !in.ConsumeBool();
  o.max_hole_edges = in.ConsumeIntegralInRange<int> (0, 100);
  o.subset = in.ConsumeBool();
  o.both_overloads = in.ConsumeBool();
  o.scale = std::ldexp (1.0f, in.ConsumeIntegralInRange<int> (-60, 60));
  for (float& v : o.offset)
    v = static_cast<float> (in.ConsumeIntegral<std::int16_t>()) * 16.0f * o.scale;
  return (o);
}

/** \brief A coordinate no lattice gives: NaN, infinities, the extremes of float. */
float
specialValue (FuzzedDataProvider& in)
{
  constexpr std::array<float, 10> values{std::numeric_limits<float>::quiet_NaN(),
                                         std::numeric_limits<float>::infinity(),
                                         -std::numeric_limits<float>::infinity(),
                                         std::numeric_limits<float>::max(),
                                         -std::numeric_limits<float>::max(),
                                         std::numeric_limits<float>::min(),
                                         std::numeric_limits<float>::denorm_min(),
                                         0.0f,
                                         -0.0f,
                                         1e30f};
  return (values[in.ConsumeIntegralInRange<std::size_t> (0, values.size() - 1)]);
}

/** \brief The points: each starts with a tag that says how the next points are made. */
Cloud::Ptr
decodePoints (FuzzedDataProvider& in, const Options& o)
{
  Cloud::Ptr cloud (new Cloud);
  const auto at = [&o] (float x, float y, float z) {
    return (pcl::PointXYZ (o.offset[0] + x * o.scale,
                           o.offset[1] + y * o.scale,
                           o.offset[2] + z * o.scale));
  };
  const auto lattice = [&in] () {
    return (static_cast<float> (in.ConsumeIntegral<std::int8_t>()));
  };
  while (in.remaining_bytes() > 0 && cloud->size() < max_points) {
    const std::uint8_t tag = in.ConsumeIntegral<std::uint8_t>() % 8;
    if (tag == 0 && !cloud->empty()) { // a copy
      cloud->push_back (
          (*cloud)[in.ConsumeIntegralInRange<std::size_t> (0, cloud->size() - 1)]);
    }
    else if (tag == 1) { // one special coordinate
      pcl::PointXYZ p = at (lattice(), lattice(), lattice());
      p.data[in.ConsumeIntegralInRange<int> (0, 2)] = specialValue (in);
      cloud->push_back (p);
    }
    else if (tag == 2) { // raw float bits
      const float x = in.ConsumeFloatingPoint<float>();
      const float y = in.ConsumeFloatingPoint<float>();
      cloud->push_back (pcl::PointXYZ (x, y, in.ConsumeFloatingPoint<float>()));
    }
    else if (tag == 3 && !cloud->empty()) { // a near-copy of the last point
      const pcl::PointXYZ& last = cloud->back();
      const float step = std::ldexp (1.0f, -in.ConsumeIntegralInRange<int> (8, 30));
      cloud->push_back (pcl::PointXYZ (last.x + lattice() * step * o.scale,
                                       last.y + lattice() * step * o.scale,
                                       last.z + lattice() * step * o.scale));
    }
    else if (tag == 4) { // a grid: a plane, or a paraboloid over it
      const int w = in.ConsumeIntegralInRange<int> (1, 32);
      const int h = in.ConsumeIntegralInRange<int> (1, 32);
      const float x0 = lattice(), y0 = lattice(), z0 = lattice();
      const float curvature = lattice() / 256.0f;
      for (int j = 0; j < h && cloud->size() < max_points; ++j)
        for (int i = 0; i < w && cloud->size() < max_points; ++i) {
          const float u = i - 0.5f * w, v = j - 0.5f * h;
          cloud->push_back (at (x0 + i, y0 + j, z0 + curvature * (u * u + v * v)));
        }
    }
    else if (tag == 5) { // a row from a lattice point
      const int n = in.ConsumeIntegralInRange<int> (1, 64);
      const float x0 = lattice(), y0 = lattice(), z0 = lattice();
      const float dx = lattice() / 16.0f, dy = lattice() / 16.0f,
                  dz = lattice() / 16.0f;
      for (int i = 0; i < n && cloud->size() < max_points; ++i)
        cloud->push_back (at (x0 + i * dx, y0 + i * dy, z0 + i * dz));
    }
    else { // a lattice point
      const float x = lattice(), y = lattice();
      cloud->push_back (at (x, y, lattice()));
    }
  }
  if (o.organized && cloud->size() >= static_cast<std::size_t> (o.width)) {
    const std::size_t height = cloud->size() / o.width;
    cloud->resize (height * o.width);
    cloud->width = o.width;
    cloud->height = static_cast<std::uint32_t> (height);
  }
  cloud->is_dense = std::all_of (
      cloud->begin(), cloud->end(), [] (const auto& p) { return (pcl::isFinite (p)); });
  return (cloud);
}

/** \brief What reconstruct promises for any input: triangles of 3 distinct vertices,
 * each a finite point of the input (and of the index subset, when there is one), no
 * triangle twice after the TSR, and in manifold mode no edge in more than two
 * triangles nor twice in one direction. */
void
checkMesh (const Options& o,
           const Cloud& cloud,
           const pcl::IndicesPtr& subset,
           const pcl::PolygonMesh& mesh,
           const pcl::FanMeshStatistics& statistics)
{
  using fan_mesh_fuzz::fail;
  if (static_cast<std::size_t> (mesh.cloud.width) * mesh.cloud.height != cloud.size())
    fail ("the output cloud is not the input's size");
  if (mesh.polygons.size() != statistics.triangles)
    fail ("the statistics count other triangles than the mesh has");
  std::vector<bool> allowed (cloud.size(), !subset);
  if (subset)
    for (const pcl::index_t i : *subset)
      if (i >= 0 && static_cast<std::size_t> (i) < cloud.size())
        allowed[i] = true;
  std::set<std::array<pcl::index_t, 3>> triangles;
  std::map<std::pair<pcl::index_t, pcl::index_t>, int> directed;
  std::map<std::pair<pcl::index_t, pcl::index_t>, int> undirected;
  for (const pcl::Vertices& polygon : mesh.polygons) {
    if (polygon.vertices.size() != 3)
      fail ("a polygon is no triangle");
    std::array<pcl::index_t, 3> t;
    for (int c = 0; c < 3; ++c) {
      const auto v = static_cast<pcl::index_t> (polygon.vertices[c]);
      if (v < 0 || static_cast<std::size_t> (v) >= cloud.size())
        fail ("a vertex index is outside the cloud");
      if (!allowed[v])
        fail ("a vertex is outside the index subset");
      if (!pcl::isFinite (cloud[v]))
        fail ("a vertex is a non-finite point");
      t[c] = v;
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      fail ("a triangle repeats a vertex");
    if (o.manifold)
      for (int c = 0; c < 3; ++c) {
        const pcl::index_t a = t[c], b = t[(c + 1) % 3];
        if (++directed[{a, b}] > 1)
          fail ("an edge of the manifold mesh runs twice in one direction");
        if (++undirected[{std::min (a, b), std::max (a, b)}] > 2)
          fail ("an edge of the manifold mesh is in more than two triangles");
      }
    std::sort (t.begin(), t.end());
    if ((o.tsr || o.manifold) && !triangles.insert (t).second)
      fail ("a triangle is in the mesh twice");
  }
}
} // namespace

extern "C" int
LLVMFuzzerInitialize (int*, char***)
{
  pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
  return (0);
}

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  FuzzedDataProvider in (data, size);
  const Options o = decodeOptions (in);
  // The subset: every stride-th point, and a few raw values mapped onto the cloud once
  // its size is known.
  std::size_t subset_stride = 1;
  std::vector<std::uint16_t> subset_values;
  if (o.subset) {
    subset_stride = in.ConsumeIntegralInRange<std::size_t> (1, 4);
    subset_values.resize (in.ConsumeIntegralInRange<std::size_t> (0, 8));
  }
  for (std::uint16_t& v : subset_values)
    v = in.ConsumeIntegral<std::uint16_t>();
  std::array<float, 3> sensor{0.0f, 0.0f, 0.0f};
  if (o.sensor)
    for (float& v : sensor)
      v = in.ConsumeBool()
              ? specialValue (in)
              : static_cast<float> (in.ConsumeIntegral<std::int8_t>()) * 4.0f * o.scale;
  const Cloud::Ptr cloud = decodePoints (in, o);
  if (o.sensor)
    cloud->sensor_origin_ = Eigen::Vector4f (sensor[0], sensor[1], sensor[2], 0.0f);

  Reconstruction fan_mesh;
  fan_mesh.setInputCloud (cloud);
  pcl::IndicesPtr subset;
  if (o.subset) { // raw values -1 to size: the ends are outside the cloud
    subset.reset (new pcl::Indices);
    for (std::size_t i = 0; i < cloud->size(); i += subset_stride)
      subset->push_back (static_cast<pcl::index_t> (i));
    for (const std::uint16_t v : subset_values)
      subset->push_back (static_cast<pcl::index_t> (v % (cloud->size() + 2)) - 1);
    fan_mesh.setIndices (subset);
  }
  fan_mesh.setOutputMode (o.manifold ? Reconstruction::OutputMode::manifold
                                     : Reconstruction::OutputMode::fans);
  fan_mesh.setK (o.k);
  fan_mesh.setUseImageGrid (o.image_grid);
  fan_mesh.setUseTriangleSelectionRecord (o.tsr);
  fan_mesh.setMaximumHoleSize (o.max_hole_edges);
  fan_mesh.setNumberOfThreads (1);
  if (o.smoothing) {
    Reconstruction::SmoothingPtr smoothing (new Reconstruction::Smoothing);
    smoothing->setKSearch (o.smoothing_k);
    smoothing->setIterations (o.smoothing_iterations);
    smoothing->setNumberOfThreads (1);
    fan_mesh.setSmoothing (smoothing);
  }
  pcl::PolygonMesh mesh;
  fan_mesh.reconstruct (mesh);
  checkMesh (o, *cloud, subset, mesh, fan_mesh.getStatistics());
  if (o.both_overloads) { // the same triangles, in the same order, as plain triples
    Reconstruction::TriangleList triangles;
    fan_mesh.reconstruct (triangles);
    if (triangles.size() != mesh.polygons.size())
      fan_mesh_fuzz::fail ("the two reconstruct overloads give different counts");
    for (std::size_t i = 0; i < triangles.size(); ++i)
      for (int c = 0; c < 3; ++c)
        if (static_cast<pcl::index_t> (mesh.polygons[i].vertices[c]) != triangles[i][c])
          fan_mesh_fuzz::fail ("the two reconstruct overloads give other triangles");
  }
  return (0);
}
