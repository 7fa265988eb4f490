#!/usr/bin/env bash
# The package as an integrator builds it (docs/architecture.md, "Building on Debian 12"): a
# copy of the source in a fresh workspace, catkin_make, catkin_make install; then the
# source, build and devel spaces are removed and everything runs from the install space
# alone: rosrun seageo (locate on the worked example; simulate; process with its plots,
# whose scripts must come from the install space; view, whose seageo_view must be there), roslaunch replay.launch on the
# simulated bag, and rostopic echo of a result (the Python messages are installed).
# Usage: build_in_workspace.sh SOURCE_DIR
set -euo pipefail
export PATH=/usr/bin:/bin:$PATH
src=$1
ws=$(mktemp -d)
cleanup() {
  [ -n "${launch_pid:-}" ] && kill "$launch_pid" 2>/dev/null && wait "$launch_pid" 2>/dev/null
  [ -n "${core_pid:-}" ] && kill "$core_pid" 2>/dev/null && wait "$core_pid" 2>/dev/null
  rm -rf "$ws"
}
trap cleanup EXIT
fail() { echo "catkin workspace: $*"; for f in "$ws"/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -n 30 "$f"; }; done; exit 1; }

mkdir -p "$ws/src/sea_target_geolocation"
(cd "$src" && tar --exclude=./build --exclude=./out --exclude=./.git -cf - .) | tar -xf - -C "$ws/src/sea_target_geolocation"
# Unoptimised (-O0 compiles in half the time): this checks the workflow and the install
# space, not the speed; everything below runs on short flights.
(cd "$ws" && catkin_make -j2 -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O0 -DCATKIN_ENABLE_TESTING=OFF \
   >"$ws/build.log" 2>&1) ||
  fail "catkin_make failed"
(cd "$ws" && catkin_make install -j2 >"$ws/install.log" 2>&1) || fail "catkin_make install failed"
rm -rf "$ws/src" "$ws/build" "$ws/devel"

# Everything below sees the install space only.
set +u
# shellcheck disable=SC1091
source "$ws/install/setup.bash"
set -u
export ROS_HOME=$ws/ros_home ROS_MASTER_URI=http://127.0.0.1:$((20000 + RANDOM % 20000))
share=$(rospack find sea_target_geolocation) || fail "rospack does not find the package"
[[ "$share" == "$ws/install/"* ]] || fail "the package resolves to $share, not the install space"
for f in config/default.yaml data/demo_observations.csv lcm/ins_t.lcm lcm/pod_t.lcm lcm/detections_t.lcm \
         launch/replay.launch rviz/seageo.rviz nodelet_plugins.xml; do
  [ -f "$share/$f" ] || fail "$f is not installed"
done

rosrun sea_target_geolocation seageo locate --config "$share/config/ellipsoid.yaml" \
  --input "$share/data/demo_observations.csv" --quiet |
  grep -q '^worked_example,240.000,336.000,OK,38.925867637,121.682998956,' || fail "locate from the install space"
sed -e 's/duration_s: 120/duration_s: 12/' "$share/config/scenarios/seed_helicopter.yaml" >"$ws/scenario.yaml"
rosrun sea_target_geolocation seageo simulate --scenario "$ws/scenario.yaml" --out "$ws/sim" >"$ws/simulate.log" 2>&1 ||
  fail "simulate"
rosrun sea_target_geolocation seageo process --config "$ws/sim/config.yaml" --bag "$ws/sim/flight.bag" \
  --truth "$ws/sim/truth.csv" --out "$ws/process" --quiet >"$ws/process.log" 2>&1 || fail "process"
rosrun sea_target_geolocation seageo view --help 2>&1 | grep -q -- '--images' || fail "seageo view (seageo_view beside seageo) from the install space"
for f in results.csv report.md tracks.csv map.png error_histogram.png error_vs_range.png; do
  [ -s "$ws/process/$f" ] || fail "process from the install space did not write $f"
done

roscore -p "${ROS_MASTER_URI##*:}" >"$ws/roscore.log" 2>&1 &
core_pid=$!
for _ in $(seq 1 100); do rosnode list >/dev/null 2>&1 && break; sleep 0.2; done
roslaunch sea_target_geolocation replay.launch bag:="$ws/sim/flight.bag" config_files:="$ws/sim/config.yaml" \
  rviz:=false delay:=3 >"$ws/launch.log" 2>&1 &
launch_pid=$!
echo=$(timeout 60 rostopic echo -n 1 /seageo/geolocations 2>&1) || fail "no result on /seageo/geolocations: $echo"
echo "$echo" | grep -q 'status: ' || fail "rostopic echo printed no result: $echo"
# (rosnode's calls to the master can time out on a loaded machine: asked a few times)
nodes=""
for _ in $(seq 1 20); do nodes=$(rosnode list 2>/dev/null) && break; sleep 1; done
echo "$nodes" | grep -q '^/seageo/geolocator$' || fail "no geolocator node in: $nodes"
echo "catkin workspace: built, installed; from the install space alone seageo located, simulated,"
echo "processed with plots, and replay.launch published results rostopic could print"
