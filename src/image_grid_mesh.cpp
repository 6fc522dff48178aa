/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The range image's manifold mesh: pinches resolved pixel by pixel over the squares
 * around each pixel, one orientation, the figures.
 */

#include <pcl/fan_mesh/vertex_components.h>
#include <pcl/surface/fan_mesh/image_grid_mesh.h>

#include "hole_filling.h"
#include "image_ring.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace {
constexpr std::uint32_t no_triangle = std::numeric_limits<std::uint32_t>::max();
using Triangle = std::array<index_t, 3>;

/** The triangles of each square of pixels (at most two: the grid's), found from the
 * pixels around each pixel. */
class SquareTriangles {
public:
  SquareTriangles (const ImagePixels& pixels, TriangleList& triangles)
  : width_ (static_cast<long> (pixels.width()))
  , height_ (static_cast<long> (pixels.height()))
  , triangles_ (triangles)
  , alive_ (triangles.size(), 1)
  , of_square_ (static_cast<std::size_t> (std::max<long> (width_ - 1, 0) *
                                          std::max<long> (height_ - 1, 0)),
                {no_triangle, no_triangle})
  {
    for (std::uint32_t t = 0; t < triangles.size(); ++t)
      place (t);
  }

  /** Add \a triangle, of one square's pixels, to the triangles and its square (which
   * has room). */
  void
  add (const Triangle& triangle)
  {
    triangles_.push_back (triangle);
    alive_.push_back (1);
    place (static_cast<std::uint32_t> (triangles_.size() - 1));
  }

  /** Undo the last add (). */
  void
  undoAdd ()
  {
    const auto t = static_cast<std::uint32_t> (triangles_.size() - 1);
    auto& slots = of_square_[squareOf (triangles_[t])];
    (slots[1] == t ? slots[1] : slots[0]) = no_triangle;
    triangles_.pop_back();
    alive_.pop_back();
  }

  /** The live triangles of the square of top-left pixel (\a row, \a col). */
  void
  inSquare (long row, long col, std::vector<std::uint32_t>& out) const
  {
    out.clear();
    for (const std::uint32_t t :
         of_square_[static_cast<std::size_t> (row * (width_ - 1) + col)])
      if (t != no_triangle && alive_[t])
        out.push_back (t);
  }

  /** The live triangles with pixel \a v, in triangle order. */
  void
  around (index_t v, std::vector<std::uint32_t>& out) const
  {
    out.clear();
    const long row = static_cast<long> (v) / width_,
               col = static_cast<long> (v) % width_;
    for (long r = row - 1; r <= row; ++r)
      for (long c = col - 1; c <= col; ++c) {
        if (r < 0 || c < 0 || r + 1 >= height_ || c + 1 >= width_)
          continue;
        for (const std::uint32_t t :
             of_square_[static_cast<std::size_t> (r * (width_ - 1) + c)])
          if (t != no_triangle && alive_[t] && has (t, v))
            out.push_back (t);
      }
    std::sort (out.begin(), out.end());
  }

