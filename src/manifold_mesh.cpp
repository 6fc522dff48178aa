/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The manifold mesh: candidates best first into VertexFans, the extra fans at a vertex
 * removed, the small holes closed, each component oriented.
 */

#include <pcl/fan_mesh/huge_pages.h>
#include <pcl/fan_mesh/orientation_figures.h>
#include <pcl/fan_mesh/orientation_forest.h>
#include <pcl/fan_mesh/thread_count.h>
#include <pcl/fan_mesh/vertex_components.h>
#include <pcl/surface/fan_mesh/manifold_mesh.h>
#include <pcl/surface/triangle_selection_record.h>

#include <Eigen/Geometry>

#include "delaunay_flips.h"
#include "hole_filling.h"
#include "vertex_fans.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <unordered_map>

namespace pcl {
namespace fan_mesh {
namespace manifold {
namespace {
/** What became of a candidate. */
enum class State : std::uint8_t {
  untried,
  taken,
  refused_edge,
  refused_overlap,
  refused_orientation,
  refused_screen, ///< a spike or a veil (ManifoldParameters::screening)
  removed,        ///< taken, then removed as part of an extra fan or around a hole
  removed_sliver  ///< taken, then removed as a sliver component
};

/** The candidates in the order they are tried: those most fans proposed first (their
 * votes: 1 plus their repeats among \a duplicates, up to 3), and of equal votes the
 * most regular first, by their quality 4 √3 area / (l1² + l2² + l3²) (1 for an
 * equilateral triangle) in 16 classes, equal ones in candidate order. The candidates
 * come in the walk's spatial order: classes this coarse keep the tries local, cache
 * friendly (on a 600k-point scan the taking costs 40 % less than with 65536 classes,
 * and the horse's figures are the same). */
std::vector<std::uint32_t>
voteOrder (const PointPositions& positions,
           const TriangleList& candidates,
           const TriangleList& duplicates,
           const VertexFans& fans,
           int threads)
{
  // Each candidate's class, 0 .. 47 (a byte): its votes, then its irregularity.
  std::vector<std::uint8_t> keys (candidates.size(), 1);
  for (const auto& t : duplicates) {
    const std::uint32_t c = fans.find (t[0], t[1], t[2]);
    if (c != VertexFans::none && keys[c] < 3)
      ++keys[c];
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long t = 0; t < static_cast<long long> (candidates.size()); ++t) {
    const auto& v = candidates[t];
    const Eigen::Vector3f p = positions[v[0]];
    const Eigen::Vector3f ab = Eigen::Vector3f (positions[v[1]]) - p;
    const Eigen::Vector3f ac = Eigen::Vector3f (positions[v[2]]) - p;
    const float squares = ab.squaredNorm() + ac.squaredNorm() + (ac - ab).squaredNorm();
    const float quality = 2.0f * std::sqrt (3.0f) * ab.cross (ac).norm() / squares;
    const std::uint32_t irregularity =
        std::isfinite (quality)
            ? static_cast<std::uint32_t> (
                  std::lround ((1.0f - std::clamp (quality, 0.0f, 1.0f)) * 15.0f))
            : 15u;
    keys[t] = static_cast<std::uint8_t> (((3u - keys[t]) << 4) | irregularity);
  }
  // A counting sort: equal classes stay in candidate order.
  constexpr std::size_t classes = 48;
  std::array<std::size_t, classes + 1> first{};
  for (const std::uint8_t key : keys)
    ++first[key + 1u];
  for (std::size_t c = 0; c < classes; ++c)
    first[c + 1] += first[c];
  std::vector<std::uint32_t> order (candidates.size());
  for (std::size_t t = 0; t < keys.size(); ++t)
    order[first[keys[t]]++] = static_cast<std::uint32_t> (t);
  return (order);
}

/** The candidates taken into a manifold mesh, with their orientation. */
class ManifoldBuilder {
public:
  /** The first \a fixed of \a candidates are fixed (ManifoldParameters::fixed). */
  ManifoldBuilder (const PointPositions& positions,
                   const TriangleList& candidates,
                   std::size_t fixed,
                   int threads)
  : fans_ (positions, candidates)
  , forest_ (candidates.size())
  , state_ (candidates.size(), State::untried)
  , freed_ (positions.size(), 0)
  , queued_ (positions.size(), 0)
  , fixed_ (static_cast<std::uint32_t> (fixed))
  , threads_ (threads)
  {}

