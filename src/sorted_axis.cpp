/*
 * pcl_fan_mesh — pcl::search::SortedAxis: the table sort, the k-best heap for large k, and the
 * explicit instantiation for the XYZ point types.
 */

#include <pcl/search/impl/sorted_axis.hpp>
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

#include <array>
#include <cstring>

namespace
{
  /** \brief Unsigned key with the order of the (finite) float: flip all bits of negatives, the
    * sign bit of the others. */
  inline std::uint32_t
  sortKey (float value)
  {
    std::uint32_t bits;
    std::memcpy (&bits, &value, sizeof (bits));
    return ((bits & 0x80000000u) ? ~bits : (bits | 0x80000000u));
  }
} // namespace

float
pcl::search::detail::HeapBest::insert (float sqr_distance, index_t id)
{
  if (static_cast<int> (heap_.size ()) == k_)
  {
    std::pop_heap (heap_.begin (), heap_.end ());
    heap_.pop_back ();
  }
  heap_.emplace_back (sqr_distance, id);
  std::push_heap (heap_.begin (), heap_.end ());
  return (worst ());
}

void
pcl::search::detail::HeapBest::insertUnique (float sqr_distance, index_t id)
{
  if (std::none_of (heap_.cbegin (), heap_.cend (), [id] (const auto& e) { return (e.second == id); }))
    insert (sqr_distance, id);
}

int
pcl::search::detail::HeapBest::write (const index_t* id_to_index, Indices& k_indices,
                                      std::vector<float>& k_sqr_distances)
{
  std::sort_heap (heap_.begin (), heap_.end ());
  k_indices.resize (heap_.size ());
  k_sqr_distances.resize (heap_.size ());
  for (std::size_t i = 0; i < heap_.size (); ++i)
  {
    k_sqr_distances[i] = heap_[i].first;
    k_indices[i] = id_to_index ? id_to_index[heap_[i].second] : heap_[i].second;
  }
  return (static_cast<int> (heap_.size ()));
}

void
pcl::search::detail::sortByCoordinate (SearchPoints& records, int axis, SearchPoints& buffer)
{
  // LSD radix sort, digits of 11, 11 and 10 bits; each pass is a stable counting sort, and a
  // pass whose digit is the same for all records (common: shared sign and exponent) is skipped.
  constexpr int passes = 3;
  constexpr int digit_bits[passes] = {11, 11, 10};
  constexpr int shift[passes] = {0, 11, 22};
  std::array<std::vector<std::size_t>, passes> counts;
  for (int p = 0; p < passes; ++p)
    counts[p].assign ((std::size_t (1) << digit_bits[p]) + 1, 0);
  for (const auto& record : records)
  {
    const std::uint32_t key = sortKey (record.xyz[axis]);
    for (int p = 0; p < passes; ++p)
      ++counts[p][((key >> shift[p]) & ((1u << digit_bits[p]) - 1u)) + 1];
  }
  buffer.resize (records.size ());
  for (int p = 0; p < passes; ++p)
  {
    std::vector<std::size_t>& start = counts[p];
    if (std::any_of (start.cbegin (), start.cend (), [&] (std::size_t c) { return (c == records.size ()); }))
      continue;
    for (std::size_t d = 1; d < start.size (); ++d)  // prefix sums: first slot of each digit
      start[d] += start[d - 1];
    const std::uint32_t mask = (1u << digit_bits[p]) - 1u;
    for (const auto& record : records)
      buffer[start[(sortKey (record.xyz[axis]) >> shift[p]) & mask]++] = record;
    records.swap (buffer);
  }
}

PCL_INSTANTIATE(SortedAxis, PCL_XYZ_POINT_TYPES)
