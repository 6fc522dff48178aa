/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The k best candidates of a nearest-neighbour scan, and the vectorised distance kernel
 * that feeds them: shared by the project's searches (SortedAxis, UniformGrid).
 */

#pragma once

#include <pcl/fan_mesh/exports.h>
#include <pcl/types.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pcl {
namespace search {
namespace detail {
/** \brief Largest k kept in a SortedBest; larger k use a BufferedBest. */
constexpr int sorted_best_capacity = 32;

/** \brief The k (≤ sorted_best_capacity) closest candidates so far, insertion-sorted in
 * arrays of its own (a local object: the compiler keeps its state in registers). Only
 * squared distances strictly below worst () are accepted. A candidate is an id: the
 * cloud index, or (one table scanned) the rank in that table, mapped to the cloud index
 * by write (), so the hot loop never touches the index array. */
class SortedBest {
public:
  SortedBest (int k, float sqr_bound) : k_ (k), worst_ (sqr_bound) {}

  inline float
  worst () const
  {
    return (worst_);
  }

  /** \pre sqr_distance < worst () */
  inline float
  insert (float sqr_distance, index_t id)
  {
    int j = count_ < k_ ? count_++ : k_ - 1;
    for (; j > 0 && dist_[j - 1] > sqr_distance; --j) {
      dist_[j] = dist_[j - 1];
      id_[j] = id_[j - 1];
    }
    dist_[j] = sqr_distance;
    id_[j] = id;
    if (count_ == k_)
      worst_ = dist_[k_ - 1];
    return (worst_);
  }

  /** \brief As insert, but ignores an id already held. */
  inline void
  insertUnique (float sqr_distance, index_t id)
  {
    if (std::find (id_, id_ + count_, id) == id_ + count_)
      insert (sqr_distance, id);
  }

  /** \brief Ascending results, ids mapped through id_to_index unless it is null. */
  int
  write (const index_t* id_to_index,
         Indices& k_indices,
         std::vector<float>& k_sqr_distances) const
  {
    k_indices.resize (count_);
    k_sqr_distances.assign (dist_, dist_ + count_);
    for (int i = 0; i < count_; ++i)
      k_indices[i] = id_to_index ? id_to_index[id_[i]] : id_[i];
    return (count_);
  }

private:
  float dist_[sorted_best_capacity];
  index_t id_[sorted_best_capacity];
  int k_;
  int count_{0};
  float worst_;
};

/** \brief As SortedBest for any k: candidates are appended to a buffer, which is cut to
 * its k best (by squared distance, then id) with a selection each time it holds 2k, so
 * that an insertion costs O(1) amortized where a heap's costs O(log k) (a far search
 * keeps hundreds). worst () is the farthest of the first k, then tightens at each cut,
 * so more candidates are taken than a heap would take, but the k kept are the nearest
 * of them all the same; in src/k_best.cpp. */
class PCL_FAN_MESH_EXPORTS BufferedBest {
public:
  BufferedBest (int k, float sqr_bound)
  : k_ (static_cast<std::size_t> (k)), worst_ (sqr_bound)
  {
    kept_.reserve (std::min<std::size_t> (2 * k_, 4096));
  }

  inline float
  worst () const
  {
    return (worst_);
  }

  /** \pre sqr_distance < worst () */
  inline float
  insert (float sqr_distance, index_t id)
  {
    kept_.push_back (keyOf (sqr_distance, id));
    if (kept_.size() == k_) // the first k (a cut leaves k, then one more comes)
      worst_ = distanceOf (*std::max_element (kept_.cbegin(), kept_.cend()));
    else if (kept_.size() >= 2 * k_)
      cut();
    return (worst_);
  }

  void
  insertUnique (float sqr_distance, index_t id);

