/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * pcl::fan_mesh::HugePageAllocator: buffers of every size class (std::allocator's
 * memory, a mapping of their own, std::allocator's again) keep their contents through
 * growth, copies and frees; the mappings are on 2 MiB boundaries; the mapping functions
 * refuse the sizes they do not map; PopulationThreads sets the count that populates a
 * buffer on its own thread, outside parallel regions, and restores the one before.
 */

#include <pcl/fan_mesh/huge_pages.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <thread>
#include <vector>

namespace {

using pcl::fan_mesh::huge_mapping_bytes;
using pcl::fan_mesh::largest_huge_mapping_bytes;
using pcl::fan_mesh::LargeVector;

constexpr std::uintptr_t huge_page = std::uintptr_t (1) << 21;

/** Elements of 4 bytes that make a buffer of \a bytes. */
std::size_t
elementsOf (std::size_t bytes)
{
  return (bytes / sizeof (std::uint32_t));
}

TEST (HugePageAllocator, EverySizeClassKeepsItsContents)
{
  for (const std::size_t bytes : {std::size_t (4096),
                                  huge_mapping_bytes - 4,
                                  huge_mapping_bytes,
                                  std::size_t (3) << 20,
                                  largest_huge_mapping_bytes - 4,
                                  largest_huge_mapping_bytes,
                                  std::size_t (9) << 20}) {
    SCOPED_TRACE (bytes);
    LargeVector<std::uint32_t> v (elementsOf (bytes));
    std::iota (v.begin(), v.end(), 7u);
    const LargeVector<std::uint32_t> copy (v);
    // Growth moves the elements into a buffer of the next size class.
    for (std::uint32_t i = 0; i < elementsOf (bytes) / 2 + 1; ++i)
      v.push_back (i);
    for (std::size_t i = 0; i < copy.size(); ++i)
      ASSERT_EQ (v[i], copy[i]);
    EXPECT_EQ (v[copy.size()], 0u);
    EXPECT_EQ (copy.back(), static_cast<std::uint32_t> (7 + copy.size() - 1));
    LargeVector<std::uint32_t>().swap (v);
    EXPECT_EQ (v.capacity(), 0u);
  }
}

TEST (HugePageAllocator, BuffersOfTheMappedSizesStartOnHugePages)
{
  void* mapped = pcl::fan_mesh::mapHugePages (huge_mapping_bytes);
#ifdef __linux__
  ASSERT_NE (mapped, nullptr);
  EXPECT_EQ (reinterpret_cast<std::uintptr_t> (mapped) % huge_page, 0u);
  // The whole rounded-up length is writable: the mapping is whole 2 MiB pages.
  static_cast<char*> (mapped)[huge_page - 1] = 1;
  EXPECT_TRUE (pcl::fan_mesh::unmapHugePages (mapped, huge_mapping_bytes));
  const LargeVector<std::uint32_t> v (elementsOf (3u << 20));
  EXPECT_EQ (reinterpret_cast<std::uintptr_t> (v.data()) % huge_page, 0u);
#else
  EXPECT_EQ (mapped, nullptr);
#endif
}

TEST (HugePageAllocator, OtherSizesAreLeftToTheCaller)
{
  EXPECT_EQ (pcl::fan_mesh::mapHugePages (huge_mapping_bytes - 1), nullptr);
  EXPECT_EQ (pcl::fan_mesh::mapHugePages (largest_huge_mapping_bytes), nullptr);
  EXPECT_EQ (pcl::fan_mesh::mapHugePages (0), nullptr);
  EXPECT_FALSE (pcl::fan_mesh::unmapHugePages (nullptr, huge_mapping_bytes - 1));
  EXPECT_FALSE (pcl::fan_mesh::unmapHugePages (nullptr, largest_huge_mapping_bytes));
}

TEST (HugePageAllocator, ImpossibleSizesThrow)
{
  pcl::fan_mesh::HugePageAllocator<std::uint64_t> allocator;
  EXPECT_THROW (allocator.allocate (std::size_t (-1) / 4), std::bad_alloc);
}

TEST (PopulationThreads, SetsTheCountOnItsThreadOutsideParallelRegions)
{
  using pcl::fan_mesh::PopulationThreads;
  EXPECT_EQ (PopulationThreads::current(), 1);
  {
    const PopulationThreads outer (4);
    EXPECT_EQ (PopulationThreads::current(), 4);
    {
      const PopulationThreads inner (0); // below one: one
      EXPECT_EQ (PopulationThreads::current(), 1);
    }
    EXPECT_EQ (PopulationThreads::current(), 4);
    int elsewhere = 0;
    std::thread ([&] { elsewhere = PopulationThreads::current(); }).join();
    EXPECT_EQ (elsewhere, 1);
#ifdef _OPENMP
    int in_parallel = 0;
#pragma omp parallel num_threads(2) reduction(max : in_parallel)
    in_parallel = PopulationThreads::current();
    EXPECT_EQ (in_parallel, 1);
#endif
    // A buffer allocated under the guard (populated by its 4 threads) holds what is
    // written to it.
    LargeVector<std::uint32_t> buffer (elementsOf (std::size_t (8) << 20));
    std::iota (buffer.begin(), buffer.end(), 0u);
    EXPECT_EQ (buffer.back(), buffer.size() - 1);
  }
  EXPECT_EQ (PopulationThreads::current(), 1);
}

} // namespace
