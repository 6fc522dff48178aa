/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * bench_fresh_memory: what the first touch of memory costs on this machine, and how
 * much fresh memory a reconstruction touches. Prints the wall time per fresh 4 KiB page
 * (one thread, and two threads side by side), per fresh 2 MiB page (madvise
 * (MADV_HUGEPAGE)), the time to allocate a PolygonMesh's pcl::Vertices storage (one
 * heap block per triangle) on a fresh heap by 1 and 2 threads, and the minor page
 * faults and time of FanMeshReconstruction with 1 and 2 threads on a generated torus
 * scan, each in a child process of its own (as bench_scale measures them), whose heap
 * is the scan generator's only.
 */

#include <pcl/surface/fan_mesh.h>
#include <pcl/Vertices.h>

#include "eval/run_timing.h"
#include "eval/scan_simulator.h"
#include "support/tool_options.h"
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

namespace {
constexpr std::size_t page = 4096, huge_page = std::size_t (2) << 20;

/** A fresh anonymous mapping with \a bytes from a 2 MiB boundary on (\a huge: advised
 * huge pages). */
struct FreshMapping {
  void* base = MAP_FAILED;
  std::size_t length = 0;
  char* data = nullptr;

  FreshMapping (std::size_t bytes, bool huge) : length (bytes + huge_page)
  {
    base = mmap (
        nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (base == MAP_FAILED)
      return;
    data = reinterpret_cast<char*> (
        (reinterpret_cast<std::uintptr_t> (base) + huge_page - 1) & ~(huge_page - 1));
    if (huge)
      (void)madvise (data, bytes, MADV_HUGEPAGE);
  }
  ~FreshMapping()
  {
    if (base != MAP_FAILED)
      munmap (base, length);
  }
  FreshMapping (const FreshMapping&) = delete;
  FreshMapping&
  operator= (const FreshMapping&) = delete;
};

/** Writes a byte of every 4 KiB page of [data, data + bytes). */
void
touch (char* data, std::size_t bytes)
{
  for (std::size_t at = 0; at < bytes; at += page)
    data[at] = 1;
}

/** Wall seconds for \a threads threads to first-touch \a bytes of fresh memory between
 * them. */
double
touchSeconds (std::size_t bytes, int threads, bool huge)
{
  const FreshMapping mapping (bytes, huge);
  char* data = mapping.data;
  if (!data)
    return (-1.0);
  const double seconds = fan_mesh_tools::secondsOf ([&] {
    if (threads == 1)
      touch (data, bytes);
    else {
      std::thread other ([&] { touch (data, bytes / 2); });
      touch (data + bytes / 2, bytes - bytes / 2);
      other.join();
    }
  });
  return (seconds);
}

/** Runs \a job in a child process (a fresh heap, no OpenMP threads of the parent's).
 * \return the seconds the job returns, or -1 if the child failed */
template <typename Job>
double
inChild (const Job& job)
{
  void* shared =
      mmap (nullptr, page, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED)
    return (-1.0);
  auto* seconds = static_cast<double*> (shared);
  *seconds = -1.0;
  std::fflush (stdout);
  const pid_t child = fork();
  if (child == 0) {
    *seconds = job();
    std::fflush (stdout);
    _exit (0);
  }
  int status = 0;
  const bool done = child > 0 && waitpid (child, &status, 0) == child &&
                    WIFEXITED (status) && WEXITSTATUS (status) == 0;
  const double result = done ? *seconds : -1.0;
  munmap (shared, page);
  return (result);
}

/** In a child process: the three-index storage of \a triangles pcl::Vertices, as a
 * PolygonMesh's output needs, allocated by \a threads threads (2: half each, side by
 * side; the second thread allocates from a malloc arena of its own). \return the wall
 * seconds, -1 on failure */
double
allocateInChild (std::size_t triangles, int threads)
{
  return (inChild ([&] {
    std::vector<pcl::Vertices> polygons (triangles);
    const auto allocate = [&] (std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        polygons[i].vertices.assign (3, static_cast<pcl::index_t> (i));
    };
    const double seconds = fan_mesh_tools::secondsOf ([&] {
      if (threads == 1)
        allocate (0, triangles);
      else {
        std::thread other ([&] { allocate (triangles / 2, triangles); });
        allocate (0, triangles / 2);
        other.join();
      }
    });
    return (seconds);
  }));
}

long
minorFaults ()
{
  rusage usage{};
  getrusage (RUSAGE_SELF, &usage);
  return (usage.ru_minflt);
}

/** In a child process: a torus scan of about \a points points, then one reconstruction
 * of it with \a threads; prints its faults and time. The child makes the cloud itself:
 * OpenMP's threads do not survive a fork, so the parent must not have started them.
 * \return false on failure */
bool
reconstructInChild (int points, unsigned threads)
{
  return (inChild ([&] {
            const auto torus =
                fan_mesh_tools::makeTorus (Eigen::Vector3d::Zero(), 1.0, 0.35);
            const pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud (
                new pcl::PointCloud<pcl::PointXYZ> (
                    fan_mesh_tools::scanToSize (*torus,
                                                fan_mesh_tools::viewsAround (*torus, 6),
                                                static_cast<std::size_t> (points))));
            pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
            fan_mesh.setInputCloud (cloud);
            fan_mesh.setNumberOfThreads (threads);
            pcl::PolygonMesh mesh;
            const long before = minorFaults();
            const double seconds =
                fan_mesh_tools::secondsOf ([&] { fan_mesh.reconstruct (mesh); });
            const long faults = minorFaults() - before;
            std::printf ("| %zu | %u | %zu | %.1f | %ld | %.1f |\n",
                         cloud->size(),
                         threads,
                         mesh.polygons.size(),
                         seconds * 1e3,
                         faults,
                         static_cast<double> (faults) * page / (1024.0 * 1024.0));
            return (seconds);
          }) >= 0.0);
}

void
printHelp (const char* name)
{
  std::printf ("usage: %s [-mb 64] [-points 50000] [-runs 3] [-h, --help]\n", name);
}
} // namespace

int
main (int argc, char** argv)
{
  int mb = 64, points = 50000, runs = 3;
  fan_mesh_tools::CommandLine line (argc, argv, printHelp);
  line.number ("-mb", mb).number ("-points", points).number ("-runs", runs);
  if (const std::optional<int> exit_code = line.read())
    return (*exit_code);
  if (mb < 4 || mb > 4096 || points < 1000 || points > 10000000 || runs < 1 ||
      runs > 100) {
    std::fprintf (
        stderr, "error: -mb must be 4 to 4096, -points 1000 to 1e7, -runs 1 to 100\n");
    return (1);
  }
  const std::size_t bytes = static_cast<std::size_t> (mb) << 20;
  std::printf ("fresh memory, %d MB first-touched, %d runs each (wall time per page of "
               "the whole):\n\n"
               "| run | 4 KiB pages, 1 thread µs/page | 4 KiB pages, 2 threads µs/page "
               "| 2 MiB pages, 1 thread µs/page |\n"
               "|---:|---:|---:|---:|\n",
               mb,
               runs);
  for (int run = 0; run < runs; ++run) {
    const double one = touchSeconds (bytes, 1, false),
                 two = touchSeconds (bytes, 2, false),
                 huge = touchSeconds (bytes, 1, true);
    if (one < 0.0 || two < 0.0 || huge < 0.0) {
      std::fprintf (stderr, "error: cannot map %d MB\n", mb);
      return (1);
    }
    std::printf ("| %d | %.2f | %.2f | %.1f |\n",
                 run + 1,
                 one / (bytes / page) * 1e6,
                 two / (bytes / page) * 1e6,
                 huge / (bytes / huge_page) * 1e6);
  }
  // A reconstruction makes about 3.2 triangles per point of a scan (bench_scale's
  // triangles per point).
  const auto triangles = static_cast<std::size_t> (3.2 * points);
  std::printf ("\npcl::Vertices storage of a PolygonMesh (one heap block of 3 indices "
               "per triangle; %zu triangles,\n"
               "about a reconstruction's of %d points), allocated on a fresh heap, "
               "each run in a child process:\n\n"
               "| run | 1 thread ms | 2 threads ms (half each) | speed-up "
               "|\n|---:|---:|---:|---:|\n",
               triangles,
               points);
  std::vector<double> speed_ups;
  for (int run = 0; run < runs; ++run) {
    const double one = allocateInChild (triangles, 1),
                 two = allocateInChild (triangles, 2);
    if (!(one > 0.0 && two > 0.0)) {
      std::fprintf (stderr, "error: the allocation's child process failed\n");
      return (1);
    }
    speed_ups.push_back (one / two);
    std::printf (
        "| %d | %.1f | %.1f | %.2fx |\n", run + 1, one * 1e3, two * 1e3, one / two);
  }
  std::printf ("\nmedian speed-up of the allocation with 2 threads: %.2fx\n",
               fan_mesh_tools::median (speed_ups));
  std::printf ("\nFanMeshReconstruction on a torus scan of about %d points, each run "
               "in a child process of its own\n"
               "(which makes the cloud, then meshes it):\n\n"
               "| points | threads | triangles | ms | minor page faults | MB "
               "first-touched (faults x 4 KiB) |\n"
               "|---:|---:|---:|---:|---:|---:|\n",
               points);
  for (int run = 0; run < runs; ++run)
    for (const unsigned threads : {1u, 2u})
      if (!reconstructInChild (points, threads)) {
        std::fprintf (stderr, "error: the reconstruction's child process failed\n");
        return (1);
      }
  return (0);
}