  /** The fans of \a around (the live triangles at \a v, at most eight): fan_of[i]
   * for around[i], numbered in order of their first triangle; returns their number.
   * Two triangles are of one fan when they share an edge from \a v: another vertex. */
  std::size_t
  fans (index_t v,
        const std::vector<std::uint32_t>& around,
        std::vector<std::uint32_t>& fan_of) const
  {
    const std::size_t n = around.size();
    std::array<std::array<index_t, 2>, 8> others;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& w = triangles_[around[i]];
      const int at = w[0] == v ? 0 : w[1] == v ? 1 : 2;
      others[i] = {w[(at + 1) % 3], w[(at + 2) % 3]};
    }
    // Union-find over the (at most eight) triangles, joined through a shared vertex.
    std::array<std::uint32_t, 8> parent;
    for (std::size_t i = 0; i < n; ++i)
      parent[i] = static_cast<std::uint32_t> (i);
    const auto root = [&] (std::uint32_t i) {
      while (parent[i] != i)
        i = parent[i];
      return (i);
    };
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (others[i][0] == others[j][0] || others[i][0] == others[j][1] ||
            others[i][1] == others[j][0] || others[i][1] == others[j][1]) {
          const std::uint32_t a = root (static_cast<std::uint32_t> (i));
          const std::uint32_t b = root (static_cast<std::uint32_t> (j));
          parent[std::max (a, b)] = std::min (a, b);
        }
    fan_of.assign (n, no_triangle);
    std::array<std::uint32_t, 8> number;
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t r = root (static_cast<std::uint32_t> (i));
      if (r == i)
        number[i] = static_cast<std::uint32_t> (count++);
      fan_of[i] = number[r];
    }
    return (count);
  }

  inline void
  remove (std::uint32_t t)
  {
    alive_[t] = 0;
  }

  inline void
  restore (std::uint32_t t)
  {
    alive_[t] = 1;
  }

  inline bool
  alive (std::uint32_t t) const
  {
    return (alive_[t] != 0);
  }

  inline const Triangle&
  triangle (std::uint32_t t) const
  {
    return (triangles_[t]);
  }

  inline const TriangleList&
  triangles () const
  {
    return (triangles_);
  }

  /** The top left pixel of the square of \a triangle (three of its corners). */
  inline index_t
  topLeftOf (const Triangle& triangle) const
  {
    const index_t lowest = std::min ({triangle[0], triangle[1], triangle[2]});
    if (width_ <= 2) // one square a row: its top left starts the row
      return (static_cast<index_t> ((static_cast<long> (lowest) / width_) * width_));
    // Without the top left corner the lowest is the top right one, and the bottom left
    // one lies a row less a pixel after it.
    for (const index_t v : triangle)
      if (v - lowest == width_ - 1)
        return (lowest - 1);
    return (lowest);
  }

  /** The vertex the border edge leaving \a v runs to (-1 for none): an edge v -> u of
   * a triangle at \a v whose reverse no triangle at v has. */
  index_t
  borderFrom (index_t v, const std::vector<std::uint32_t>& around) const
  {
    for (const std::uint32_t t : around) {
      const auto& w = triangles_[t];
      const int i = w[0] == v ? 0 : w[1] == v ? 1 : 2;
      const index_t u = w[(i + 1) % 3];
      bool reversed = false;
      for (const std::uint32_t s : around) {
        const auto& x = triangles_[s];
        for (int j = 0; j < 3 && !reversed; ++j)
          reversed = x[j] == u && x[(j + 1) % 3] == v;
      }
      if (!reversed)
        return (u);
    }
    return (-1);
  }

private:
  inline std::size_t
  squareOf (const Triangle& triangle) const
  {
    long row = height_, col = width_;
    for (const index_t v : triangle) {
      row = std::min (row, static_cast<long> (v) / width_);
      col = std::min (col, static_cast<long> (v) % width_);
    }
    return (static_cast<std::size_t> (row * (width_ - 1) + col));
  }

  /** Triangle \a t into its square's free slot. */
  inline void
  place (std::uint32_t t)
  {
    auto& slots = of_square_[squareOf (triangles_[t])];
    (slots[0] == no_triangle ? slots[0] : slots[1]) = t;
  }

  inline bool
  has (std::uint32_t t, index_t v) const
  {
    const auto& w = triangles_[t];
    return (w[0] == v || w[1] == v || w[2] == v);
  }

  long width_, height_;
  TriangleList& triangles_;
  std::vector<std::uint8_t> alive_;
  std::vector<std::array<std::uint32_t, 2>> of_square_;
};

