/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Large buffers on transparent huge pages: on a cloud of millions of points the first touch of the
 * buffers' 4 KiB pages (hundreds of thousands of page faults) costs as much as a good part of the
 * meshing; 2 MiB pages need 512 times fewer.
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

    /** \brief std::allocator that advises huge pages for every allocation it makes (small ones are
      * left alone by adviseHugePages). */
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
        return (data);
      }

      void
      deallocate (T* data, std::size_t n) { std::allocator<T> ().deallocate (data, n); }

      template <typename U> bool operator== (const HugePageAllocator<U>&) const { return (true); }
      template <typename U> bool operator!= (const HugePageAllocator<U>&) const { return (false); }
    };

    /** \brief A buffer of the size of the cloud (or of the mesh), on huge pages. */
    template <typename T>
    using LargeVector = std::vector<T, HugePageAllocator<T> >;

    /** \brief Reserve room for \a n elements in \a v, a vector whose type an interface fixes, and
      * advise huge pages for the room not yet in use: call it before filling \a v. */
    template <typename T, typename Allocator> void
    reserveOnHugePages (std::vector<T, Allocator>& v, std::size_t n)
    {
      v.reserve (n);
      adviseHugePages (v.data () + v.size (), (v.capacity () - v.size ()) * sizeof (T));
    }
  } // namespace fan_mesh
} // namespace pcl
