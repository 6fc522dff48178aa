/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Large buffers on transparent huge pages, their pages populated when they are allocated: the first
 * touch of a fresh 4 KiB page is a page fault, and on a virtual machine a fault costs far more than
 * writing the page, or than the kernel populating all the pages in one call. 2 MiB pages need 512
 * times fewer faults.
 */

#pragma once

#include <pcl/surface/fan_mesh_exports.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace pcl
{
  namespace fan_mesh
  {
    /** \brief Ask the kernel to back the whole 2 MiB pages within [data, data + bytes) by transparent
      * huge pages when they are first touched (Linux madvise (MADV_HUGEPAGE); a hint, and nothing on
      * other systems, for less than 4 MiB, or when the kernel's THP setting is "never"). */
    PCL_FAN_MESH_EXPORTS void
    adviseHugePages (void* data, std::size_t bytes);

    /** \brief Have the kernel map, writable, every whole page within [data, data + bytes) now, in one
      * call, rather than at one page fault each when the pages are first written (Linux madvise
      * (MADV_POPULATE_WRITE), since 5.14; a hint: nothing on other systems or for less than 64 KiB).
      * The bytes are left as they are. For memory about to be filled: it is committed at once. With
      * \a threads > 1 (OpenMP), parts of 2 MiB pages are populated side by side: fresh memory is
      * slow to map on a virtual machine, and no faster for one thread asking for all of it. */
    PCL_FAN_MESH_EXPORTS void
    populatePages (void* data, std::size_t bytes, int threads = 1);

    /** \brief std::allocator that advises huge pages for, and populates, every allocation it makes
      * (adviseHugePages, populatePages): for buffers that are filled once allocated. */
    template <typename T>
    struct HugePageAllocator
    {
      using value_type = T;

      HugePageAllocator () = default;
      template <typename U> HugePageAllocator (const HugePageAllocator<U>&) {}

      T*
      allocate (std::size_t n)
      {
        T* data = std::allocator<T> ().allocate (n);
        adviseHugePages (data, n * sizeof (T));
        populatePages (data, n * sizeof (T));
        return (data);
      }

      void
      deallocate (T* data, std::size_t n) { std::allocator<T> ().deallocate (data, n); }

      template <typename U> bool operator== (const HugePageAllocator<U>&) const { return (true); }
      template <typename U> bool operator!= (const HugePageAllocator<U>&) const { return (false); }
    };

    /** \brief A buffer of the size of the cloud (or of the mesh), on huge pages, populated. */
    template <typename T>
    using LargeVector = std::vector<T, HugePageAllocator<T> >;

    /** \brief Reserve room for \a n elements in \a v, a vector whose type an interface fixes, and
      * advise huge pages for and populate the room not yet in use (on \a threads threads): call it
      * before filling \a v. */
    template <typename T, typename Allocator> void
    reserveOnHugePages (std::vector<T, Allocator>& v, std::size_t n, int threads = 1)
    {
      v.reserve (n);
      adviseHugePages (v.data () + v.size (), (v.capacity () - v.size ()) * sizeof (T));
      populatePages (v.data () + v.size (), (v.capacity () - v.size ()) * sizeof (T), threads);
    }
  } // namespace fan_mesh
} // namespace pcl
