#!/usr/bin/env bash
# The figures of docs/benchmarks.md "Cursor-on-Target delay": the seed-like flight (90 s)
# replayed at rate 1 through replay.launch with the CotSender sending to 127.0.0.1; the
# delay from a track's latest detection to the CoT event that carries it (its p50 and p99,
# the 1 s rate limit included), for tracking.reorder_s 1.0 (the default), 0.5 and 0.25 —
# the Tracker holds each detection reorder_s for detections that come out of order.
# Usage: bench/run_cot_latency.sh [BUILD_DIR]   (build)
set -euo pipefail
# shellcheck source=record_section.sh
source "$(dirname "$0")/record_section.sh"
record_section cot_latency "Cursor-on-Target delay (bench/run_cot_latency.sh)" "$@"
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed -e 's/duration_s: 120/duration_s: 90/' "$here/config/scenarios/seed_helicopter.yaml" >"$work/scenario.yaml"
"$build/bin/seageo" simulate --scenario "$work/scenario.yaml" --out "$work/sim" >/dev/null
export ROS_MASTER_URI=http://localhost:11431 ROS_HOME=$work/ros_home
for reorder in 1.0 0.5 0.25; do
  printf 'tracking: {reorder_s: %s}\n' "$reorder" >"$work/reorder.yaml"
  echo "tracking.reorder_s $reorder:"
  "$build/devel/env.sh" roslaunch -p 11431 "$here/launch/replay.launch" bag:="$work/sim/flight.bag" \
    config_files:="$work/sim/config.yaml,$work/reorder.yaml" rviz:=false delay:=4 cot:=true \
    cot_destination:=udp://127.0.0.1:46972 >"$work/roslaunch.log" 2>&1 &
  launch=$!
  sleep 2
  "$build/devel/env.sh" /usr/bin/python3 "$here/bench/cot_latency.py" 46972 98
  kill -INT "$launch"
  wait "$launch" || true
done
