#!/usr/bin/env bash
# The quick start's build step: the library, every tool and benchmark, without the tests, into
# FOLDER (default build): the tools land in FOLDER/apps/, and `cmake --install FOLDER --prefix P`
# installs the library, its headers and CMake package, and the pcl_* tools.
set -euo pipefail
cd "$(dirname "$0")/.."
folder=${1:-build}
cmake -S . -B "$folder" -DCMAKE_BUILD_TYPE=Release -DPCL_FAN_MESH_BUILD_TESTS=OFF
cmake --build "$folder" -j2
