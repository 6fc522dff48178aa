/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/console/print.h>

#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pcl {
namespace fan_mesh {
/** \brief The thread setting a class keeps for \a requested (0 = all cores): as asked,
 * or 1 with a PCL_WARN from \a class_name when the library is built without OpenMP. */
inline unsigned int
acceptThreads (unsigned int requested, const std::string& class_name)
{
#ifdef _OPENMP
  (void)class_name;
  return (requested);
#else
  if (requested != 1)
    PCL_WARN ("[pcl::%s::setNumberOfThreads] built without OpenMP: one thread.\n",
              class_name.c_str());
  return (1);
#endif
}

/** \brief OpenMP threads for a setting where 0 means all cores. */
inline int
threadCount (unsigned int setting)
{
#ifdef _OPENMP
  return (setting > 0 ? static_cast<int> (setting) : omp_get_num_procs());
#else
  (void)setting;
  return (1);
#endif
}
} // namespace fan_mesh
} // namespace pcl