  /** Leave out the candidates, but the fixed ones, that \a screen (unless null)
   * refuses, counting them in \a statistics; then give the vertices their normals,
   * from the candidates left. */
  void
  screenAndFrame (const TriangleScreen* screen, FanMeshStatistics& statistics)
  {
    std::vector<std::uint8_t> left_out;
    if (screen) {
      left_out.assign (state_.size(), 0);
      const std::array<std::size_t, 2> refused = screen->findRefused (
          fixed_,
          state_.size(),
          [&] (std::size_t t) -> const Triangle& {
            return (fans_.candidate (static_cast<std::uint32_t> (t)));
          },
          [&] (std::size_t t, TriangleScreen::Refusal) {
            left_out[t] = 1;
            state_[t] = State::refused_screen;
          });
      statistics.spikes_removed += refused[0];
      statistics.veils_removed += refused[1];
    }
    fans_.frameVertices (left_out, threads_);
  }

  /** Whether candidate \a t is tried: neither fixed nor left out by the screen. */
  inline bool
  isTried (std::uint32_t t) const
  {
    return (t >= fixed_ && state_[t] != State::refused_screen);
  }

  /** Take the fixed candidates, each running as given, those of one of \a component
   * (unless empty) one component whose way round each runs against when \a reversed
   * (unless empty). */
  void
  takeFixed (const std::vector<std::uint32_t>& component,
             const std::vector<std::uint8_t>& reversed)
  {
    std::unordered_map<std::uint32_t, std::uint32_t> first_of;
    for (std::uint32_t t = 0; t < fixed_; ++t) {
      fans_.take (t);
      state_[t] = State::taken;
      if (component.empty())
        continue;
      const auto [first, added] = first_of.emplace (component[t], t);
      if (added)
        continue;
      const auto [root, first_flipped] = forest_.find (first->second);
      const bool against = !reversed.empty() && reversed[t] != reversed[first->second];
      forest_.setFlip (t, first_flipped != against);
      forest_.join (root, t);
    }
    // Fixed candidates that meet run opposite ways along their edges: one component.
    for (std::uint32_t t = 0; t < fixed_; ++t) {
      const Triangle& v = fans_.candidate (t);
      for (int i = 0; i < 3; ++i) {
        std::uint32_t on_edge[2];
        const int count = fans_.takenOnEdge (v[i], v[(i + 1) % 3], on_edge);
        for (int e = 0; e < count; ++e)
          if (on_edge[e] < fixed_)
            joinAcross (t, on_edge[e], v[i], v[(i + 1) % 3]);
      }
    }
  }

  /** Whether candidate \a t is fixed. */
  inline bool
  isFixed (std::uint32_t t) const
  {
    return (t < fixed_);
  }

  /** Take each candidate of \a order that fits; the refused ones into \a refused (in
   * order), when given. */
  void
  takeInOrder (const std::vector<std::uint32_t>& order,
               std::vector<std::uint32_t>* refused)
  {
    for (const std::uint32_t t : order) {
      state_[t] = tryToTake (t);
      if (refused && state_[t] != State::taken)
        refused->push_back (t);
    }
  }

  /** The length of \a loop in the edges of the triangles around it: its perimeter over
   * the median length of those triangles' edges at its vertices. A loop of few but long
   * edges (triangles that cut across a wide hole's corners) is as long as its
   * perimeter says. */
  double
  lengthInEdges (const std::vector<index_t>& loop,
                 const PointPositions& positions) const
  {
    std::vector<float> lengths;
    std::vector<std::uint32_t> around;
    double perimeter = 0.0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Eigen::Vector3f p = positions[loop[i]];
      perimeter +=
          (Eigen::Vector3f (positions[loop[(i + 1) % loop.size()]]) - p).norm();
      fans_.takenAt (loop[i], around);
      for (const std::uint32_t t : around)
        for (const index_t u : fans_.candidate (t))
          if (u != loop[i])
            lengths.push_back ((Eigen::Vector3f (positions[u]) - p).norm());
    }
    if (lengths.empty())
      return (0.0);
    std::nth_element (
        lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
    const double median = lengths[lengths.size() / 2];
    return (median > 0.0 ? perimeter / median : 0.0);
  }