/** Per pixel, the edges its live triangles run along, as bits of the eight directions
 * around it (in the ring's turning order): out of it, into it, and the number of its
 * triangles. All the grid's triangles run the same way round in the image and none
 * overlaps another, so when no two of a pixel's triangles run out (or in) along one
 * direction its fans are chains, joined where one runs out along the edge another runs
 * in along: a pixel's fans are its unmatched outgoing edges, each a border edge, or
 * one closed fan when there is none. */
class RingEdges {
public:
  explicit RingEdges (std::size_t pixels)
  : out_ (pixels, 0), in_ (pixels, 0), count_ (pixels, 0)
  {}

  /** Add the edges of the live triangles of \a squares (width \a width) to none before.
   */
  void
  collect (const SquareTriangles& squares, long width)
  {
    std::fill (out_.begin(), out_.end(), 0);
    std::fill (in_.begin(), in_.end(), 0);
    std::fill (count_.begin(), count_.end(), 0);
    const TriangleList& triangles = squares.triangles();
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
      if (!squares.alive (t))
        continue;
      const Triangle& w = triangles[t];
      // Each vertex's corner of the triangle's square, (row, column) from its top left.
      const index_t top_left = squares.topLeftOf (w);
      std::array<std::array<int, 2>, 3> corner;
      for (int i = 0; i < 3; ++i) {
        const long offset = static_cast<long> (w[i] - top_left);
        corner[i] = {offset >= width ? 1 : 0,
                     static_cast<int> (offset >= width ? offset - width : offset)};
      }
      for (int i = 0; i < 3; ++i) {
        const auto v = static_cast<std::size_t> (w[i]);
        out_[v] |= bitOf (corner[i], corner[(i + 1) % 3]);
        in_[v] |= bitOf (corner[i], corner[(i + 2) % 3]);
        ++count_[v];
      }
    }
  }

  /** The number of triangles at \a v. */
  inline std::uint8_t
  count (index_t v) const
  {
    return (count_[static_cast<std::size_t> (v)]);
  }

  /** Whether no two triangles at \a v run out, or in, along one direction: then fans ()
   * and borderTo () tell. */
  inline bool
  chains (index_t v) const
  {
    const auto i = static_cast<std::size_t> (v);
    return (popcount (out_[i]) == count_[i] && popcount (in_[i]) == count_[i]);
  }

  /** The fans at \a v (chains (v) holding). */
  inline int
  fans (index_t v) const
  {
    const auto i = static_cast<std::size_t> (v);
    const int open = popcount (static_cast<std::uint8_t> (out_[i] & ~in_[i]));
    return (open > 0 ? open : count_[i] > 0 ? 1 : 0);
  }

  /** The vertex the border edge leaving \a v runs to, -1 for none (chains (v) holding,
   * and one fan at v). */
  inline index_t
  borderTo (index_t v, long width) const
  {
    const auto i = static_cast<std::size_t> (v);
    const std::uint8_t open = static_cast<std::uint8_t> (out_[i] & ~in_[i]);
    if (open == 0)
      return (-1);
    int bit = 0;
    while (!(open & (1u << bit)))
      ++bit;
    return (static_cast<index_t> (v + image_ring[bit][0] * width + image_ring[bit][1]));
  }

private:
  static inline std::uint8_t
  bitOf (const std::array<int, 2>& from, const std::array<int, 2>& to)
  {
    // (row step + 1) * 3 + column step + 1 to the ring's order; the middle is no step.
    static constexpr std::uint8_t bit[9] = {0, 1, 2, 7, 0xff, 3, 6, 5, 4};
    return (static_cast<std::uint8_t> (
        1u << bit[(to[0] - from[0] + 1) * 3 + (to[1] - from[1] + 1)]));
  }

  static inline int
  popcount (std::uint8_t bits)
  {
    return (__builtin_popcount (bits));
  }

  std::vector<std::uint8_t> out_, in_, count_;
};

/** Whether \a squares' last triangle, just added, leaves one fan at each of its
 * vertices. */
