#!/usr/bin/env bash
# Installs what pcl_fan_mesh needs on Debian 12 (as root, or with sudo), skipping what is present.
set -euo pipefail
# clang-format: the style check of scripts/run_tests.sh. xvfb: the off-screen rendering tests (xvfb-run); they skip without it. nanoflann: bench_search only;
# gnuplot-nox: bench_scale -plot. libcgal-dev: pcl_fan_mesh_compare's advancing front peer and its intersecting
# triangle pairs (built only where CMake finds CGAL; the library never uses it). python3-open3d: the tests
# that check the metrics against ../shared/tools/eval_mesh.py with /usr/bin/python3 (they skip without it).
# pcl-tools, imagemagick, xdotool: the tests that open our meshes in pcl_viewer under xvfb-run, find its
# window (xdotool), screenshot it (import) and count what shows (test_installed_tools_pcl_viewer; they skip
# without them); pcl-tools also gives pcl_viewer and pcl_ply2vtk to the users doc/cli.md points at them.
# clang, libfuzzer-14-dev: the fuzz targets of fuzz/ (libFuzzer with ASan and UBSan), built and run by
# scripts/run_fuzzers.sh (doc/fuzzing.md).
packages=(cmake g++ make clang-format libpcl-dev libgtest-dev libeigen3-dev libflann-dev libnanoflann-dev libboost-dev libvtk9-dev libx11-dev xvfb gnuplot-nox
          libcgal-dev python3-open3d pcl-tools imagemagick xdotool clang libfuzzer-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
