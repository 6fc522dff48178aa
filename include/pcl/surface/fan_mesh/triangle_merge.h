/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/fan_mesh/thread_count.h>
#include <pcl/surface/triangle_selection_record.h>
#include <pcl/types.h>
#include <pcl/Vertices.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief Triangles as plain index triples, on huge pages. */
using TriangleList = LargeVector<std::array<index_t, 3>>;

/** \brief One output triangle from an index triple. */
inline void
store (pcl::Vertices& out, const std::array<index_t, 3>& t)
{
  out.vertices.assign (t.begin(), t.end());
}
inline void
store (std::array<index_t, 3>& out, const std::array<index_t, 3>& t)
{
  out = t;
}

/** \brief Grow \a triangles, the output of a concatenate still to come, to \a n
 * triangles, in steps while \a busy () holds, and reserve room for \a capacity: each
 * new pcl::Vertices gets its three indices' storage, the allocation concatenate would
 * otherwise make per triangle (for a TriangleList there is nothing to do ahead). For a
 * thread that has to wait for others anyway. */
template <typename Busy>
void
prepareRoom (std::vector<pcl::Vertices>& triangles,
             std::size_t n,
             std::size_t capacity,
             const Busy& busy)
{
  constexpr std::size_t step = 4096;
  if (capacity > triangles.capacity()) {
    // Not populated in one go: the pages are mapped as the triangles come, so that the
    // time the thread has goes into the triangles' storage; concatenate populates the
    // rest.
    triangles.reserve (capacity);
    adviseHugePages (triangles.data(), triangles.capacity() * sizeof (pcl::Vertices));
  }
  while (triangles.size() < n && busy())
    for (std::size_t i = std::min (triangles.size() + step, n) - triangles.size();
         i > 0;
         --i) {
      triangles.emplace_back();
      triangles.back().vertices.resize (3);
    }
}
template <typename Busy>
void
prepareRoom (TriangleList&, std::size_t, std::size_t, const Busy&)
{}

/** \brief Mark (first index set to -1) every triangle of \a lists whose vertex set a
 * triangle before it has (the lists in order, each in order), so that the first of a
 * repeat is kept, and degenerate triangles; with \a candidates, only the triangles at
 * positions candidates[i] of lists[i] are looked at (the others repeat none). A repeat
 * shares its smallest vertex with the first, so each of \a threads threads (OpenMP; no
 * more than the machine's cores: each record holds an entry per vertex) keeps the
 * Triangle Selection Record of a share of the smallest vertices: the same triangles are
 * marked for any thread count. \a num_vertices sizes the records. Returns the number
 * marked in each list, for concatenate. */
inline std::vector<std::size_t>
markRepeatedTriangles (std::vector<TriangleList>& lists,
                       const std::vector<std::vector<std::uint32_t>>* candidates,
                       std::size_t num_vertices,
                       int threads)
{
  const int shares = std::clamp (threads, 1, threadCount (0));
  const auto countOf = [&] (std::size_t i) {
    return (candidates ? (*candidates)[i].size() : lists[i].size());
  };
  const auto positionOf = [&] (std::size_t i, std::size_t k) {
    return (candidates ? std::size_t ((*candidates)[i][k]) : k);
  };
  std::size_t total = 0;
  for (std::size_t i = 0; i < lists.size(); ++i)
    total += countOf (i);
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> repeats (
      shares); // (list, position)
#pragma omp parallel for schedule(static, 1) num_threads(shares)
  for (int share = 0; share < shares; ++share) {
    TriangleSelectionRecord record;
    record.reserve (num_vertices, total / static_cast<std::size_t> (shares) + 1);
    for (std::size_t i = 0; i < lists.size(); ++i)
      for (std::size_t k = 0; k < countOf (i); ++k) {
        const std::array<index_t, 3>& v = lists[i][positionOf (i, k)];
        const auto smallest = static_cast<std::size_t> (
            std::min ({v[0], v[1], v[2]})); // a negative one: some share, degenerate
        if (smallest % static_cast<std::size_t> (shares) ==
                static_cast<std::size_t> (share) &&
            !record.insert (v[0], v[1], v[2]))
          repeats[share].emplace_back (i, positionOf (i, k));
      }
  }
  std::vector<std::size_t> marked (lists.size(), 0);
  for (const auto& found : repeats)
    for (const auto& [i, position] : found) {
      lists[i][position][0] = -1;
      ++marked[i];
    }
  return (marked);
}

/** \brief Fill \a triangles (pcl::Vertices or a TriangleList) with the triangles of \a
 * lists, in order, each list into its own range by one of \a threads threads (OpenMP; a
 * pcl::Vertices allocates, unless prepareRoom has given it storage); each list is freed
 * once copied. Elements \a triangles holds already are overwritten, or dropped when
 * there are fewer triangles. With \a dropped (one count per list), the triangles marked
 * by a negative first index are left out, dropped[i] of them in lists[i]. */
template <typename TriangleOutput>
void
concatenate (std::vector<TriangleList>& lists,
             TriangleOutput& triangles,
             int threads,
             const std::vector<std::size_t>* dropped = nullptr)
{
  std::vector<std::size_t> offsets (lists.size() + 1, 0);
  for (std::size_t i = 0; i < lists.size(); ++i)
    offsets[i + 1] = offsets[i] + lists[i].size() - (dropped ? (*dropped)[i] : 0);
  reserveOnHugePages (triangles, offsets.back(), threads);
  triangles.resize (offsets.back());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long long i = 0; i < static_cast<long long> (lists.size()); ++i) {
    std::size_t at = offsets[i];
    const bool marked = dropped && (*dropped)[i] > 0;
    for (const auto& t : lists[i])
      if (!marked || t[0] >= 0)
        store (triangles[at++], t);
    TriangleList().swap (lists[i]);
  }
}
} // namespace fan_mesh
} // namespace pcl