  /** Remove the taken triangles around the vertices of \a loop (a hole that could not
   * be closed grows by a ring), then the extra fans that leaves. */
  void
  widenHole (const std::vector<index_t>& loop)
  {
    std::vector<std::uint32_t> around;
    std::vector<index_t> touched;
    for (const index_t v : loop) {
      fans_.takenAt (v, around);
      for (const std::uint32_t t : around) {
        if (isFixed (t))
          continue;
        fans_.drop (t);
        state_[t] = State::removed;
        for (const index_t u : fans_.candidate (t)) {
          freed_[u] = 1;
          touched.push_back (u);
        }
      }
    }
    removeExtraFans (touched);
  }

  /** Remove the components of fewer than \a fewest triangles, and those of fewer than
   * \a leftover_size that lost triangles to a removal (what widening a hole leaves in
   * it), when one has a hundred times as many: slivers beside the surface, in the holes
   * of its mesh. */
  void
  removeSlivers (std::uint32_t fewest, std::uint32_t leftover_size)
  {
    const std::size_t n = freed_.size();
    VertexComponents components (n);
    for (std::uint32_t t = 0; t < fans_.size(); ++t)
      if (fans_.taken (t))
        components.join (fans_.candidate (t));
    std::vector<std::uint32_t> size (n, 0);
    for (std::uint32_t t = 0; t < fans_.size(); ++t)
      if (fans_.taken (t))
        ++size[components.root (fans_.candidate (t)[0])];
    if (*std::max_element (size.begin(), size.end()) < 100 * fewest)
      return;
    // Components of a widened hole's leftovers: a vertex freed by a removal.
    std::vector<std::uint8_t> leftover (n, 0);
    for (std::size_t v = 0; v < n; ++v)
      if (freed_[v])
        leftover[components.root (static_cast<index_t> (v))] = 1;
    for (std::uint32_t t = 0; t < fans_.size(); ++t) {
      if (!fans_.taken (t))
        continue;
      const index_t r = components.root (fans_.candidate (t)[0]);
      if (!isFixed (t) &&
          (size[r] < fewest || (leftover[r] && size[r] < leftover_size))) {
        fans_.drop (t);
        state_[t] = State::removed_sliver;
      }
    }
  }

  /** Of the candidates \a refused, those with a vertex where a triangle has been
   * removed since: those that may fit now. */
  std::vector<std::uint32_t>
  freedOf (const std::vector<std::uint32_t>& refused) const
  {
    std::vector<std::uint32_t> freed;
    for (const std::uint32_t t : refused) {
      const Triangle& v = fans_.candidate (t);
      if (freed_[v[0]] || freed_[v[1]] || freed_[v[2]])
        freed.push_back (t);
    }
    return (freed);
  }

  /** Of the vertices of the candidates of \a tried that are taken, those with more
   * than one fan, ascending: as removeExtraFans (vertices) would find them, when only
   * those were taken since it ran. */
  std::vector<index_t>
  extraFanVerticesOf (const std::vector<std::uint32_t>& tried) const
  {
    std::vector<index_t> vertices;
    for (const std::uint32_t t : tried)
      if (fans_.taken (t))
        vertices.insert (
            vertices.end(), fans_.candidate (t).begin(), fans_.candidate (t).end());
    std::sort (vertices.begin(), vertices.end());
    vertices.erase (std::unique (vertices.begin(), vertices.end()), vertices.end());
    std::vector<std::uint32_t> fan_of;
    std::size_t kept = 0;
    for (const index_t v : vertices)
      if (fans_.takenCount (v) > 1 && fans_.takenFans (v, fan_of) > 1)
        vertices[kept++] = v;
    vertices.resize (kept);
    return (vertices);
  }

