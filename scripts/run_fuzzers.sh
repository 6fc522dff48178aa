#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang, ASan and UBSan in build-fuzz (only them and
# what they link) and runs each over a copy of its seed corpus fuzz/corpus/<target>/ for the
# given seconds (default 10: about a minute for the six, as CI runs it). Fails on any crash,
# leak, timeout, out-of-memory or sanitizer report; the input that caused it is kept in
# build-fuzz/artifacts/<target>/. The committed corpus is never written. doc/fuzzing.md.
# FUZZ_BUILD_JOBS sets the build's parallel jobs (default 2). FUZZ_SEED fixes libFuzzer's seed
# (default 0: a new one each run): CI fixes it, so that a run tries the inputs of the runs before
# it in the same order, and one at least as long that passed vouches for it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: $0 [seconds_per_target]" >&2
  exit 2
fi
build=build-fuzz
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPCL_FAN_MESH_BUILD_FUZZERS=ON \
  -DPCL_FAN_MESH_BUILD_TESTS=OFF -DPCL_FAN_MESH_BUILD_APPS=OFF "${launcher[@]}" > /dev/null
cmake --build "$build" --target fuzzers -j "${FUZZ_BUILD_JOBS:-2}"

# A UBSan report stops the run as ASan's do; a leak is a failure (libFuzzer's leak check).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"
targets=(fuzz_load_pcd fuzz_load_ply fuzz_load_obj fuzz_load_xyz fuzz_check_cloud_file
         fuzz_fan_mesh_reconstruction)
failed=()
for target in "${targets[@]}"; do
  work="$build/fuzz-run/$target"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/tmp" "$build/artifacts/$target"
  cp fuzz/corpus/"$target"/* "$work/corpus/"
  status=0
  TMPDIR="$PWD/$work/tmp" "$build/fuzz/$target" "$work/corpus" \
    -max_total_time="$seconds" -seed="${FUZZ_SEED:-0}" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$target/" > "$work/log" 2>&1 || status=$?
  # Belt and braces: a sanitizer report that did not stop the run fails it too.
  if [ "$status" -ne 0 ] || grep -qE "runtime error:|ERROR: (Address|Leak|Undefined)Sanitizer" "$work/log"; then
    failed+=("$target")
    echo "== $target FAILED (exit $status), log $work/log:"
    tail -n 40 "$work/log"
  else
    summary=$(grep -E "^#[0-9]+[[:space:]]+DONE" "$work/log" | tail -n 1 || true)
    echo "== $target: ${summary:-done} ($(ls "$work/corpus" | wc -l) corpus files)"
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzzers failed: ${failed[*]} (inputs in $build/artifacts/)" >&2
  exit 1
fi
echo "fuzzers: ${#targets[@]} targets, ${seconds} s each, no finding"
