/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Which way round each triangle runs, kept consistent across shared edges while the
 * manifold mesh grows.
 */

#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace pcl {
namespace fan_mesh {
namespace manifold {
/** \brief Triangles joined into components (union-find), each knowing whether it is
 * flipped (runs against its stored vertex order): a flip relative to its parent, and at
 * a root the component's own. A whole component turns by its root's flip alone, so two
 * components that meet the wrong way round are reconciled at once. */
class OrientationForest {
public:
  explicit OrientationForest (std::size_t triangles)
  : parent_ (triangles), flip_ (triangles, 0), size_ (triangles, 1)
  {
    for (std::size_t t = 0; t < triangles; ++t)
      parent_[t] = static_cast<std::uint32_t> (t);
  }

  /** \brief The root of \a t's component, and whether \a t is flipped. */
  std::pair<std::uint32_t, bool>
  find (std::uint32_t t)
  {
    // Two passes: the flip up to the root, then path compression keeping it.
    std::uint32_t root = t;
    bool to_root = false; // the flips below the root
    while (parent_[root] != root) {
      to_root ^= flip_[root] != 0;
      root = parent_[root];
    }
    bool below = to_root;
    for (std::uint32_t node = t; parent_[node] != root;) {
      const std::uint32_t up = parent_[node];
      const bool own = flip_[node] != 0;
      parent_[node] = root;
      flip_[node] = below;
      below ^= own;
      node = up;
    }
    return {root, to_root != (flip_[root] != 0)};
  }

  /** \brief Whether \a t is flipped. */
  bool
  flipped (std::uint32_t t)
  {
    return (find (t).second);
  }

  /** \brief Turn the whole component of root \a root. */
  void
  turn (std::uint32_t root)
  {
    flip_[root] ^= 1;
  }

  /** \brief Join the components of roots \a a and \a b (a != b), every triangle keeping
   * its flip. */
  void
  join (std::uint32_t a, std::uint32_t b)
  {
    if (size_[a] < size_[b])
      std::swap (a, b);
    // b under a: b's triangles' flips are (their flips below b) ^ flip_[b]; under a
    // they get ^ (b's new flip) ^ flip_[a].
    flip_[b] ^= flip_[a];
    parent_[b] = a;
    size_[a] += size_[b];
  }

  /** \brief One more triangle, alone in its component and not flipped. \return its
   * number. */
  std::uint32_t
  add ()
  {
    parent_.push_back (static_cast<std::uint32_t> (parent_.size()));
    flip_.push_back (0);
    size_.push_back (1);
    return (parent_.back());
  }

  /** \brief The number of triangles. */
  inline std::size_t
  size () const
  {
    return (parent_.size());
  }

  /** \brief Set the flip of \a t, alone in its component. */
  void
  setFlip (std::uint32_t t, bool flipped)
  {
    flip_[t] = flipped;
  }

private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> flip_;
  std::vector<std::uint32_t> size_;
};
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