bool
joinsAsOneFan (const SquareTriangles& squares, const Triangle& added)
{
  std::vector<std::uint32_t> around, fan_of;
  for (const index_t v : added) {
    squares.around (v, around);
    if (squares.fans (v, around, fan_of) > 1)
      return (false);
  }
  return (true);
}

/** Whether each pixel of \a removed, no longer live, is still in a live triangle and
 * in one fan. */
bool
keepsItsPixels (const SquareTriangles& squares, const Triangle& removed)
{
  std::vector<std::uint32_t> around, fan_of;
  for (const index_t v : removed) {
    squares.around (v, around);
    if (around.empty() || squares.fans (v, around, fan_of) > 1)
      return (false);
  }
  return (true);
}

/** Whether no live triangle of \a squares runs along an edge of \a triangle the same
 * way, and none has an edge of it in two triangles already. */
bool
edgesHaveRoom (const SquareTriangles& squares,
               const TriangleList& triangles,
               const Triangle& triangle)
{
  std::vector<std::uint32_t> around;
  for (int i = 0; i < 3; ++i) {
    const index_t a = triangle[i], b = triangle[(i + 1) % 3];
    squares.around (a, around);
    int along = 0;
    for (const std::uint32_t t : around) {
      const Triangle& w = triangles[t];
      for (int j = 0; j < 3; ++j) {
        if (w[j] == a && w[(j + 1) % 3] == b)
          return (false); // the same way
        along += w[j] == b && w[(j + 1) % 3] == a;
      }
    }
    if (along > 1)
      return (false);
  }
  return (true);
}

/** The member pixels in no triangle (left so by the pinches' removals, or by the fans'
 * rules) get one where a square of theirs has room for a triangle of
 * OrganizedFastMesh's rule (ImagePixels::links), joined to the mesh with no pinch, no
 * edge in a third triangle and the mesh's turning order: an ear on its border. The
 * square's triangles are those that leave out one corner. A square with one triangle
 * takes its complement, or one in its place when the mesh stays a mesh and keeps its
 * pixels. Where no triangle alone joins, one does with a bridge: a triangle of an empty
 * square beside it that joins it to the fan of one of its pixels. */
