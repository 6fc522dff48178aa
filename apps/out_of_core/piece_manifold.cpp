/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "out_of_core/piece_manifold.h"

#include <pcl/fan_mesh/fans_around.h>
#include <pcl/fan_mesh/vertex_components.h>
#include <pcl/surface/fan_mesh/manifold_mesh.h>
#include <pcl/surface/fan_mesh_tiler.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <unordered_map>

namespace {
using Triangle = std::array<pcl::index_t, 3>;

/** The tiles holding \a p (its core and the halos it lies in), into \a tiles. */
void
tilesHolding (const pcl::fan_mesh::TileGrid& grid,
              const Eigen::Vector3f& p,
              std::vector<std::uint32_t>& tiles)
{
  tiles.clear();
  grid.forEachPiece (p, [&] (std::uint32_t tile, bool) { tiles.push_back (tile); });
}

/** Of \a mesh (over \a points points, its first \a fixed triangles given already), the
 * new triangles to give: those \a chosen, grown and then trimmed so that at every point
 * the given triangles form one fan (as the piece's own do). Where the chosen ones and
 * the fixed ones would form several at a point, the piece's other triangles there are
 * chosen too (none at a \a blocked point); where that still leaves several, only the
 * fans with a fixed triangle keep their new ones, or without any the largest fan. */
std::vector<std::uint8_t>
oneFanSelection (const pcl::fan_mesh::TriangleList& mesh,
                 std::size_t fixed,
                 std::size_t points,
                 std::vector<std::uint8_t> chosen,
                 const std::vector<std::uint8_t>& blocked)
{
  // The triangles at each point.
  std::vector<std::size_t> first (points + 1, 0);
  for (const Triangle& t : mesh)
    for (const pcl::index_t v : t)
      ++first[v + 1];
  std::partial_sum (first.begin(), first.end(), first.begin());
  std::vector<std::uint32_t> at (first.back());
  std::vector<std::size_t> next (first.begin(), first.end() - 1);
  for (std::uint32_t t = 0; t < mesh.size(); ++t)
    for (const pcl::index_t v : mesh[t])
      at[next[v]++] = t;
  const auto given = [&] (std::uint32_t t) { return (t < fixed || chosen[t]); };
  std::vector<std::uint32_t> around, fan_of;
  // The given triangles at v, and their fans.
  const auto fansAt = [&] (pcl::index_t v) {
    around.clear();
    for (std::size_t i = first[v]; i < first[v + 1]; ++i)
      if (given (at[i]))
        around.push_back (at[i]);
    return (pcl::fan_mesh::fansAround (
        v,
        around.size(),
        [&] (std::size_t i) -> const Triangle& { return (mesh[around[i]]); },
        fan_of));
  };
  std::vector<pcl::index_t> work;
  const auto queueChosen = [&] {
    for (std::size_t t = fixed; t < mesh.size(); ++t)
      if (chosen[t])
        work.insert (work.end(), mesh[t].begin(), mesh[t].end());
  };
  std::vector<std::uint8_t> grown (points, 0);
  queueChosen();
  while (!work.empty()) {
    const pcl::index_t v = work.back();
    work.pop_back();
    if (grown[v] || fansAt (v) < 2)
      continue;
    grown[v] = 1;
    for (std::size_t i = first[v]; i < first[v + 1]; ++i) {
      const std::uint32_t t = at[i];
      const Triangle& w = mesh[t];
      if (given (t) || blocked[w[0]] || blocked[w[1]] || blocked[w[2]])
        continue;
      chosen[t] = 1;
      work.insert (work.end(), w.begin(), w.end());
    }
  }
  queueChosen();
  while (!work.empty()) {
    const pcl::index_t v = work.back();
    work.pop_back();
    const std::size_t fans = fansAt (v);
    if (fans < 2)
      continue;
    std::vector<std::size_t> size (fans, 0);
    std::vector<std::uint8_t> keeps (fans, 0);
    for (std::size_t i = 0; i < around.size(); ++i) {
      ++size[fan_of[i]];
      keeps[fan_of[i]] |= around[i] < fixed;
    }
    if (std::none_of (keeps.begin(), keeps.end(), [] (std::uint8_t k) { return (k); }))
      keeps[std::max_element (size.begin(), size.end()) - size.begin()] = 1;
    for (std::size_t i = 0; i < around.size(); ++i)
      if (!keeps[fan_of[i]]) {
        chosen[around[i]] = 0;
        work.insert (work.end(), mesh[around[i]].begin(), mesh[around[i]].end());
      }
  }
  return (chosen);
}
} // namespace

