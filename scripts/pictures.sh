#!/usr/bin/env bash
# Makes the pictures of README.md and docs/results.md with `delmesh render`
# (the report page in headless Chromium) from the meshes in ../shared/meshes:
#   docs/pictures/readme.png         a real mesh before and after: NLD edges red, added vertices
#   docs/pictures/knot_swaps.png     paper Figure 1: the coarse knot's NLD edges, swapped away
#   docs/pictures/voronoi.png        paper Figure 5: Voronoi cells of a Delaunay mesh
#   docs/pictures/feature_none.png   paper Figures 8-9: the coarse knot without a feature threshold...
#   docs/pictures/feature_0.9.png    ...and with --feature-threshold 0.9
#   scripts/pictures.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
delmesh=${1:-build}/app/delmesh
meshes=../shared/meshes
out=docs/pictures
[ -d "$meshes" ] || { echo "pictures: no $meshes"; exit 1; }
mkdir -p "$out"
render() { "$delmesh" render "$@" --force -q; }
render "$meshes/decimated-knight.off" -o "$out/readme.png" --size 1000x460 --view 200,15 --layers nld,added
render "$meshes/coarse/knot_coarse.off" -o "$out/knot_swaps.png" --size 1000x460 --view 0,30 --layers nld,wireframe
render "$meshes/coarse/knot_coarse.off" -o "$out/voronoi.png" --size 700x460 --sides output --view 0,30 --layers voronoi
render "$meshes/coarse/knot_coarse.off" -o "$out/feature_none.png" --size 700x460 --sides output --view 0,30 --layers added,wireframe
render "$meshes/coarse/knot_coarse.off" -o "$out/feature_0.9.png" --size 700x460 --sides output --view 0,30 --layers added,wireframe --feature-threshold 0.9
ls -l "$out"
