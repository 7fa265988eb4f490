#!/usr/bin/env bash
# The package must also build inside a catkin workspace (SPEC §9): link it into a
# fresh workspace, catkin_make it, and run the seageo it built on the worked example.
# Usage: build_in_workspace.sh SOURCE_DIR
set -euo pipefail
export PATH=/usr/bin:/bin:$PATH
src=$1
ws=$(mktemp -d)
trap 'rm -rf "$ws"' EXIT
mkdir -p "$ws/src"
ln -s "$src" "$ws/src/sea_target_geolocation"
(cd "$ws" && catkin_make -j2 -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=OFF >"$ws/log" 2>&1) || {
  tail -n 40 "$ws/log"; exit 1; }
seageo=$(find "$ws/devel" -name seageo -type f | head -n 1)
[ -x "$seageo" ] || { echo "catkin_make did not produce seageo"; exit 1; }
"$seageo" locate --config "$src/config/ellipsoid.yaml" --input "$src/data/demo_observations.csv" --quiet | grep -q '^worked_example,240.000,336.000,OK,38.925867637,121.682998956,'
echo "catkin workspace build: ok ($seageo)"