bool
fan_mesh_tools::meshPieceManifold (
    const pcl::FanMeshReconstruction<pcl::PointXYZ>& reconstruction,
    const LoadedPiece& piece,
    const Eigen::Vector3f& lower,
    const Eigen::Vector3f& upper,
    const std::vector<GivenTriangle>& given,
    const std::vector<std::pair<std::uint32_t, bool>>& given_components,
    const PieceSeams& seams,
    PieceManifold& out)
{
  out = PieceManifold();
  using Tiler = pcl::FanMeshTiler<pcl::PointXYZ>;
  // The given triangles in the piece's indices: the fixed ones.
  // (The piece's points are in cloud order: their cloud indices ascend.)
  const auto localOf = [&] (std::int32_t cloud_index) -> pcl::index_t {
    const auto index = static_cast<std::uint32_t> (cloud_index);
    const auto found =
        std::lower_bound (piece.cloud_index.begin(), piece.cloud_index.end(), index);
    return (found != piece.cloud_index.end() && *found == index
                ? static_cast<pcl::index_t> (found - piece.cloud_index.begin())
                : -1);
  };
  const auto fixed = std::make_shared<pcl::fan_mesh::FixedTriangles>();
  std::vector<std::uint32_t> given_of;
  // A point of a given triangle that reaches out of the piece: its triangles are not
  // all known here, and the piece gives none at it.
  std::vector<std::uint8_t> unknown_star (piece.cloud.size(), 0);
  for (std::uint32_t g = 0; g < given.size(); ++g) {
    Triangle t;
    for (int c = 0; c < 3; ++c)
      t[c] = localOf (given[g].vertices[c]);
    if (t[0] < 0 || t[1] < 0 || t[2] < 0) {
      for (const pcl::index_t v : t)
        if (v >= 0)
          unknown_star[v] = 1;
      continue;
    }
    fixed->triangles.push_back (t);
    fixed->components.push_back (given_components[g].first);
    fixed->reversed.push_back (given_components[g].second);
    given_of.push_back (g);
  }
  const std::size_t fixed_count = fixed->triangles.size();
  out.given_used = fixed_count;
  Tiler::TriangleList mesh;
  Tiler::meshPieceAround (reconstruction, piece.cloud, lower, upper, fixed, mesh);
  if (mesh.size() < fixed_count)
    return (false); // the reconstruction refused the piece
  const pcl::fan_mesh::PointPositions positions (piece.cloud);
  pcl::fan_mesh::manifold::VertexComponents components (piece.cloud.size());
  for (const Triangle& t : mesh)
    components.join (t);
  const auto componentOf = [&] (std::size_t t) {
    return (components.root (mesh[t][0]));
  };

  // The new triangles the piece gives: those of its core, and those of earlier cores
  // within 3/4 of the halo of it.
  const pcl::fan_mesh::TileGrid& grid = *seams.grid;
  const auto streamed = [&] (pcl::index_t v) {
    return (
        Eigen::Vector3f ((positions[v].cast<double>() + seams.offset).cast<float>()));
  };
  const double reach = 0.5625 * grid.halo() * grid.halo(); // (3/4 of the halo)^2
  const auto inCore = [&] (const Triangle& t) {
    return (piece.core[t[0]] || piece.core[t[1]] || piece.core[t[2]]);
  };
  // The points of the triangles given for sure: the fixed ones, and the new ones of
  // the core.
  std::vector<std::uint8_t> meshed (piece.cloud.size(), 0);
  for (std::size_t t = 0; t < mesh.size(); ++t)
    if (t < fixed_count || inCore (mesh[t]))
      for (const pcl::index_t v : mesh[t])
        meshed[v] = 1;
  const auto gives = [&] (const Triangle& t) {
    if (unknown_star[t[0]] || unknown_star[t[1]] || unknown_star[t[2]])
      return (false);
    if (inCore (t))
      return (true);
    // Between those only: a point an earlier piece left out of its mesh is not covered
    // again here.
    return (std::all_of (t.begin(), t.end(), [&] (pcl::index_t v) {
      const Eigen::Vector3f p = streamed (v);
      return (meshed[v] && seams.meshed_before (grid.coreTile (p)) &&
              grid.sqrDistanceToTile (p, seams.tile) <= reach);
    }));
  };
  std::vector<std::uint8_t> chosen (mesh.size(), 0);
  for (std::size_t t = fixed_count; t < mesh.size(); ++t)
    chosen[t] = gives (mesh[t]);
  chosen = oneFanSelection (
      mesh, fixed_count, piece.cloud.size(), std::move (chosen), unknown_star);
  // Parts: the components with a triangle given, numbered in order of their first.
  std::unordered_map<pcl::index_t, std::uint32_t> part_of;
  std::vector<std::uint32_t> part (mesh.size(), ~0u);
  for (std::size_t t = fixed_count; t < mesh.size(); ++t)
    if (chosen[t])
      part[t] =
          part_of.emplace (componentOf (t), static_cast<std::uint32_t> (part_of.size()))
              .first->second;
  out.part_sizes.assign (part_of.size(), 0);
  out.part_figures.assign (part_of.size(), PartFigures());
  for (std::size_t t = fixed_count; t < mesh.size(); ++t)
    if (part[t] != ~0u) {
      ++out.part_sizes[part[t]];
      const Triangle& v = mesh[t];
      out.part_figures[part[t]].add (streamed (v[0]).cast<double>(),
                                     streamed (v[1]).cast<double>(),
                                     streamed (v[2]).cast<double>(),
                                     seams.viewpoint);
    }
  // A given triangle the mesh turned runs against its part here; one link per part and
  // given part.
  for (std::size_t t = 0; t < fixed_count; ++t) {
    const auto found = part_of.find (componentOf (t));
    if (found != part_of.end())
      out.links.push_back (
          {found->second, given[given_of[t]].part, mesh[t] != fixed->triangles[t]});
  }
  const auto pairOf = [] (const PieceManifold::Link& l) {
    return (std::make_pair (l.part, l.given_part));
  };
  std::stable_sort (
      out.links.begin(), out.links.end(), [&] (const auto& a, const auto& b) {
        return (pairOf (a) < pairOf (b));
      });
  out.links.erase (std::unique (out.links.begin(),
                                out.links.end(),
                                [&] (const auto& a, const auto& b) {
                                  return (pairOf (a) == pairOf (b));
                                }),
                   out.links.end());
  // The triangles, part after part, and the later pieces that hold each.
  std::vector<std::size_t> first (out.part_sizes.size() + 1, 0);
  for (std::size_t p = 0; p < out.part_sizes.size(); ++p)
    first[p + 1] = first[p] + out.part_sizes[p];
  out.triangles.resize (first.back());
  std::vector<std::uint32_t> holding, later;
  for (std::size_t t = fixed_count; t < mesh.size(); ++t) {
    if (part[t] == ~0u)
      continue;
    const auto at = static_cast<std::uint32_t> (first[part[t]]++);
    const Triangle& v = mesh[t];
    for (int c = 0; c < 3; ++c)
      out.triangles[at][c] = static_cast<std::int32_t> (piece.cloud_index[v[c]]);
    // Every later piece holding one of its points learns of it.
    later.clear();
    for (const pcl::index_t c : v) {
      tilesHolding (grid, streamed (c), holding);
      for (const std::uint32_t tile : holding)
        if (tile != seams.tile && seams.meshed_after (tile))
          later.push_back (tile);
    }
    std::sort (later.begin(), later.end());
    later.erase (std::unique (later.begin(), later.end()), later.end());
    for (const std::uint32_t tile : later)
      out.routes.push_back ({at, tile});
  }
  return (true);
}