  /** Remove the smaller fans at each vertex that has more than one, until none has: of
   * a vertex's fans, the one whose corners span the widest angle (the first of equal
   * ones) stays. */
  void
  removeExtraFans (std::size_t vertices)
  {
    // The vertices with more than one fan, found in parallel, in index order.
    std::vector<std::uint8_t> extra (vertices, 0);
#pragma omp parallel num_threads(threads_)
    {
      std::vector<std::uint32_t> fan_of;
#pragma omp for schedule(dynamic, 4096)
      for (long long v = 0; v < static_cast<long long> (vertices); ++v)
        extra[v] = fans_.takenCount (static_cast<index_t> (v)) > 1 &&
                   fans_.takenFans (static_cast<index_t> (v), fan_of) > 1;
    }
    std::vector<index_t> start;
    for (std::size_t v = 0; v < vertices; ++v)
      if (extra[v])
        start.push_back (static_cast<index_t> (v));
    removeExtraFans (start);
  }

  /** removeExtraFans from the vertices \a start on: those where fans may have split. */
  void
  removeExtraFans (const std::vector<index_t>& start)
  {
    std::vector<std::uint8_t>& queued = queued_; // all 0 between calls
    std::deque<index_t> work;
    for (const index_t v : start)
      if (!queued[v]) {
        queued[v] = 1;
        work.push_back (v);
      }
    std::vector<std::uint32_t> around;
    std::vector<std::uint32_t> fan_of;
    while (!work.empty()) {
      const index_t v = work.front();
      work.pop_front();
      queued[v] = 0;
      fans_.takenAt (v, around);
      if (around.size() < 2)
        continue;
      const std::size_t fans = fans_.takenFans (v, fan_of);
      if (fans < 2)
        continue;
      // A fan with a fixed triangle outweighs any without, and is never removed.
      std::vector<std::pair<bool, std::uint64_t>> weight (fans,
                                                          {false, 0}); // (fixed, width)
      for (std::size_t i = 0; i < around.size(); ++i) {
        weight[fan_of[i]].first |= isFixed (around[i]);
        weight[fan_of[i]].second += fans_.cornerOf (around[i], v).width;
      }
      const std::size_t kept = static_cast<std::size_t> (
          std::max_element (weight.begin(), weight.end()) - weight.begin());
      for (std::size_t i = 0; i < around.size(); ++i) {
        if (fan_of[i] == kept || weight[fan_of[i]].first)
          continue;
        fans_.drop (around[i]);
        state_[around[i]] = State::removed;
        for (const index_t u : fans_.candidate (around[i])) {
          freed_[u] = 1;
          if (u != v && !queued[u]) {
            queued[u] = 1;
            work.push_back (u);
          }
        }
      }
    }
  }

  /** Settle which way each taken triangle runs, once all are taken: what
   * orientedTriangles and frameByTaken read (safe from several threads at once, as the
   * forest's finds are not). */
  void
  settleOrientation ()
  {
    flipped_.assign (fans_.size(), 0);
    for (std::uint32_t t = 0; t < fans_.size(); ++t)
      if (fans_.taken (t))
        flipped_[t] = forest_.flipped (t);
  }

  /** Free all but what orientedTriangles reads: after this, only it may be called. */
  void
  releaseAllButTaken ()
  {
    fans_.releaseIndex();
    forest_ = OrientationForest (0);
    decltype (state_)().swap (state_);
    decltype (freed_)().swap (freed_);
    decltype (queued_)().swap (queued_);
  }

  /** The taken triangles, each running its way round, in candidate order, with room
   * reserved for \a more after them (a list grown by doubling would hold its old and
   * new buffers at once, beside the index by vertex: the run's peak). */
  void
  orientedTriangles (TriangleList& oriented, std::size_t more)
  {
    std::size_t taken = 0;
    for (std::uint32_t t = 0; t < fans_.size(); ++t)
      taken += fans_.taken (t);
    oriented.clear();
    reserveOnHugePages (oriented, taken + more);
    for (std::uint32_t t = 0; t < fans_.size(); ++t)
      if (fans_.taken (t)) {
        const auto& v = fans_.candidate (t);
        oriented.push_back (flipped_[t] ? Triangle{v[0], v[2], v[1]} : v);
      }
  }

