#!/usr/bin/env bash
# Meshes a cloud (default: the horse) with pcl_fan_mesh under each parameter variant and measures the
# written PLY with the reference evaluator: the figures behind the README's table of defaults.
# usage: scripts/sweep_parameters.sh [cloud.ply [ground_truth.ply]]   (needs python3-open3d)
set -euo pipefail
cd "$(dirname "$0")/.."
cloud=${1:-../shared/data/horse.ply}
truth=${2:-$cloud}
tool=build/apps/pcl_fan_mesh
[ -x "$tool" ] || { echo "build first: cmake -S . -B build && cmake --build build -j2" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
variants=(
  "default|"
  "K=6|-k 6"
  "K=10|-k 10"
  "K=12|-k 12"
  "insertion_limit=48|-insertion_limit 48"
  "insertion_limit=100|-insertion_limit 100"
  "max_elevation=60|-max_elevation 60"
  "max_elevation=80|-max_elevation 80"
  "center_rule=edge-count|-center_rule edge-count"
  "umbrella_closure=1.0|-umbrella_closure 1.0"
  "umbrella_closure=1.5|-umbrella_closure 1.5"
  "insertion_rule=regular-split|-insertion_rule regular-split"
  "no_sharp_edge|-no_sharp_edge"
  "skip_overlaps|-skip_overlaps"
)
printf '| variant | centres %% | fans searched far | cov@0.1h %% | cov@0.25h %% | regular %% | tri/point | duplicates | accuracy mean h | accuracy p99 h |\n'
printf '|---|---|---|---|---|---|---|---|---|---|\n'
for v in "${variants[@]}"; do
  name=${v%%|*}; opts=${v#*|}
  # shellcheck disable=SC2086
  stats=$("$tool" "$cloud" "$out/m.ply" $opts 2>/dev/null)
  centers=$(sed -n 's/^centers .*(\(.*\) %)$/\1/p' <<<"$stats")
  far=$(sed -n 's/^fans searched far *//p' <<<"$stats")
  /usr/bin/python3 ../shared/tools/eval_mesh.py "$truth" "$out/m.ply" --json 2>/dev/null |
    /usr/bin/python3 -c "import json,sys; d=json.load(sys.stdin); print('| $name | %.1f | $far | %.2f | %.2f | %.1f | %.2f | %d | %.3f | %.2f |' % ($centers, d['coverage_0.1h_pct'], d['coverage_0.25h_pct'], d['regular_pct'], d['tri_per_point'], d['duplicate_triangles'], d['accuracy_mean_h'], d['accuracy_p99_h']))"
done