  int
  write (const index_t* id_to_index,
         Indices& k_indices,
         std::vector<float>& k_sqr_distances);

private:
  /** \brief A candidate as one integer that orders as (squared distance, id): the bits
   * of a float of at least +0 order as its value, and ids are at least 0. */
  static inline std::uint64_t
  keyOf (float sqr_distance, index_t id)
  {
    static_assert (sizeof (index_t) <= sizeof (std::uint32_t),
                   "a key holds a 32-bit id (PCL's default index_t)");
    std::uint32_t bits;
    std::memcpy (&bits, &sqr_distance, sizeof (bits));
    return ((std::uint64_t (bits) << 32) | static_cast<std::uint32_t> (id));
  }
  static inline float
  distanceOf (std::uint64_t key)
  {
    const auto bits = static_cast<std::uint32_t> (key >> 32);
    float sqr_distance;
    std::memcpy (&sqr_distance, &bits, sizeof (bits));
    return (sqr_distance);
  }
  static inline index_t
  idOf (std::uint64_t key)
  {
    return (static_cast<index_t> (static_cast<std::uint32_t> (key)));
  }

  /** \brief Keeps the k best of the buffer; worst () becomes the k-th's distance. */
  void
  cut ();

  std::vector<std::uint64_t> kept_;
  std::size_t k_;
  float worst_;
};

/** \brief scan (best) with the k-best container for \a k, accepting squared distances
 * below \a sqr_bound: a SortedBest up to sorted_best_capacity, a BufferedBest beyond.
 * The container is local to this call, so that where scan is inlined a SortedBest's
 * state stays in registers. \return what scan returns */
template <typename ScanT>
inline int
withKBest (int k, float sqr_bound, const ScanT& scan)
{
  if (k <= sorted_best_capacity) {
    SortedBest best (k, sqr_bound);
    return (scan (best));
  }
  BufferedBest best (k, sqr_bound);
  return (scan (best));
}

/** \brief Points a scan takes between two checks of its stopping rule (≤ 32: a bit
 * mask). */
constexpr std::ptrdiff_t scan_chunk = 32;

/** \brief Squared distances of count (≤ scan_chunk) points (x, y, z arrays) to the
 * query into out, summed x, y, z in that order as FLANN's L2_Simple does, so distances
 * agree to the bit. Returns the mask of those below bound (bit i: point i). */
inline std::uint32_t
closerMask (const float* x,
            const float* y,
            const float* z,
            const float query[3],
            std::ptrdiff_t count,
            float bound,
            float* out)
{
  std::ptrdiff_t i = 0;
  std::uint32_t mask = 0;
#if defined(__SSE2__)
  const __m128 qx = _mm_set1_ps (query[0]), qy = _mm_set1_ps (query[1]);
  const __m128 qz = _mm_set1_ps (query[2]), b = _mm_set1_ps (bound);
  for (; i + 4 <= count; i += 4) {
    const __m128 dx = _mm_sub_ps (qx, _mm_loadu_ps (x + i));
    const __m128 dy = _mm_sub_ps (qy, _mm_loadu_ps (y + i));
    const __m128 dz = _mm_sub_ps (qz, _mm_loadu_ps (z + i));
    const __m128 d2 = _mm_add_ps (_mm_add_ps (_mm_mul_ps (dx, dx), _mm_mul_ps (dy, dy)),
                                  _mm_mul_ps (dz, dz));
    _mm_storeu_ps (out + i, d2);
    mask |= static_cast<std::uint32_t> (_mm_movemask_ps (_mm_cmplt_ps (d2, b))) << i;
  }
#endif
  for (; i < count; ++i) {
    const float dx = query[0] - x[i];
    const float dy = query[1] - y[i];
    const float dz = query[2] - z[i];
    out[i] = dx * dx + dy * dy + dz * dz;
    mask |= static_cast<std::uint32_t> (out[i] < bound) << i;
  }
  return (mask);
}

/** \brief Position of the lowest set bit of mask (≠ 0). */
inline int
lowestBit (std::uint32_t mask)
{
#if defined(__GNUC__)
  return (__builtin_ctz (mask));
#else
  int bit = 0;
  for (; !(mask & 1u); mask >>= 1)
    ++bit;
  return (bit);
#endif
}
} // namespace detail
} // namespace search
} // namespace pcl
