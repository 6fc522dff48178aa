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
#include <stdexcept>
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
  /** \brief \a triangles triangles, each alone and not flipped; at most 2^31 - 1. */
  explicit OrientationForest (std::size_t triangles)
  {
    if (triangles > size_mask)
      throw std::length_error ("OrientationForest: more than 2^31 - 1 triangles");
    link_.assign (triangles, root_bit | 1u);
    flip_.assign (triangles, 0);
  }

  /** \brief The root of \a t's component, and whether \a t is flipped. */
  std::pair<std::uint32_t, bool>
  find (std::uint32_t t)
  {
    // Two passes: the flip up to the root, then path compression keeping it.
    std::uint32_t root = t;
    bool to_root = false; // the flips below the root
    while (!isRoot (root)) {
      to_root ^= flip_[root] != 0;
      root = link_[root];
    }
    bool below = to_root;
    for (std::uint32_t node = t; node != root && link_[node] != root;) {
      const std::uint32_t up = link_[node];
      const bool own = flip_[node] != 0;
      link_[node] = root;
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
   * its flip: the smaller goes under the larger (under \a a when of one size). */
  void
  join (std::uint32_t a, std::uint32_t b)
  {
    if ((link_[a] & size_mask) < (link_[b] & size_mask))
      std::swap (a, b);
    // b under a: b's triangles' flips are (their flips below b) ^ flip_[b]; under a
    // they get ^ (b's new flip) ^ flip_[a].
    flip_[b] ^= flip_[a];
    link_[a] = root_bit | ((link_[a] & size_mask) + (link_[b] & size_mask));
    link_[b] = a;
  }

  /** \brief One more triangle, alone in its component and not flipped. \return its
   * number. */
  std::uint32_t
  add ()
  {
    if (link_.size() >= size_mask)
      throw std::length_error ("OrientationForest: more than 2^31 - 1 triangles");
    link_.push_back (root_bit | 1u);
    flip_.push_back (0);
    return (static_cast<std::uint32_t> (link_.size() - 1));
  }

  /** \brief The number of triangles. */
  inline std::size_t
  size () const
  {
    return (link_.size());
  }

  /** \brief Set the flip of \a t, alone in its component. */
  void
  setFlip (std::uint32_t t, bool flipped)
  {
    flip_[t] = flipped;
  }

private:
  static constexpr std::uint32_t root_bit = 0x80000000u;
  static constexpr std::uint32_t size_mask = root_bit - 1u;

  inline bool
  isRoot (std::uint32_t t) const
  {
    return ((link_[t] & root_bit) != 0);
  }

  /// per triangle: at a root, root_bit and its component's size; else its parent
  std::vector<std::uint32_t> link_;
  std::vector<std::uint8_t> flip_;
};
} // namespace manifold
} // namespace fan_mesh
} // namespace pcl
