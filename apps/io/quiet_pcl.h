/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * PCL's console silenced while its readers and writers run.
 */

#pragma once

#include <pcl/console/print.h>

namespace fan_mesh_tools {
/** \brief Silences PCL's console while a reader or writer runs: the tools report
 * failures in one line of their own, and PCL's readers print several (or warnings about
 * fields they skip). */
class QuietPcl {
public:
  QuietPcl() : level_ (pcl::console::getVerbosityLevel())
  {
    pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel (level_); }
  QuietPcl (const QuietPcl&) = delete;
  QuietPcl&
  operator= (const QuietPcl&) = delete;

private:
  pcl::console::VERBOSITY_LEVEL level_;
};
} // namespace fan_mesh_tools
