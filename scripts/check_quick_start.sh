#!/usr/bin/env bash
# Checks that the quick start leaves a complete build: its build step (scripts/build_tools.sh) on a
# clean folder builds every tool README.md names, at the path it gives (build/apps/NAME, here in
# the clean folder); `cmake --install` of that folder installs every pcl_* tool; and each installed
# tool, and each benchmark, answers -h. Run by scripts/run_tests.sh after the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
folder=build-quick-start
prefix="$folder/installed"
rm -rf "$folder"
bash scripts/build_tools.sh "$folder" > "$folder.log" 2>&1 || {
  tail -20 "$folder.log"
  echo "quick start: the build step failed (log: $folder.log)" >&2
  exit 1
}
fail() {
  echo "quick start: $*" >&2
  exit 1
}
# The tools the README names: the pcl_fan_mesh* programs and the bench_* benchmarks.
mapfile -t tools < <(grep -o -E '\b(pcl_fan_mesh(_[a-z]+)*|bench_[a-z_]+)\b' README.md | sort -u)
[ "${#tools[@]}" -ge 8 ] || fail "found only ${#tools[@]} tool names in README.md"
for tool in "${tools[@]}"; do
  [ -x "$folder/apps/$tool" ] || fail "README.md names $tool, but build/apps/$tool was not built"
done
cmake --install "$folder" --prefix "$prefix" > "$folder.log" 2>&1 || {
  tail -5 "$folder.log"
  fail "cmake --install $folder --prefix $prefix failed"
}
for tool in "${tools[@]}"; do
  case "$tool" in
    pcl_*) program="$prefix/bin/$tool"; [ -x "$program" ] || fail "$tool was not installed" ;;
    *) program="$folder/apps/$tool" ;;
  esac
  "$program" -h > /dev/null 2>&1 || fail "$program -h failed"
done
[ -f "$prefix/lib/cmake/pcl_fan_mesh/pcl_fan_meshConfig.cmake" ] ||
  [ -n "$(find "$prefix" -name pcl_fan_meshConfig.cmake)" ] || fail "the CMake package was not installed"
echo "quick start: ${#tools[@]} tools built at build/apps/, installed and answering -h: ${tools[*]}"
rm -rf "$folder" "$folder.log"
