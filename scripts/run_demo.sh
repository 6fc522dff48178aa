#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build, make a scan-like cloud
# of a torus (6 views, ~200k points, no download) and mesh it into a PLY and a VTK, with the camera
# that frames it in pcl_viewer (which opens .pcd and .vtk files, and aims only at a .pcd itself).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_dependencies.sh
bash scripts/build_tools.sh build
mkdir -p build/demo
build/apps/pcl_fan_mesh_scan torus build/demo/torus_scan.pcd -points 200000 -views 6
build/apps/pcl_fan_mesh build/demo/torus_scan.pcd build/demo/torus_mesh.ply
build/apps/pcl_fan_mesh build/demo/torus_scan.pcd build/demo/torus_mesh.vtk -q -viewer_cam build/demo/torus_mesh.cam
echo "view it with: pcl_viewer build/demo/torus_mesh.vtk -cam build/demo/torus_mesh.cam (apt-get install pcl-tools)"