  /** Per vertex, the vertex its border edge runs to, as the taken triangles run (-1
   * where none leaves it): every vertex is one fan, so at most one does. */
  std::vector<index_t>
  bordersOut (std::size_t vertices) const
  {
    std::vector<index_t> next (vertices, -1);
    const auto reversed = [&] (std::uint32_t t) { return (flipped_[t] != 0); };
#pragma omp parallel num_threads(threads_)
    {
      std::vector<std::array<index_t, 2>> ends;
#pragma omp for schedule(dynamic, 4096)
      for (long long v = 0; v < static_cast<long long> (vertices); ++v)
        next[v] = fans_.borderOut (static_cast<index_t> (v), reversed, ends);
    }
    return (next);
  }

  /** Give each vertex of \a loop the normal of the taken triangles around it, as they
   * run: for the corners of the triangles that close the loop. Returns whether the
   * loop is a hole: whether the area it spans, as its edges run, faces against the
   * triangles around it (an outer border faces with them). */
  bool
  frameByTaken (const std::vector<index_t>& loop, const PointPositions& positions)
  {
    std::vector<std::uint32_t> around;
    Eigen::Vector3d around_normal = Eigen::Vector3d::Zero();
    for (const index_t v : loop) {
      fans_.takenAt (v, around);
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      for (const std::uint32_t t : around) {
        const Triangle& w = fans_.candidate (t);
        const Eigen::Vector3f p0 = positions[w[0]];
        const Eigen::Vector3f cross =
            (Eigen::Vector3f (positions[w[1]]) - p0).cross (positions[w[2]] - p0);
        normal += flipped_[t] ? -cross : cross;
      }
      const float length = normal.norm();
      if (length > 0.0f && std::isfinite (length)) {
        fans_.setNormal (v, normal / length);
        around_normal += (normal / length).cast<double>();
      }
    }
    const Eigen::Vector3d o = positions[loop[0]].cast<double>();
    Eigen::Vector3d spanned = Eigen::Vector3d::Zero();
    for (std::size_t i = 1; i + 1 < loop.size(); ++i)
      spanned += (positions[loop[i]].cast<double>() - o)
                     .cross (positions[loop[i + 1]].cast<double>() - o);
    return (spanned.dot (around_normal) < 0.0);
  }

  /** Whether \a loop is a hole of three edges: whatever way the area it spans faces
   * (a hole around a fold's tip faces sideways), no outer border is that short, but for
   * a lone triangle's own. */
  bool
  isTriangularHole (const std::vector<index_t>& loop) const
  {
    if (loop.size() != 3)
      return (false);
    const std::uint32_t t = fans_.find (loop[0], loop[1], loop[2]);
    return (t == VertexFans::none || !fans_.taken (t));
  }

  /** Add the counts of what became of the candidates to \a statistics. */
  void
  count (FanMeshStatistics& statistics) const
  {
    for (const State s : state_) {
      statistics.refused_edge += s == State::refused_edge;
      statistics.refused_overlap += s == State::refused_overlap;
      statistics.refused_orientation += s == State::refused_orientation;
      statistics.removed_extra_fans += s == State::removed;
      statistics.removed_slivers += s == State::removed_sliver;
    }
  }

  VertexFans&
  fans ()
  {
    return (fans_);
  }

private:
  using Triangle = VertexFans::Triangle;

