/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "eval/mesh_ray_caster.h"

#include "eval/ray_box.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fan_mesh_tools {

struct MeshRayCaster::TriangleCells {
  Eigen::AlignedBox3d box;
  Eigen::Array3i cells;
  Eigen::Array3d cell_size;
  std::vector<std::uint32_t>
      begin; ///< triangles of cell c: items[begin[c] .. begin[c+1])
  std::vector<std::uint32_t> items;
  std::vector<Eigen::Vector3d> a, e1, e2; ///< per triangle: a vertex and two edges

  std::size_t
  cellIndex (const Eigen::Array3i& c) const
  {
    return (static_cast<std::size_t> (c.z()) * cells.y() + c.y()) * cells.x() + c.x();
  }

  Eigen::Array3i
  cellOf (const Eigen::Vector3d& p) const
  {
    const Eigen::Array3d f = (p - box.min()).array() / cell_size;
    return f.floor().cast<int>().max (0).min (cells - 1);
  }

  /** Nearest hit of triangle i at t in [t_min, t_max]; updates t_max. */
  bool
  hit (std::uint32_t i,
       const Eigen::Vector3d& o,
       const Eigen::Vector3d& d,
       double t_min,
       double& t_max) const
  {
    const Eigen::Vector3d p = d.cross (e2[i]);
    const double det = e1[i].dot (p);
    if (std::abs (det) < 1e-300)
      return false;
    const double inv = 1.0 / det;
    const Eigen::Vector3d s = o - a[i];
    const double u = s.dot (p) * inv;
    if (u < 0.0 || u > 1.0)
      return false;
    const Eigen::Vector3d q = s.cross (e1[i]);
    const double v = d.dot (q) * inv;
    if (v < 0.0 || u + v > 1.0)
      return false;
    const double t = e2[i].dot (q) * inv;
    if (t < t_min || t > t_max)
      return false;
    t_max = t;
    return true;
  }
};

MeshRayCaster::MeshRayCaster (const TriangleSoup& mesh)
{
  auto grid = std::make_shared<TriangleCells>();
  for (const auto& v : mesh.vertices)
    grid->box.extend (v.cast<double>());
  const double diag =
      grid->box.isEmpty() ? 1.0 : std::max (grid->box.diagonal().norm(), 1e-12);
  if (!grid->box.isEmpty()) {
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant (1e-6 * diag);
    grid->box =
        Eigen::AlignedBox3d (grid->box.min() - margin, grid->box.max() + margin);
  }
  // About two triangles per cell on a closed surface: cells per axis from the triangle
  // count.
  const double per_axis =
      std::cbrt (std::max<double> (1.0, mesh.triangles.size())) * 1.5;
  const Eigen::Array3d extent = grid->box.isEmpty()
                                    ? Eigen::Array3d (Eigen::Array3d::Ones())
                                    : Eigen::Array3d (grid->box.diagonal().array());
  const double cell = std::max (extent.maxCoeff() / per_axis, 1e-12);
  grid->cells = (extent / cell).ceil().cast<int>().max (1).min (1024);
  grid->cell_size = extent / grid->cells.cast<double>();

  std::vector<std::uint32_t> count (static_cast<std::size_t> (grid->cells.prod()) + 1,
                                    0);
  std::vector<std::pair<Eigen::Array3i, Eigen::Array3i>> ranges;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(),
                          b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    grid->a.push_back (a);
    grid->e1.push_back (b - a);
    grid->e2.push_back (c - a);
    const Eigen::Array3i lo = grid->cellOf (a.cwiseMin (b).cwiseMin (c)),
                         hi = grid->cellOf (a.cwiseMax (b).cwiseMax (c));
    ranges.emplace_back (lo, hi);
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x)
          ++count[grid->cellIndex ({x, y, z}) + 1];
  }
  for (std::size_t c = 1; c < count.size(); ++c)
    count[c] += count[c - 1];
  grid->begin = count;
  grid->items.resize (count.back());
  for (std::uint32_t i = 0; i < ranges.size(); ++i) {
    const auto& [lo, hi] = ranges[i];
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x)
          grid->items[count[grid->cellIndex ({x, y, z})]++] = i;
  }
  cells_ = std::move (grid);
}

const Eigen::AlignedBox3d&
MeshRayCaster::bounds() const
{
  return cells_->box;
}

bool
MeshRayCaster::firstHit (const Eigen::Vector3d& o,
                         const Eigen::Vector3d& d,
                         double& t_hit) const
{
  const TriangleCells& g = *cells_;
  double t_enter, t_exit;
  if (g.items.empty() || !clipToBox (g.box, o, d, t_enter, t_exit))
    return false;
  // Amanatides-Woo walk from the entry cell; a hit counts once it lies before the
  // current cell's exit.
  Eigen::Array3i cell = g.cellOf (o + t_enter * d);
  Eigen::Array3i step;
  Eigen::Array3d t_next, t_delta;
  for (int k = 0; k < 3; ++k) {
    if (d[k] > 0.0) {
      step[k] = 1;
      t_next[k] = (g.box.min()[k] + (cell[k] + 1) * g.cell_size[k] - o[k]) / d[k];
      t_delta[k] = g.cell_size[k] / d[k];
    }
    else if (d[k] < 0.0) {
      step[k] = -1;
      t_next[k] = (g.box.min()[k] + cell[k] * g.cell_size[k] - o[k]) / d[k];
      t_delta[k] = -g.cell_size[k] / d[k];
    }
    else {
      step[k] = 0;
      t_next[k] = t_delta[k] = std::numeric_limits<double>::infinity();
    }
  }
  double best = std::numeric_limits<double>::infinity();
  bool found = false;
  while (true) {
    const std::size_t c = g.cellIndex (cell);
    for (std::uint32_t k = g.begin[c]; k < g.begin[c + 1]; ++k)
      found |= g.hit (g.items[k], o, d, 0.0, best);
    int axis;
    t_next.minCoeff (&axis);
    if (found && best <= t_next[axis])
      break;
    if (t_next[axis] > t_exit)
      break;
    cell[axis] += step[axis];
    if (cell[axis] < 0 || cell[axis] >= g.cells[axis])
      break;
    t_next[axis] += t_delta[axis];
  }
  if (found)
    t_hit = best;
  return found;
}

ScanTarget
targetOf (const MeshRayCaster& caster)
{
  return {caster.bounds(),
          [caster] (const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t) {
            return caster.firstHit (o, d, t);
          }};
}

} // namespace fan_mesh_tools
