/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Large buffers on transparent huge pages, their pages populated when they are
 * allocated: the first touch of a fresh 4 KiB page is a page fault, and on a virtual
 * machine a fault costs far more than writing the page, or than the kernel populating
 * all the pages in one call. 2 MiB pages need 512 times fewer faults.
 */

#pragma once

#include <pcl/fan_mesh/exports.h>

#include <cstddef>
#include <memory>
#include <new>
#include <vector>

namespace pcl {
namespace fan_mesh {
/** \brief Ask the kernel to back the whole 2 MiB pages within [data, data + bytes) by
 * transparent huge pages when they are first touched (Linux madvise (MADV_HUGEPAGE); a
 * hint, and nothing on other systems, when no whole 2 MiB page is within, or when the
 * kernel's THP setting is "never"). */
PCL_FAN_MESH_EXPORTS void
adviseHugePages (void* data, std::size_t bytes);

/** \brief Have the kernel map, writable, every whole page within [data, data + bytes)
 * now, in one call, rather than at one page fault each when the pages are first written
 * (Linux madvise (MADV_POPULATE_WRITE), since 5.14; a hint: nothing on other systems or
 * for less than 64 KiB). The bytes are left as they are. For memory about to be filled:
 * it is committed at once. With \a threads > 1 (OpenMP), parts of 2 MiB pages are
 * populated side by side: fresh memory is slow to map on a virtual machine, and no
 * faster for one thread asking for all of it. */
PCL_FAN_MESH_EXPORTS void
populatePages (void* data, std::size_t bytes, int threads = 1);

/** \brief For \a bytes from huge_mapping_bytes up to (not including)
 * largest_huge_mapping_bytes (on Linux): a mapping of its own, aligned to 2 MiB and
 * rounded up to whole 2 MiB pages, advised huge pages and populated, so that a buffer
 * of less than a few huge pages needs no 4 KiB page faults (its resident size is
 * rounded up to 2 MiB). Null for other sizes (or other systems): the caller allocates
 * them itself. Larger buffers are left to the C++ allocator, whose memory is recycled
 * between buffers (a recycled page needs no fault) and whose whole 2 MiB pages
 * adviseHugePages covers. Throws std::bad_alloc when the system has no room. */
PCL_FAN_MESH_EXPORTS void*
mapHugePages (std::size_t bytes);

/** \brief Unmap \a data, \a bytes long, from mapHugePages; false (and nothing done) for
 * a size mapHugePages does not map. */
PCL_FAN_MESH_EXPORTS bool
unmapHugePages (void* data, std::size_t bytes);

/** \brief The smallest allocation mapHugePages maps: a huge page costs about as much to
 * map as 20 to 40 fresh 4 KiB pages on a virtual machine, so from 512 KiB (128 pages)
 * on it is the cheaper, at a resident cost of at most 2 MiB per buffer. */
constexpr std::size_t huge_mapping_bytes = std::size_t (1) << 19;

/** \brief The allocations from which mapHugePages leaves buffers to the C++ allocator.
 */
constexpr std::size_t largest_huge_mapping_bytes = std::size_t (1) << 22;

/** \brief While it lives, HugePageAllocator populates the buffers that the thread
 * which made it allocates outside a parallel region with \a threads threads
 * (populatePages): a reconstruction's own count, so that a buffer allocated between
 * its parallel steps is mapped by all of them. Elsewhere (other threads, parallel
 * regions, no guard) one thread populates. Guards nest; each restores the count it
 * found. */
class PCL_FAN_MESH_EXPORTS PopulationThreads {
public:
  explicit PopulationThreads (int threads);
  ~PopulationThreads();
  PopulationThreads (const PopulationThreads&) = delete;
  PopulationThreads&
  operator= (const PopulationThreads&) = delete;

  /** \brief The threads that populate a buffer allocated here and now. */
  static int
  current ();

private:
  int previous_;
};

/** \brief std::allocator that gives every allocation its huge pages, populated: in
 * mapHugePages' range a mapping of its own, otherwise std::allocator's memory
 * (adviseHugePages, populatePages with PopulationThreads::current ()). For buffers
 * that are filled once allocated. */
template <typename T>
struct HugePageAllocator {
  using value_type = T;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator (const HugePageAllocator<U>&)
  {}

  T*
  allocate (std::size_t n)
  {
    if (n > std::size_t (-1) / sizeof (T))
      throw std::bad_alloc();
    if (void* mapped = mapHugePages (n * sizeof (T)))
      return (static_cast<T*> (mapped));
    T* data = std::allocator<T>().allocate (n);
    adviseHugePages (data, n * sizeof (T));
    populatePages (data, n * sizeof (T), PopulationThreads::current());
    return (data);
  }

  void
  deallocate (T* data, std::size_t n)
  {
    if (!unmapHugePages (data, n * sizeof (T)))
      std::allocator<T>().deallocate (data, n);
  }

  template <typename U>
  bool
  operator== (const HugePageAllocator<U>&) const
  {
    return (true);
  }
  template <typename U>
  bool
  operator!= (const HugePageAllocator<U>&) const
  {
    return (false);
  }
};

/** \brief A buffer of the size of the cloud (or of the mesh), on huge pages, populated.
 */
template <typename T>
using LargeVector = std::vector<T, HugePageAllocator<T>>;

/** \brief Reserve room for \a n elements in \a v, a vector whose type an interface
 * fixes, advise huge pages for the room not yet in use, and populate it up to the n-th
 * element (on \a threads threads; room reserved beyond, by an estimate, stays
 * unmapped): call it before filling \a v. */
template <typename T, typename Allocator>
void
reserveOnHugePages (std::vector<T, Allocator>& v, std::size_t n, int threads = 1)
{
  v.reserve (n);
  adviseHugePages (v.data() + v.size(), (v.capacity() - v.size()) * sizeof (T));
  if (n > v.size())
    populatePages (v.data() + v.size(), (n - v.size()) * sizeof (T), threads);
}
} // namespace fan_mesh
} // namespace pcl
