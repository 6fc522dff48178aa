#!/usr/bin/env bash
# Copies of points (doc/performance.md): a 500k-point torus scan against itself with 10 % of its
# points copied, a 50k sphere with 100,000 copies of one of its points, and 1,000,000 copies of
# one point alone; pcl_fan_mesh on one thread, the median of 3 interleaved runs of each.
# Run from the checkout after the quick start (build/apps/); needs /usr/bin/python3 with numpy.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/apps
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/pcl_fan_mesh_scan" torus "$work/torus.pcd" -points 500000 -views 6 > /dev/null
"$bin/pcl_fan_mesh_scan" sphere "$work/sphere.pcd" -points 50000 -views 6 > /dev/null
/usr/bin/python3 - "$work" <<'PY'
import re, sys
import numpy as np
work = sys.argv[1]
def read(name):
    raw = open(f"{work}/{name}.pcd", "rb").read()
    end = raw.index(b"DATA binary\n") + len(b"DATA binary\n")
    header = raw[:end].decode()
    n = int(re.search(r"POINTS (\d+)", header).group(1))
    return header, n, np.frombuffer(raw[end:], dtype=np.float32).reshape(n, -1)
def write(name, header, n, points):
    m = len(points)
    header = header.replace(f"WIDTH {n}", f"WIDTH {m}").replace(f"POINTS {n}", f"POINTS {m}")
    open(f"{work}/{name}.pcd", "wb").write(header.encode() + points.astype(np.float32).tobytes())
header, n, torus = read("torus")
write("torus_copies", header, n, np.vstack([torus, torus[np.random.default_rng(3).integers(0, n, n // 10)]]))
header, n, sphere = read("sphere")
write("sphere_copies", header, n, np.vstack([sphere, np.repeat(sphere[123:124], 100000, axis=0)]))
write("one_point", header, n, np.repeat(sphere[123:124], 1000000, axis=0))
PY
median_ms() { # cloud mode: median meshing time of 3 runs, ms, and the triangles
  local times=() line
  for _ in 1 2 3; do
    line=$("$bin/pcl_fan_mesh" "$work/$1.pcd" "$work/out.ply" -threads 1 -output "$2" 2>&1 | grep '^> Meshing' || true)
    times+=("$(echo "$line" | sed -E 's/.*done, ([0-9.]+) ms.*/\1/')")
  done
  printf '%s\n' "${times[@]}" | sort -g | sed -n 2p
}
printf '| cloud | output | without copies ms | with copies ms | ratio |\n|---|---|---:|---:|---:|\n'
for pair in "torus torus_copies" "sphere sphere_copies"; do
  set -- $pair
  for mode in fans manifold; do
    a=$(median_ms "$1" "$mode") b=$(median_ms "$2" "$mode")
    printf '| %s | %s | %s | %s | %.2f |\n' "$2" "$mode" "$a" "$b" "$(echo "$b / $a" | bc -l)"
  done
done
start=$(date +%s.%N)
if "$bin/pcl_fan_mesh" "$work/one_point.pcd" "$work/out.ply" -threads 1 -q 2> "$work/err.txt"; then
  echo "one point: meshed, unexpectedly"; exit 1
fi
printf '1,000,000 copies of one point: exit 1 after %.2f s (load included): %s\n' \
  "$(echo "$(date +%s.%N) - $start" | bc -l)" "$(cat "$work/err.txt")"