  /** Take candidate \a t if it fits and can run the way its neighbours need: each
   * shared edge run along the other way. Components it joins that run the other way
   * round are turned; one joined to itself the other way round refuses it. */
  State
  tryToTake (std::uint32_t t)
  {
    std::uint32_t on_edges[3];
    switch (fans_.fit (t, on_edges)) {
    case Fit::fits:
      break;
    case Fit::edge:
      return (State::refused_edge);
    default:
      return (State::refused_overlap);
    }
    // For each taken neighbour across an edge: its component and the flip it needs t
    // to have.
    const Triangle& v = fans_.candidate (t);
    struct Need {
      std::uint32_t neighbor, root;
      bool flip;
      int edge;
    };
    Need needs[3];
    int count = 0;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t u = on_edges[i];
      if (u == VertexFans::none)
        continue;
      const auto [root, flipped] = forest_.find (u);
      // Shared edges run opposite ways: t runs v[i] to v[i + 1] unless flipped.
      needs[count++] = {u, root, sameDirection (u, v[i], v[(i + 1) % 3]) != flipped, i};
    }
    for (int a = 0; a < count; ++a)
      for (int b = a + 1; b < count; ++b)
        if (needs[a].root == needs[b].root && needs[a].flip != needs[b].flip)
          return (State::refused_orientation);
    // A neighbour's component not joined yet is as it was found: still its own root,
    // and needing the flip found.
    forest_.setFlip (t, count > 0 && needs[0].flip);
    for (int i = 0; i < count; ++i) {
      const int e = needs[i].edge;
      joinAcross (t, needs[i].neighbor, v[e], v[(e + 1) % 3]);
    }
    fans_.take (t);
    return (State::taken);
  }

  /** Join the component of \a t, which runs its edge \a from to \a to unless flipped,
   * with that of taken \a u across that edge, turning \a u's first where the two would
   * run the edge the same way. */
  void
  joinAcross (std::uint32_t t, std::uint32_t u, index_t from, index_t to)
  {
    const auto [own_root, t_flipped] = forest_.find (t);
    const auto [root, u_flipped] = forest_.find (u);
    if (root == own_root)
      return;
    if ((sameDirection (u, from, to) != u_flipped) != t_flipped)
      forest_.turn (root);
    forest_.join (own_root, root);
  }

  /** Whether taken triangle \a u runs its stored order from \a from to \a to. */
  bool
  sameDirection (std::uint32_t u, index_t from, index_t to) const
  {
    const Triangle& w = fans_.candidate (u);
    for (int i = 0; i < 3; ++i)
      if (w[i] == from)
        return (w[(i + 1) % 3] == to);
    return (false);
  }

