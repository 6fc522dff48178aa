/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "support/main_guard.h"

#include "io/mesh_io.h"

#include <csignal>
#include <cstdio>
#include <exception>
#include <new>

int
fan_mesh_tools::guardedMain (int argc, char** argv, int (*body) (int argc, char** argv))
{
  removeTemporaryOnSignal();
  try {
    return (body (argc, argv));
  }
  catch (const std::bad_alloc&) {
    std::fflush (stdout);
    std::fprintf (stderr, "error: out of memory\n");
  }
  catch (const std::exception& e) {
    std::fflush (stdout);
    std::fprintf (stderr, "error: %s\n", e.what());
  }
  return (1);
}

void
fan_mesh_tools::onStopSignals (void (*handler) (int signal))
{
  struct sigaction stop {};
  stop.sa_handler = handler;
  sigemptyset (&stop.sa_mask);
  for (const int signal : stopSignals())
    sigaction (signal, &stop, nullptr);
}