void
coverLeftPixels (const ImagePixels& pixels, SquareTriangles& squares)
{
  const long width = static_cast<long> (pixels.width()),
             height = static_cast<long> (pixels.height());
  std::vector<std::uint32_t> around, in_square;
  const auto at = [width] (long r, long c) {
    return (static_cast<index_t> (r * width + c));
  };
  // The corners of the square of top left pixel (r, c), in the turning order: top
  // left, top right, bottom right, bottom left.
  const auto cornersOf = [&] (long r, long c) {
    return (std::array<index_t, 4>{
        at (r, c), at (r, c + 1), at (r + 1, c + 1), at (r + 1, c)});
  };
  // The square's triangle of corners q that leaves out corner skip.
  const auto without = [] (const std::array<index_t, 4>& q, int skip) {
    return (Triangle{q[(skip + 1) % 4], q[(skip + 2) % 4], q[(skip + 3) % 4]});
  };
  // Whether \a visit (r, c) holds for a square of top left pixel (r, c) that has pixel
  // u as a corner, in row order, stopping at the first.
  const auto anySquareAt = [&] (index_t u, const auto& visit) {
    const long row = u / width, col = u % width;
    for (long r = row - 1; r <= row; ++r)
      for (long c = col - 1; c <= col; ++c)
        if (r >= 0 && c >= 0 && r + 1 < height && c + 1 < width && visit (r, c))
          return (true);
    return (false);
  };
  // With t just added (in place of \a replaced, when given): a triangle of an empty
  // square at one of their pixels that joins t to the fan there, or keeps a pixel of
  // the replaced one in a triangle (a bridge), kept when both are then one fan at each
  // of their pixels and \a keeps holds.
  std::vector<std::uint32_t> in_other;
  const auto bridge = [&] (const Triangle& t,
                           const Triangle* replaced,
                           const auto& keeps) {
    std::array<index_t, 6> pixels_at{t[0], t[1], t[2], -1, -1, -1};
    if (replaced)
      std::copy (replaced->begin(), replaced->end(), pixels_at.begin() + 3);
    for (const index_t x : pixels_at)
      if (x >= 0 && anySquareAt (x, [&] (long r, long c) {
            squares.inSquare (r, c, in_other);
            if (!in_other.empty())
              return (false);
            const std::array<index_t, 4> q = cornersOf (r, c);
            for (int skip = 0; skip < 4; ++skip) {
              const Triangle b = without (q, skip);
              if (q[skip] == x || !pixels.links (b[0], b[1], b[2]) ||
                  !edgesHaveRoom (squares, squares.triangles(), b))
                continue;
              squares.add (b);
              if (joinsAsOneFan (squares, t) && joinsAsOneFan (squares, b) && keeps())
                return (true);
              squares.undoAdd();
            }
            return (false);
          }))
        return (true);
    return (false);
  };
  const auto cover = [&] (index_t u, bool with_bridges) {
    return (anySquareAt (u, [&] (long r, long c) {
      squares.inSquare (r, c, in_square);
      if (in_square.size() > 1)
        return (false);
      const std::array<index_t, 4> q = cornersOf (r, c);
      int taken_out = -1; // the corner the square's one triangle leaves out
      if (!in_square.empty())
        for (int k = 0; k < 4; ++k)
          if (std::find (squares.triangle (in_square[0]).begin(),
                         squares.triangle (in_square[0]).end(),
                         q[k]) == squares.triangle (in_square[0]).end())
            taken_out = k;
      for (int skip = 0; skip < 4; ++skip) {
        if (q[skip] == u)
          continue;
        // A triangle that overlaps the square's one takes its place, when the mesh
        // stays a mesh without it and none of its pixels is left in no triangle.
        const bool replaces = taken_out >= 0 && skip != (taken_out + 2) % 4;
        const Triangle t = without (q, skip);
        if (!pixels.links (t[0], t[1], t[2]))
          continue;
        if (replaces)
          squares.remove (in_square[0]);
        const auto keeps = [&] {
          return (!replaces ||
                  keepsItsPixels (squares, squares.triangle (in_square[0])));
        };
        if (edgesHaveRoom (squares, squares.triangles(), t)) {
          squares.add (t);
          const Triangle replaced =
              replaces ? squares.triangle (in_square[0]) : Triangle{-1, -1, -1};
          if (with_bridges ? bridge (t, replaces ? &replaced : nullptr, keeps)
                           : joinsAsOneFan (squares, t) && keeps())
            return (true);
          squares.undoAdd();
        }
        if (replaces)
          squares.restore (in_square[0]);
      }
      return (false);
    }));
  };
  std::vector<std::uint8_t> covered (pixels.width() * pixels.height(), 0);
  const TriangleList& triangles = squares.triangles();
  for (std::uint32_t t = 0; t < triangles.size(); ++t)
    if (squares.alive (t))
      for (const index_t v : triangles[t])
        covered[static_cast<std::size_t> (v)] = 1;
  for (std::size_t v = 0; v < covered.size(); ++v)
    if (!covered[v] && pixels.isMember (static_cast<index_t> (v))) {
      squares.around (static_cast<index_t> (v), around); // a cover may have come
      // A triangle alone first; failing that, one with a bridge.
      if (around.empty() && !cover (static_cast<index_t> (v), false))
        cover (static_cast<index_t> (v), true);
    }
}
} // namespace
} // namespace fan_mesh
} // namespace pcl

