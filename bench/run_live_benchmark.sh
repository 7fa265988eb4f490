#!/usr/bin/env bash
# Latency and CPU of the live graph at 30 Hz × 100 targets (docs/benchmarks.md): starts
# a private ROS master on a local port, runs bench_live for 20 s per configuration.
# Usage: bench/run_live_benchmark.sh [BUILD_DIR] [SECONDS]
set -euo pipefail
# The output goes to the terminal and, when the run succeeds, into docs/benchmarks.md.
# shellcheck source=record_section.sh
source "$(dirname "$0")/record_section.sh"
record_section live_latency "Live latency and CPU (bench/run_live_benchmark.sh)" "$@"
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
seconds=${2:-20}
cmake --build "$build" --target bench_live -j2 >/dev/null
set +u; source "$build/devel/setup.bash"; set -u
export ROS_MASTER_URI=http://localhost:11431 ROS_HOME=$build/ros_home
roscore -p 11431 >/dev/null 2>&1 &
master=$!
trap 'kill $master 2>/dev/null; wait $master 2>/dev/null || true' EXIT
sleep 3
echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
scenario=$here/config/scenarios/seed_helicopter.yaml
# A detector typically reports 30–100 ms after the image: by then the INS and pod
# samples after the image time are in, and the latency is the processing alone.
"$build/bin/bench_live" "$scenario" "$seconds" 100 50 0
"$build/bin/bench_live" "$scenario" "$seconds" 100 50 1
# A detector with no delay: results wait for the next INS/pod sample (≤ 20 ms at 50 Hz).
"$build/bin/bench_live" "$scenario" "$seconds" 100 0 0
