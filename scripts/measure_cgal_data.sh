#!/usr/bin/env bash
# Runs the parameter sweep (scripts/sweep_parameters.sh) on meshes shipped by Debian's libcgal-demo,
# each mesh's vertices meshed and measured against the mesh itself: the second data set behind the
# README's defaults. Needs libcgal-demo and python3-open3d (apt-get install libcgal-demo python3-open3d).
set -euo pipefail
cd "$(dirname "$0")/.."
archive=/usr/share/doc/libcgal-dev/data.tar.gz
[ -f "$archive" ] || { echo "missing $archive: apt-get install libcgal-demo" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
tar xzf "$archive" -C "$work" data/meshes/fandisk_large.off data/meshes/armadillo.off data/meshes/bull.off
for name in fandisk_large armadillo bull; do
  /usr/bin/python3 -c "import open3d as o3d, sys; m = o3d.io.read_triangle_mesh(sys.argv[1]); o3d.io.write_triangle_mesh(sys.argv[2], m)" \
    "$work/data/meshes/$name.off" "$work/$name.ply"
  echo
  echo "### $name ($(grep -a -m1 'element vertex' "$work/$name.ply" | cut -d' ' -f3) points)"
  echo
  bash scripts/sweep_parameters.sh "$work/$name.ply" "$work/$name.ply"
done
