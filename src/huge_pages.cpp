/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/fan_mesh/huge_pages.h>

#include <algorithm>
#include <cstdint>
#include <new>
#include <utility>

#ifdef __linux__
#include <sys/mman.h>
#endif
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {
constexpr std::uintptr_t huge_page = std::uintptr_t (1) << 21;

/** \brief \a bytes rounded up to whole huge pages. */
/// PopulationThreads' count on this thread (1: no guard)
thread_local int population_threads = 1;

inline std::size_t
hugePagesOf (std::size_t bytes)
{
  return ((bytes + huge_page - 1) & ~static_cast<std::size_t> (huge_page - 1));
}

/** \brief Whether mapHugePages maps \a bytes. */
inline bool
hasMappingOfItsOwn (std::size_t bytes)
{
  return (bytes >= pcl::fan_mesh::huge_mapping_bytes &&
          bytes < pcl::fan_mesh::largest_huge_mapping_bytes);
}

/** \brief The whole pages of \a page bytes (a power of two) within [data, data +
 * bytes), as [begin, end) addresses; begin >= end when there is none. */
inline std::pair<std::uintptr_t, std::uintptr_t>
wholePages (const void* data, std::size_t bytes, std::uintptr_t page)
{
  const auto address = reinterpret_cast<std::uintptr_t> (data);
  return {(address + page - 1) & ~(page - 1), (address + bytes) & ~(page - 1)};
}
} // namespace

void
pcl::fan_mesh::adviseHugePages (void* data, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (!data || bytes < huge_page)
    return;
  const auto [begin, end] = wholePages (data, bytes, huge_page);
  if (end > begin)
    (void)madvise (reinterpret_cast<void*> (begin),
                   end - begin,
                   MADV_HUGEPAGE); // a hint: failure is harmless
#else
  (void)data;
  (void)bytes;
#endif
}

void
pcl::fan_mesh::populatePages (void* data, std::size_t bytes, int threads)
{
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  constexpr std::uintptr_t page = 4096;
  if (!data || bytes < 16 * page)
    return;
  // Plain variables, not a structured binding: the parallel loop uses them, and a
  // binding cannot be captured in C++17 (clang refuses it; the ThreadSanitizer build
  // uses clang).
  const std::pair<std::uintptr_t, std::uintptr_t> pages =
      wholePages (data, bytes, page);
  const std::uintptr_t begin = pages.first, end = pages.second;
  if (end <= begin)
    return;
  // Parts end on 2 MiB boundaries, so that no huge page is split between two threads.
  const auto parts = static_cast<long long> (((end - 1) >> 21) - (begin >> 21) + 1);
#pragma omp parallel for schedule(static)                                              \
    num_threads(threads < 1 ? 1 : threads) if (threads > 1 && parts > 1)
  for (long long p = 0; p < parts; ++p) {
    const std::uintptr_t from =
        std::max (begin, ((begin >> 21) + static_cast<std::uintptr_t> (p)) << 21);
    const std::uintptr_t to =
        std::min (end, ((begin >> 21) + static_cast<std::uintptr_t> (p) + 1) << 21);
    (void)madvise (reinterpret_cast<void*> (from),
                   to - from,
                   MADV_POPULATE_WRITE); // a hint: failure is harmless
  }
#else
  (void)data;
  (void)bytes;
  (void)threads;
#endif
}

void*
pcl::fan_mesh::mapHugePages (std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (!hasMappingOfItsOwn (bytes))
    return (nullptr);
  // Map a huge page more than needed, then unmap the ends that are not on whole huge
  // pages.
  const std::size_t length = hugePagesOf (bytes);
  void* mapped = mmap (nullptr,
                       length + huge_page,
                       PROT_READ | PROT_WRITE,
                       MAP_PRIVATE | MAP_ANONYMOUS,
                       -1,
                       0);
  if (mapped == MAP_FAILED)
    throw std::bad_alloc();
  const auto start = reinterpret_cast<std::uintptr_t> (mapped);
  const std::uintptr_t begin = wholePages (mapped, length + huge_page, huge_page).first;
  if (begin > start)
    (void)munmap (mapped, begin - start);
  (void)munmap (reinterpret_cast<void*> (begin + length), start + huge_page - begin);
  void* data = reinterpret_cast<void*> (begin);
  (void)madvise (data, length, MADV_HUGEPAGE); // a hint: failure is harmless
  // One write per huge page maps it (the mapping is fresh: its bytes are zero). A page
  // fault locks only this mapping, where madvise (MADV_POPULATE_WRITE) holds the
  // process's mapping lock, and so stalls other threads' mmap and munmap for as long as
  // a fresh huge page takes to map (up to milliseconds on a virtual machine whose host
  // backs the page anew).
  for (std::size_t at = 0; at < bytes; at += huge_page)
    static_cast<volatile char*> (data)[at] = 0;
  return (data);
#else
  (void)bytes;
  return (nullptr);
#endif
}

bool
pcl::fan_mesh::unmapHugePages (void* data, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (!hasMappingOfItsOwn (bytes))
    return (false);
  if (data)
    (void)munmap (data, hugePagesOf (bytes));
  return (true);
#else
  (void)data;
  (void)bytes;
  return (false);
#endif
}

pcl::fan_mesh::PopulationThreads::PopulationThreads (int threads)
: previous_ (population_threads)
{
  population_threads = std::max (threads, 1);
}

pcl::fan_mesh::PopulationThreads::~PopulationThreads()
{
  population_threads = previous_;
}

int
pcl::fan_mesh::PopulationThreads::current()
{
#ifdef _OPENMP
  if (omp_in_parallel())
    return (1);
#endif
  return (population_threads);
}
