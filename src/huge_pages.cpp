/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/surface/fan_mesh/huge_pages.h>

#include <cstdint>

#ifdef __linux__
#include <sys/mman.h>
#endif

void
pcl::fan_mesh::adviseHugePages (void* data, std::size_t bytes)
{
#if defined (__linux__) && defined (MADV_HUGEPAGE)
  constexpr std::uintptr_t huge_page = std::uintptr_t (1) << 21;
  if (!data || bytes < 2 * huge_page)
    return;
  const auto address = reinterpret_cast<std::uintptr_t> (data);
  const std::uintptr_t begin = (address + huge_page - 1) & ~(huge_page - 1);
  const std::uintptr_t end = (address + bytes) & ~(huge_page - 1);
  if (end > begin)
    (void) madvise (reinterpret_cast<void*> (begin), end - begin, MADV_HUGEPAGE);  // a hint: failure is harmless
#else
  (void) data;
  (void) bytes;
#endif
}