void
pcl::fan_mesh::imageGridMesh (const ImagePixels& pixels,
                              const Eigen::Vector3f& sensor,
                              TriangleList& triangles,
                              FanMeshStatistics& statistics)
{
  statistics.candidates += triangles.size();
  const std::size_t n = pixels.width() * pixels.height();
  SquareTriangles squares (pixels, triangles);
  // The pinches, in pixel order, then the pixels a removal touched.
  std::vector<std::uint32_t> around, fan_of;
  std::vector<std::uint8_t> queued (n, 0);
  std::deque<index_t> work;
  const long width = static_cast<long> (pixels.width());
  RingEdges edges (n);
  edges.collect (squares, width);
  const auto fansAt = [&] (index_t v) -> std::size_t {
    if (edges.chains (v))
      return (static_cast<std::size_t> (edges.fans (v)));
    squares.around (v, around);
    return (squares.fans (v, around, fan_of));
  };
  for (std::size_t v = 0; v < n; ++v)
    if (edges.count (static_cast<index_t> (v)) > 1 &&
        fansAt (static_cast<index_t> (v)) > 1) {
      queued[v] = 1;
      work.push_back (static_cast<index_t> (v));
    }
  std::size_t removed = 0;
  while (!work.empty()) {
    const index_t v = work.front();
    work.pop_front();
    queued[static_cast<std::size_t> (v)] = 0;
    squares.around (v, around);
    const std::size_t count = squares.fans (v, around, fan_of);
    if (count < 2)
      continue;
    std::vector<std::size_t> size (count, 0);
    for (const std::uint32_t f : fan_of)
      ++size[f];
    const std::uint32_t kept = static_cast<std::uint32_t> (
        std::max_element (size.begin(), size.end()) - size.begin());
    for (std::size_t i = 0; i < around.size(); ++i) {
      if (fan_of[i] == kept)
        continue;
      squares.remove (around[i]);
      ++removed;
      for (const index_t u : triangles[around[i]])
        if (u != v && !queued[static_cast<std::size_t> (u)]) {
          queued[static_cast<std::size_t> (u)] = 1;
          work.push_back (u);
        }
    }
  }
  statistics.removed_extra_fans += removed;
  coverLeftPixels (pixels, squares);

  // The figures, of the triangles left (an orientation changes none of them):
  // components, and the loops of border edges.
  manifold::VertexComponents components (n);
  for (std::uint32_t t = 0; t < triangles.size(); ++t)
    if (squares.alive (t))
      components.join (triangles[t]);
  std::vector<index_t> next (n, -1);
  std::size_t count = 0;
  edges.collect (squares, width);
  for (std::size_t v = 0; v < n; ++v) {
    const auto pixel = static_cast<index_t> (v);
    if (edges.count (pixel) == 0)
      continue;
    count += components.root (pixel) == pixel;
    if (edges.chains (pixel))
      next[v] = edges.borderTo (pixel, width);
    else {
      squares.around (pixel, around);
      next[v] = squares.borderFrom (pixel, around);
    }
  }
  statistics.components += count;
  std::vector<std::vector<index_t>> loops;
  std::vector<index_t> open_starts;
  manifold::traceBoundaryLoops (next, 0, loops, open_starts);
  statistics.boundary_loops += loops.size() + open_starts.size();

  // The mesh, in the fans' order; its orientation by the area facing the sensor.
  std::size_t kept = 0;
  double facing = 0.0;
  for (std::uint32_t t = 0; t < triangles.size(); ++t) {
    if (!squares.alive (t))
      continue;
    const auto& w = triangles[t];
    const Eigen::Vector3f a = pixels.positions()[w[0]];
    const Eigen::Vector3f normal =
        (Eigen::Vector3f (pixels.positions()[w[1]]) - a)
            .cross (Eigen::Vector3f (pixels.positions()[w[2]]) - a);
    const float toward = normal.dot ((sensor - a).normalized()); // 2 area cos
    if (std::isfinite (toward))
      facing += static_cast<double> (toward);
    triangles[kept++] = w;
  }
  triangles.resize (kept);
  if (facing < 0.0)
    for (auto& t : triangles)
      std::swap (t[1], t[2]);
}
