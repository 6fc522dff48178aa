/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The image grid's fans, two rows of squares at a time (one row of centres).
 */

#include <pcl/fan_mesh/thread_count.h>
#include <pcl/surface/fan_mesh/image_grid_fans.h>

#include "image_ring.h"

#include <array>
#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace {

/** The triangles of the squares whose top row is \a top or \a top + 1 (the squares
 * around the centres of row top + 1, or of the first row). */
class GridRows {
public:
  explicit GridRows (const ImagePixels& pixels)
  : pixels_ (pixels)
  , width_ (static_cast<long> (pixels.width()))
  , height_ (static_cast<long> (pixels.height()))
  {}

  /** The fans of the centres on row \a row (even), then the squares of rows row - 1
   * and row that they left bare; returns the number of centres that made a triangle.
   */
  std::size_t
  meshCentreRow (long row, TriangleList& triangles) const
  {
    // Two bits per square of rows row - 1 and row: which halves the fans made.
    std::vector<std::uint8_t> made (2 * static_cast<std::size_t> (width_), 0);
    std::size_t centres = 0;
    for (long col = 0; col < width_; col += 2) {
      const index_t centre = at (row, col);
      if (!pixels_.isMember (centre))
        continue;
      bool any = false;
      for (std::size_t i = 0; i < image_ring.size(); ++i) {
        const auto& u = image_ring[i];
        const auto& v = image_ring[(i + 1) % image_ring.size()];
        if (!inside (row + u[0], col + u[1]) || !inside (row + v[0], col + v[1]))
          continue;
        const index_t a = at (row + u[0], col + u[1]), b = at (row + v[0], col + v[1]);
        if (!pixels_.spans (centre, a, b))
          continue;
        triangles.push_back ({centre, a, b});
        any = true;
        // The square of this triangle: up-left of the centre for the ring's first
        // quarter, and so on round.
        const long square_row = row + ((i >= 3 && i <= 6) ? 0 : -1);
        const long square_col = col + ((i >= 1 && i <= 4) ? 0 : -1);
        made[slot (square_row - row + 1, square_col)] |= 1;
      }
      centres += any;
    }
    for (long square_row = row - 1; square_row <= row; ++square_row)
      for (long col = 0; col + 1 < width_; ++col)
        if (square_row >= 0 && square_row + 1 < height_ &&
            made[slot (square_row - row + 1, col)] == 0)
          meshBareSquare (square_row, col, triangles);
    return (centres);
  }

private:
  inline bool
  inside (long r, long c) const
  {
    return (r >= 0 && r < height_ && c >= 0 && c < width_);
  }

  inline index_t
  at (long r, long c) const
  {
    return (static_cast<index_t> (r * width_ + c));
  }

  inline std::size_t
  slot (long square_row_offset, long col) const
  {
    return (static_cast<std::size_t> (square_row_offset * width_ + col));
  }

  /** The square of top-left pixel (\a r, \a c) with no fan triangle: split along its
   * shorter diagonal whose triangles join, else the one triangle its corners allow. */
  void
  meshBareSquare (long r, long c, TriangleList& triangles) const
  {
    // Corners in the ring's turning order: top left, top right, bottom right, bottom
    // left.
    const std::array<index_t, 4> q{
        at (r, c), at (r, c + 1), at (r + 1, c + 1), at (r + 1, c)};
    const PointPositions& p = pixels_.positions();
    const bool first_shorter =
        (p[q[2]] - p[q[0]]).squaredNorm() <= (p[q[3]] - p[q[1]]).squaredNorm();
    for (const int d : {first_shorter ? 0 : 1, first_shorter ? 1 : 0}) {
      // Diagonal q[d] - q[d + 2]: triangles (q[d], q[d+1], q[d+2]), (q[d+2], q[d+3],
      // q[d]).
      const index_t a = q[d], b = q[d + 1], c2 = q[d + 2], e = q[(d + 3) % 4];
      const bool one = pixels_.spans (a, b, c2), two = pixels_.spans (c2, e, a);
      if (one || two) {
        if (one)
          triangles.push_back ({a, b, c2});
        if (two)
          triangles.push_back ({c2, e, a});
        return;
      }
    }
  }

  const ImagePixels& pixels_;
  long width_, height_;
};
} // namespace
} // namespace fan_mesh
} // namespace pcl

void
pcl::fan_mesh::imageGridFans (const ImagePixels& pixels,
                              unsigned int threads,
                              TriangleList& triangles,
                              FanMeshStatistics& statistics)
{
  triangles.clear();
  const GridRows grid (pixels);
  const long height = static_cast<long> (pixels.height());
  const long centre_rows = (height + 1) / 2;
  std::vector<TriangleList> rows (static_cast<std::size_t> (centre_rows));
  std::vector<std::size_t> centres (rows.size(), 0);
#pragma omp parallel for schedule(dynamic, 8) num_threads(threadCount(threads))
  for (long i = 0; i < centre_rows; ++i)
    centres[i] = grid.meshCentreRow (2 * i, rows[i]);
  std::size_t total = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    total += rows[i].size();
    statistics.centers += centres[i];
  }
  triangles.reserve (total);
  for (const TriangleList& row : rows)
    triangles.insert (triangles.end(), row.begin(), row.end());
  statistics.triangles_before_tsr += total;
}
