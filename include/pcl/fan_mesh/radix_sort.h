/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The stable LSD radix sort behind the searches' sorted tables and the Morton walk:
 * O(n), several times faster than std::sort on millions of points.
 */

#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief Sort \a items stably by the unsigned key \a key_of (item) of \a key_bits
 * bits, in passes of \a DigitBits bits from the lowest; \a buffer is scratch of the
 * same type. One read of the items counts every pass's digits, and a pass whose digit
 * is the same for all items (common: shared high bits) is skipped. */
template <int DigitBits, typename Items, typename KeyOf>
void
radixSort (Items& items, Items& buffer, int key_bits, const KeyOf& key_of)
{
  constexpr std::size_t radix = std::size_t (1) << DigitBits;
  constexpr std::uint64_t mask = radix - 1;
  const int passes = (key_bits + DigitBits - 1) / DigitBits;
  std::vector<std::size_t> counts (static_cast<std::size_t> (passes) * (radix + 1), 0);
  for (const auto& item : items) {
    const std::uint64_t key = key_of (item);
    for (int p = 0; p < passes; ++p)
      ++counts[p * (radix + 1) + ((key >> (p * DigitBits)) & mask) + 1];
  }
  buffer.resize (items.size());
  for (int p = 0; p < passes; ++p) {
    const auto start = counts.begin() + p * (radix + 1);
    if (std::any_of (start + 1, start + (radix + 1), [&] (std::size_t c) {
          return (c == items.size());
        }))
      continue;
    for (std::size_t d = 1; d <= radix;
         ++d) // prefix sums: the first slot of each digit
      start[d] += start[d - 1];
    for (const auto& item : items)
      buffer[start[(key_of (item) >> (p * DigitBits)) & mask]++] = item;
    items.swap (buffer);
  }
}
} // namespace fan_mesh
} // namespace pcl
