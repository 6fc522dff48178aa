#!/usr/bin/env bash
# Builds the tests with sanitizers and runs them (doc/sanitizers.md):
#   address  ASan + UBSan (gcc, PCL_FAN_MESH_SANITIZE) in build-asan: the fast tests, that is the
#            test programs of the library and of its io, eval and out-of-core layers, less those
#            below. scripts/run_tests.sh (so CI) runs this one.
#   thread   TSan (clang, PCL_FAN_MESH_SANITIZE_THREAD) in build-tsan: the threaded tests, that is
#            the reconstruction's threads, the tiler, the smoothing, the manifold mesh and the
#            out-of-core tool (its own std::thread). clang, because the library's threads are
#            OpenMP's: LLVM's runtime tells TSan of its barriers (its tool Archer, loaded by
#            itself), while gcc's libgomp is not instrumented and a parallel loop after the
#            first then shows as a race. Not in CI: some 9 minutes more on 2 cores, which CI's
#            40 cannot spare beside the rest.
#   all      both.
# Only the test programs a run needs are built (the tools are configured, not built: the tiles
# tool's test runs pcl_fan_mesh_tiles, which is built for it); a build folder is reused if present. The address
# run leaves out (doc/sanitizers.md has the measured times):
#   - the tests of the installed tree (InstallIntoScratchPrefix, test_installed_tools_*, the CLI
#     cases, DownstreamFindPackage, ReadmeSnippetBuildsAndRuns, CompareTopologyAgreesWithEvalMesh):
#     they need the install and every tool, and the normal build runs them;
#   - test_cgal_*: they test CGAL's peer, and CGAL's headers are most of their build;
#   - test_mesh_metrics_eval_mesh: its time is Open3D's, in python (not instrumented);
#   - the tests over 20 s under ASan (20 to 200 s each, 17 min of the 23 the programs take one
#     after the other): the big tiled tori, the 240k-point and batch tests of the threads, the
#     Kinect frame and the quantized cloud through every search, the tiled manifold, the sharp
#     edge rule and copied points, the tiles tool at every thread count. Their steps run in the
#     smaller tests here, and the threaded ones under TSan;
#   - the tiles tool's memory budget and early SIGTERM tests (both runs; see below).
# usage: scripts/run_sanitizers.sh [address|thread|all]   (environment: JOBS, default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-all}"
jobs="${JOBS:-2}"
case "$mode" in
  address | thread | all) ;;
  *)
    echo "usage: $0 [address|thread|all]" >&2
    exit 1
    ;;
esac
suppressions="$PWD/scripts/sanitizer"
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
# -O1 with debug information, and the asserts (of PCL's headers too: NDEBUG is not defined).
build_flags=(-DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-g -O1" "-DCMAKE_C_FLAGS_DEBUG=-g -O1"
             -DPCL_FAN_MESH_BUILD_TESTS=ON "${launcher[@]}")

# The sanitizers' settings, also for the test discovery that runs each program at build time.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$suppressions/lsan.supp:print_suppressions=0"
# ignore_noninstrumented_modules: what PCL, FLANN and the OpenMP runtime do inside themselves is
# not seen (not instrumented, as Archer asks); their calls into our code and our accesses are.
export TSAN_OPTIONS="suppressions=$suppressions/tsan.supp:ignore_noninstrumented_modules=1:halt_on_error=0:second_deadlock_stack=1"

# Left out of both runs: the tests of the installed tree, and of programs not built here (ctest
# lists those as *_NOT_BUILT).
installed="_NOT_BUILT|InstallIntoScratchPrefix|InstalledTools|PclViewer|CommandLine|Downstream|ReadmeSnippet"
installed+="|CompareTopology|MetricsAgainstEvalMesh"
# Left out of both runs, as properties of the uninstrumented program: the sanitizer's shadow
# memory puts the tool over its memory budget, and its slower start lets the test's SIGTERM come
# before the tool has set its handler.
instrumented="FanMeshTilesTool\\.(.*WithinTheBudget|TerminatedRunLeavesNothing)"

# build FOLDER PROGRAM... -- CMAKE_OPTION...: configures FOLDER and builds only the programs named,
# their log in FOLDER/sanitizer_build.log (its end shown on failure).
build() {
  local folder="$1" programs=() options=()
  shift
  while [ "$#" -gt 0 ] && [ "$1" != "--" ]; do
    programs+=("$1")
    shift
  done
  [ "$#" -gt 0 ] && shift
  options=("$@")
  local log="$folder/sanitizer_build.log"
  mkdir -p "$folder"
  echo "sanitizers: building ${#programs[@]} test programs in $folder (log: $log)"
  { cmake -S . -B "$folder" "${build_flags[@]}" "${options[@]}" &&
    cmake --build "$folder" -j"$jobs" --target "${programs[@]}"; } > "$log" 2>&1 || {
    tail -30 "$log"
    echo "sanitizers: the build in $folder failed (log: $log)" >&2
    exit 1
  }
}

run_address() {
  local programs=(test_extreme_scales test_fan_mesh test_fan_mesh_bad_input test_fan_mesh_horse
                  test_fan_mesh_search test_fan_mesh_threads test_fan_mesh_tiler test_fan_mesh_tiles_tool
                  test_far_points test_huge_pages test_laplacian_smoothing test_manifold_mesh test_manifold_mesh_horse
                  test_mesh_io test_mesh_io_loading test_mesh_metrics test_mesh_topology test_near_copies test_orientation_forest
                  test_organized_fast_mesh test_range_camera test_scan_artifacts test_scan_scenes
                  test_scan_simulator test_sensor_scans test_sensor_scans_real test_sorted_axis
                  test_streamed_mesh_writer test_triangle_selection_record test_uniform_grid)
  local slow="TiledTorus\\.(WiderHalo|SameOutputFor|CoverageAs|NoDuplicate|TiledTriangleSet)"
  slow+="|FanMeshTiler\\.SmoothedCorePositions|FanMeshSearch\\.EveryExactSearch"
  slow+="|FanMeshReconstruction\\.(SameTrianglesForAnyThreadCountAndRun|AutomaticBatches|BatchesChangeOnly"
  slow+="|TriangleListHolds|SharpEdgeRuleRuns|CopiesOfPoints)|ManifoldMesh\\.TiledMeshIsManifold"
  slow+="|FanMeshTilesTool\\.SameFileForAnyThreadCount"
  build build-asan "${programs[@]}" -- -DPCL_FAN_MESH_SANITIZE=ON
  ctest --test-dir build-asan --output-on-failure -j"$jobs" -E "$installed|$slow|$instrumented"
}

run_thread() {
  local package
  for package in clang libomp-dev; do
    dpkg-query -W -f='${Status}' "$package" 2> /dev/null | grep -q "install ok installed" || {
      echo "run_sanitizers.sh thread needs Debian's clang and libomp-dev (apt-get install clang libomp-dev)" >&2
      exit 1
    }
  done
  local programs=(test_fan_mesh_threads test_fan_mesh_tiler test_laplacian_smoothing test_manifold_mesh
                  test_fan_mesh_tiles_tool test_near_copies)
  build build-tsan "${programs[@]}" -- -DPCL_FAN_MESH_SANITIZE_THREAD=ON \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
  ctest --test-dir build-tsan --output-on-failure -j"$jobs" -E "$installed|$instrumented"
}

case "$mode" in
  address) run_address ;;
  thread) run_thread ;;
  all)
    run_address
    run_thread
    ;;
esac
