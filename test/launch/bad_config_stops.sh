#!/usr/bin/env bash
# A configuration file that is missing must stop the launch (every job is required),
# not leave a FATAL line and a graph running without its Geolocator: for nodelets and
# for plain nodes.
# Usage: bad_config_stops.sh SOURCE_DIR (in the devel environment)
set -uo pipefail
src=$1
work=$(mktemp -d)
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_HOME=$work/ros_home
roscore -p "$port" >"$work/roscore.log" 2>&1 &
core=$!
trap 'kill $core 2>/dev/null; wait $core 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 1 100); do rosnode list >/dev/null 2>&1 && break; sleep 0.2; done
status=0
for standalone in false true; do
  timeout 60 roslaunch "$src/launch/geolocation.launch" config_files:=/nonexistent/pod.yaml \
    standalone:=$standalone >"$work/launch.log" 2>&1
  rc=$?
  if [ "$rc" -eq 124 ]; then
    echo "standalone:=$standalone: the launch kept running with a missing configuration file"; status=1
  elif ! grep -q "REQUIRED process .* has died" "$work/launch.log" || ! grep -q "/nonexistent/pod.yaml" "$work/launch.log"; then
    echo "standalone:=$standalone: the launch ended without naming the file and the required job"; tail -n 20 "$work/launch.log"; status=1
  else
    echo "standalone:=$standalone: the launch stopped, naming /nonexistent/pod.yaml"
  fi
done
exit $status
