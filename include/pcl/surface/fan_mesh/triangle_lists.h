/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/surface/fan_mesh/huge_pages.h>
#include <pcl/Vertices.h>
#include <pcl/types.h>

#include <array>
#include <cstddef>
#include <vector>

namespace pcl
{
  namespace fan_mesh
  {
    /** \brief Triangles as plain index triples, on huge pages. */
    using TriangleList = LargeVector<std::array<index_t, 3> >;

    /** \brief One output triangle from an index triple. */
    inline void store (pcl::Vertices& out, const std::array<index_t, 3>& t) { out.vertices.assign (t.begin (), t.end ()); }
    inline void store (std::array<index_t, 3>& out, const std::array<index_t, 3>& t) { out = t; }

    /** \brief Append the triangles of \a lists, in order, to \a triangles (pcl::Vertices or a
      * TriangleList), each list into its own range by one of \a threads threads (OpenMP; pcl::Vertices
      * allocate one by one); each list is freed once copied. */
    template <typename TriangleOutput> void
    concatenate (std::vector<TriangleList>& lists, TriangleOutput& triangles, int threads)
    {
      std::vector<std::size_t> offsets (lists.size () + 1, triangles.size ());
      for (std::size_t i = 0; i < lists.size (); ++i)
        offsets[i + 1] = offsets[i] + lists[i].size ();
      reserveOnHugePages (triangles, offsets.back (), threads);
      triangles.resize (offsets.back ());
#pragma omp parallel for schedule (dynamic, 1) num_threads (threads)
      for (long long i = 0; i < static_cast<long long> (lists.size ()); ++i)
      {
        std::size_t at = offsets[i];
        for (const auto& t : lists[i])
          store (triangles[at++], t);
        TriangleList ().swap (lists[i]);
      }
    }
  } // namespace fan_mesh
} // namespace pcl
