#!/usr/bin/env bash
# Builds everything with the tests and runs them (the data tests skip without ../shared/data), then
# checks that the quick start's build step leaves a complete, installable build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_dependencies.sh
bash scripts/check_format.sh
cmake -S . -B build-test -DCMAKE_BUILD_TYPE=Release -DPCL_FAN_MESH_BUILD_TESTS=ON
cmake --build build-test -j2
ctest --test-dir build-test --output-on-failure -j2
bash scripts/run_sanitizers.sh address # the fast tests under ASan + UBSan (doc/sanitizers.md)
FUZZ_SEED=1 bash scripts/run_fuzzers.sh 10 # each fuzz target 10 s, ASan + UBSan (doc/fuzzing.md)
bash scripts/check_quick_start.sh
