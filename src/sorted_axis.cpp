/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl::search::SortedAxis: the table sort and the explicit instantiation for the
 * XYZ point types.
 */

#include <pcl/fan_mesh/radix_sort.h>
#include <pcl/point_types.h>

#include <pcl/impl/instantiate.hpp>
#include <pcl/search/impl/sorted_axis.hpp>

#include <cstring>

namespace {
/** \brief Unsigned key with the order of the (finite) float: flip all bits of
 * negatives, the sign bit of the others. */
inline std::uint32_t
sortKey (float value)
{
  std::uint32_t bits;
  std::memcpy (&bits, &value, sizeof (bits));
  return ((bits & 0x80000000u) ? ~bits : (bits | 0x80000000u));
}
} // namespace

using pcl::fan_mesh::radixSort;
using pcl::search::detail::SearchPoint;

void
pcl::search::detail::sortByCoordinate (SearchPoints& records,
                                       int axis,
                                       SearchPoints& buffer)
{
  radixSort<11> (records, buffer, 32, [axis] (const SearchPoint& record) {
    return (sortKey (record.xyz[axis]));
  });
}

PCL_INSTANTIATE (SortedAxis, PCL_XYZ_POINT_TYPES)