  VertexFans fans_;
  OrientationForest forest_;
  std::vector<State> state_;
  std::vector<std::uint8_t> freed_;   ///< per vertex: a triangle of it was removed
  std::vector<std::uint8_t> queued_;  ///< removeExtraFans' work list, per vertex
  std::vector<std::uint8_t> flipped_; ///< per candidate, settleOrientation's flip
  std::uint32_t fixed_;               ///< the leading candidates that are fixed
  int threads_;
};

/** Turn each edge-connected component of \a triangles (vertex-connected is the same
 * where every vertex is one fan) that faces the wrong way. A component that encloses a
 * volume faces outward (positive signed volume): a closed one, or one whose vector area
 * (the sum of its triangles' area vectors, the area its boundary loops span) is under a
 * tenth of its area. Any other faces \a viewpoint: the side its area-weighted normals
 * point to, seen from there. Counts the components, and the closed ones (none of their
 * vertices on \a open_starts' loops), into \a statistics. */
void
orientComponents (const PointPositions& positions,
                  const Eigen::Vector3f& viewpoint,
                  const std::vector<index_t>& open_starts,
                  TriangleList& triangles,
                  FanMeshStatistics& statistics)
{
  const std::size_t n = positions.size();
  VertexComponents components (n);
  const auto root = [&] (index_t v) { return (components.root (v)); };
  for (const auto& t : triangles)
    components.join (t);
  // Per component (by its root, the smallest vertex): signed volume about the root's
  // point, and the facing of the area-weighted normals towards the viewpoint.
  std::vector<OrientationFigures> figures (n);
  std::vector<std::uint8_t> used (n, 0), open (n, 0);
  for (const auto& t : triangles) {
    const index_t r = root (t[0]);
    used[r] = 1;
    const Eigen::Vector3d o = positions[r].cast<double>();
    figures[r].add (positions[t[0]].cast<double>() - o,
                    positions[t[1]].cast<double>() - o,
                    positions[t[2]].cast<double>() - o,
                    viewpoint.cast<double>() - o);
  }
  for (const index_t v : open_starts)
    open[root (v)] = 1;
  std::vector<std::uint8_t> turn (n, 0);
  for (std::size_t r = 0; r < n; ++r)
    if (used[r]) {
      ++statistics.components;
      statistics.closed_components += !open[r];
      turn[r] = figures[r].turns (!open[r]);
    }
  for (auto& t : triangles)
    if (turn[root (t[0])])
      std::swap (t[1], t[2]);
}
} // namespace
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl

void
pcl::fan_mesh::buildManifoldMesh (const ManifoldParameters& parameters,
                                  const PointPositions& positions,
                                  const TriangleList& candidates,
                                  TriangleList duplicates,
                                  TriangleList& triangles,
                                  FanMeshStatistics& statistics)
{
  using namespace manifold;
  const int threads = threadCount (parameters.threads);
  statistics.candidates += candidates.size();
  // The candidates taken and the holes closed; their index by vertex is freed before
  // the flips.
  std::vector<index_t> open_starts;
  const FixedTriangles none;
  const FixedTriangles& fixed = parameters.fixed ? *parameters.fixed : none;
  {
    // The fixed triangles lead the candidates, less those over the vertices of one.
    TriangleList with_fixed;
    if (!fixed.triangles.empty()) {
      TriangleSelectionRecord record;
      record.reserve (positions.size(), fixed.triangles.size());
      for (const auto& t : fixed.triangles)
        record.insert (t[0], t[1], t[2]);
      with_fixed = fixed.triangles;
      for (const auto& t : candidates)
        if (!record.contains (t[0], t[1], t[2]))
          with_fixed.push_back (t);
    }
    const TriangleList& all = fixed.triangles.empty() ? candidates : with_fixed;
    ManifoldBuilder builder (positions, all, fixed.triangles.size(), threads);
    // The screen's spacing comes from the index of the candidates by vertex.
    std::optional<TriangleScreen> screen;
    if (parameters.screening && !TriangleScreen::passesAll (*parameters.screening))
      screen.emplace (
          *parameters.screening, positions, builder.fans().edgeSpacings (threads));
    const TriangleScreen* screening = screen ? &screen.value() : nullptr;
    builder.screenAndFrame (screening, statistics);
    builder.takeFixed (fixed.components, fixed.reversed);
    // Best first, each part's own candidates in parallel (they touch only the part's
    // vertices, and the components of its triangles), then those across parts; what the
    // removal of extra fans frees may take refused ones after all.
    std::vector<std::uint32_t> refused;
    {
      std::vector<std::uint32_t> order =
          voteOrder (positions, all, duplicates, builder.fans(), threads);
      TriangleList().swap (duplicates); // counted: freed before the taking
      order.erase (
          std::remove_if (order.begin(),
                          order.end(),
                          [&] (std::uint32_t t) { return (!builder.isTried (t)); }),
          order.end());
      std::vector<std::vector<std::uint32_t>> parts (1), refused_in (1);
      std::vector<std::uint32_t> across;
      // Fixed triangles make components across the parts: then one part takes all.
      if (parameters.part_of && fixed.triangles.empty()) {
        const std::vector<std::uint32_t>& part_of = *parameters.part_of;
        std::uint32_t count = 0;
        for (const std::uint32_t part : part_of)
          if (part != ~0u)
            count = std::max (count, part + 1);
        parts.resize (count);
        refused_in.resize (count);
        for (const std::uint32_t t : order) {
          const auto& v = all[t];
          const std::uint32_t part = part_of[v[0]];
          if (part != ~0u && part_of[v[1]] == part && part_of[v[2]] == part)
            parts[part].push_back (t);
          else
            across.push_back (t);
        }
      }
      else
        parts[0].swap (order);
      std::vector<std::uint32_t>().swap (order); // split up: freed before the taking
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
      for (long long p = 0; p < static_cast<long long> (parts.size()); ++p)
        builder.takeInOrder (parts[p], &refused_in[p]);
      for (const auto& r : refused_in)
        refused.insert (refused.end(), r.begin(), r.end());
      builder.takeInOrder (across, &refused);
    }
    builder.removeExtraFans (positions.size());
    // Taking more can split fans only at the vertices of what it took.
    {
      const std::vector<std::uint32_t> retried = builder.freedOf (refused);
      std::vector<std::uint32_t>().swap (refused);
      builder.takeInOrder (retried, nullptr);
      builder.removeExtraFans (builder.extraFanVerticesOf (retried));
    }
    builder.settleOrientation();

    // Each loop short enough is closed; a loop that cannot be is widened by a ring of
    // triangles and tried again, a few times, before its neighbours' closing is kept.
    const std::size_t max_edges =
        static_cast<std::size_t> (std::max (parameters.max_hole_edges, 0));
    std::vector<std::vector<index_t>> loops;
    TriangleList closing;
    std::size_t closed = 0;
    constexpr int widenings = 2;
    constexpr std::size_t unknown = ~std::size_t{0};
    std::map<std::vector<index_t>, std::size_t> earlier;
    std::vector<std::uint8_t> earlier_holes, earlier_closes;
    std::vector<TriangleList> earlier_closings;
    for (int round = 0;; ++round) {
      builder.removeSlivers (4, 50);
      traceBoundaryLoops (
          builder.bordersOut (positions.size()), max_edges, loops, open_starts);
      closing.clear();
      bool widened = false;
      closed = 0;
      // The loops share no vertex: each is framed and closed on its own, in parallel,
      // into its own list; then, in loop order, the closings are kept and the holes
      // that did not close are widened. A loop the round before had too, vertex for
      // vertex, has the same triangles around it (a change would have changed its
      // border): its closing is the one found then.
      std::vector<TriangleList> closings (loops.size());
      std::vector<std::uint8_t> holes (loops.size(), 0), closes (loops.size(), 0);
      std::vector<std::size_t> known (loops.size(), unknown);
      for (std::size_t i = 0; i < loops.size(); ++i) {
        const auto seen = earlier.find (loops[i]);
        if (seen != earlier.end()) {
          known[i] = seen->second;
          holes[i] = earlier_holes[known[i]];
          closes[i] = earlier_closes[known[i]];
          closings[i] = std::move (earlier_closings[known[i]]);
        }
      }
#pragma omp parallel for schedule(dynamic, 16) num_threads(threads)
      for (long long i = 0; i < static_cast<long long> (loops.size()); ++i) {
        if (known[i] != unknown)
          continue;
        holes[i] = (builder.frameByTaken (loops[i], positions) ||
                    builder.isTriangularHole (loops[i])) &&
                   builder.lengthInEdges (loops[i], positions) <= double (max_edges);
        closes[i] = holes[i] && (closeLoop (builder.fans(),
                                            positions,
                                            loops[i],
                                            LoopFit::in_gaps,
                                            screening,
                                            closings[i]) ||
                                 closeLoop (builder.fans(),
                                            positions,
                                            loops[i],
                                            LoopFit::least_folding,
                                            screening,
                                            closings[i]));
      }
      for (std::size_t i = 0; i < loops.size(); ++i) {
        if (closes[i]) {
          ++closed;
          closing.insert (closing.end(), closings[i].begin(), closings[i].end());
        }
        else if (holes[i] && round < widenings) {
          builder.widenHole (loops[i]);
          widened = true;
        }
        else
          open_starts.push_back (loops[i].front());
      }
      if (!widened)
        break;
      earlier.clear();
      for (std::size_t i = 0; i < loops.size(); ++i)
        earlier.emplace (loops[i], i);
      earlier_holes.swap (holes);
      earlier_closes.swap (closes);
      earlier_closings.swap (closings);
    }
    statistics.holes_filled += closed;
    builder.count (statistics);
    // Only the taken triangles and their ways round are read from here on: the rest
    // goes first, as the output list beside it would be the run's peak.
    builder.releaseAllButTaken();
    builder.orientedTriangles (triangles, closing.size());
    statistics.hole_triangles += closing.size();
    triangles.insert (triangles.end(), closing.begin(), closing.end());
  }
  // The parts of the taking, unless fixed triangles made them one.
  statistics.edges_flipped +=
      flipTowardsDelaunay (positions,
                           triangles,
                           8,
                           fixed.triangles.size(),
                           fixed.triangles.empty() ? parameters.part_of : nullptr,
                           threads);
  statistics.boundary_loops += open_starts.size();
  orientComponents (
      positions, parameters.viewpoint, open_starts, triangles, statistics);
}
