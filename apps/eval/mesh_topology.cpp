/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/mesh_topology.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace fan_mesh_tools {
namespace {

/** Union-find over 0 .. n - 1 with path halving; a set's root is its smallest member,
 * so the figures do not depend on the order of the joins. */
class DisjointSets {
public:
  explicit DisjointSets (std::size_t n) : parent_ (n)
  {
    std::iota (parent_.begin(), parent_.end(), 0u);
  }

  std::uint32_t
  find (std::uint32_t x)
  {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return (x);
  }

  void
  join (std::uint32_t a, std::uint32_t b)
  {
    a = find (a);
    b = find (b);
    if (a != b)
      parent_[std::max (a, b)] = std::min (a, b);
  }

  /** Whether \a x is the root of its set: each set has one. */
  bool
  isRoot (std::uint32_t x) const
  {
    return (parent_[x] == x);
  }

private:
  std::vector<std::uint32_t> parent_;
};

/** A directed edge of a triangle: corner 3 f + k runs from vertex k of triangle f to
 * vertex (k + 1) % 3, as eval_mesh.py's face order (0, 1), (1, 2), (2, 0). */
struct DirectedEdge {
  std::uint32_t from, to;
};

DirectedEdge
directedEdge (const std::vector<Triangle>& triangles, std::uint32_t corner)
{
  const Triangle& t = triangles[corner / 3];
  return {t[corner % 3], t[(corner % 3 + 1) % 3]};
}

/** Calls visit (low, high, corners, count) once per undirected edge (low <= high), with
 * the \a count corners whose directed edges it is, ascending: a counting sort by the
 * low vertex (below \a n), then a sort of the few edges under each. */
template <typename Visit>
void
forEachEdge (const std::vector<Triangle>& triangles, std::size_t n, Visit visit)
{
  std::vector<std::uint32_t> start (n + 1, 0);
  const std::uint32_t corners = static_cast<std::uint32_t> (3 * triangles.size());
  for (std::uint32_t c = 0; c < corners; ++c) {
    const DirectedEdge e = directedEdge (triangles, c);
    ++start[std::min (e.from, e.to) + 1];
  }
  std::partial_sum (start.begin(), start.end(), start.begin());
  // (high vertex, corner): sorted, the corners of one edge are adjacent and ascending
  std::vector<std::uint64_t> keyed (corners);
  std::vector<std::uint32_t> cursor (start.begin(), start.end() - 1);
  for (std::uint32_t c = 0; c < corners; ++c) {
    const DirectedEdge e = directedEdge (triangles, c);
    keyed[cursor[std::min (e.from, e.to)]++] =
        (static_cast<std::uint64_t> (std::max (e.from, e.to)) << 32) | c;
  }
  std::vector<std::uint32_t> run;
  for (std::uint32_t low = 0; low < n; ++low) {
    std::sort (keyed.begin() + start[low], keyed.begin() + start[low + 1]);
    for (std::uint32_t i = start[low], j; i < start[low + 1]; i = j) {
      const std::uint32_t high = static_cast<std::uint32_t> (keyed[i] >> 32);
      run.clear();
      for (j = i; j < start[low + 1] && (keyed[j] >> 32) == high; ++j)
        run.push_back (static_cast<std::uint32_t> (keyed[j]));
      visit (low, high, run.data(), run.size());
    }
  }
}

/** Position of the first corner of triangle \a f at vertex \a v (3 f + k), as
 * eval_mesh.py's corner (). */
std::uint32_t
cornerAt (const std::vector<Triangle>& triangles, std::uint32_t f, std::uint32_t v)
{
  const Triangle& t = triangles[f];
  return (3 * f + (t[0] == v ? 0 : t[1] == v ? 1 : 2));
}

/** What the edges tell: their counts, the joins of triangles, of corners and of
 * boundary vertices, and the vertices on edges of more than two triangles. */
struct EdgeUsage {
  explicit EdgeUsage (std::size_t triangles, std::size_t n)
  : faces (triangles)
  , corners (3 * triangles)
  , boundary (n)
  , on_boundary (n, 0)
  , on_nonmanifold_edge (n, 0)
  {}

  std::size_t edges = 0, boundary_edges = 0, nonmanifold_edges = 0, paired_edges = 0,
              inconsistent_edges = 0;
  DisjointSets faces, corners, boundary;
  std::vector<unsigned char> on_boundary, on_nonmanifold_edge;
};

EdgeUsage
tallyEdges (const std::vector<Triangle>& triangles, std::size_t n)
{
  EdgeUsage u (triangles.size(), n);
  forEachEdge (triangles,
               n,
               [&] (std::uint32_t low,
                    std::uint32_t high,
                    const std::uint32_t* corners,
                    std::size_t count) {
                 ++u.edges;
                 if (count == 1) {
                   ++u.boundary_edges;
                   u.boundary.join (low, high);
                   u.on_boundary[low] = u.on_boundary[high] = 1;
                   return;
                 }
                 if (count > 2) {
                   ++u.nonmanifold_edges;
                   u.on_nonmanifold_edge[low] = u.on_nonmanifold_edge[high] = 1;
                   return;
                 }
                 ++u.paired_edges;
                 const DirectedEdge a = directedEdge (triangles, corners[0]),
                                    b = directedEdge (triangles, corners[1]);
                 u.inconsistent_edges += (a.from == b.from && a.to == b.to) ? 1 : 0;
                 const std::uint32_t fa = corners[0] / 3, fb = corners[1] / 3;
                 u.faces.join (fa, fb);
                 for (const std::uint32_t v : {low, high})
                   u.corners.join (cornerAt (triangles, fa, v),
                                   cornerAt (triangles, fb, v));
               });
  return (u);
}

/** Used vertices, and of them the non-manifold ones: more than one set of joined
 * corners, or on an edge of more than two triangles. */
void
countFans (const std::vector<Triangle>& triangles,
           std::size_t n,
           EdgeUsage& usage,
           MeshTopology& topology)
{
  constexpr std::uint32_t kNone = ~0u;
  std::vector<std::uint32_t> first_fan (n, kNone);
  std::vector<unsigned char> bad (usage.on_nonmanifold_edge);
  for (std::uint32_t c = 0; c < 3 * triangles.size(); ++c) {
    const std::uint32_t v = triangles[c / 3][c % 3], fan = usage.corners.find (c);
    if (first_fan[v] == kNone) {
      first_fan[v] = fan;
      ++topology.used_vertices;
    }
    else if (first_fan[v] != fan)
      bad[v] = 1;
  }
  const std::size_t nonmanifold = std::count (bad.begin(), bad.end(), 1);
  topology.nonmanifold_vertex_pct =
      100.0 * static_cast<double> (nonmanifold) /
      static_cast<double> (std::max<std::size_t> (topology.used_vertices, 1));
}

} // namespace

double
surfaceArea (const TriangleSoup& mesh)
{
  double area = 0.0;
  for (const Triangle& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    area += 0.5 * (mesh.vertices[t[1]].cast<double>() - a)
                      .cross (mesh.vertices[t[2]].cast<double>() - a)
                      .norm();
  }
  return (area);
}

MeshTopology
measureTopology (const TriangleSoup& mesh)
{
  MeshTopology topology;
  if (mesh.triangles.empty()) {
    topology.boundary_edge_pct = 100.0;
    return (topology);
  }
  std::size_t n = mesh.vertices.size();
  for (const Triangle& t : mesh.triangles)
    n = std::max<std::size_t> (n, *std::max_element (t.begin(), t.end()) + 1);
  EdgeUsage usage = tallyEdges (mesh.triangles, n);
  topology.edges = usage.edges;
  topology.boundary_edge_pct = 100.0 * usage.boundary_edges / usage.edges;
  topology.nonmanifold_edge_pct = 100.0 * usage.nonmanifold_edges / usage.edges;
  topology.inconsistent_edge_pct =
      usage.paired_edges == 0 ? 0.0
                              : 100.0 * usage.inconsistent_edges / usage.paired_edges;
  countFans (mesh.triangles, n, usage, topology);
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
    topology.components += usage.faces.isRoot (f) ? 1 : 0;
  for (std::uint32_t v = 0; v < n; ++v)
    topology.boundary_loops +=
        (usage.on_boundary[v] && usage.boundary.isRoot (v)) ? 1 : 0;
  topology.area = surfaceArea (mesh);
  return (topology);
}

MeshTopology
measureTopology (const TriangleSoup& mesh, const TriangleSoup& ground_truth)
{
  MeshTopology topology = measureTopology (mesh);
  const double truth = surfaceArea (ground_truth);
  topology.area_ratio = truth > 0.0 ? topology.area / truth : 0.0;
  return (topology);
}
} // namespace fan_mesh_tools
