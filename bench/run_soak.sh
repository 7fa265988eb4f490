#!/usr/bin/env bash
# Soak run of the live graph: ten minutes of simulated flight (or SECONDS),
# 100 targets per image, replayed as fast as the graph sustains; prints resident
# memory over time, drops and statuses. Starts a private ROS master on a local port.
# Usage: bench/run_soak.sh [BUILD_DIR] [SECONDS] [TARGETS]
set -euo pipefail
# The output goes to the terminal and, when the run succeeds, into docs/benchmarks.md.
# shellcheck source=record_section.sh
source "$(dirname "$0")/record_section.sh"
record_section soak "Soak of the live graph (bench/run_soak.sh)" "$@"
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
cmake --build "$build" --target bench_soak -j2 >/dev/null
set +u; source "$build/devel/setup.bash"; set -u
export ROS_MASTER_URI=http://localhost:11441 ROS_HOME=$build/ros_home
roscore -p 11441 >/dev/null 2>&1 &
master=$!
trap 'kill $master 2>/dev/null; wait $master 2>/dev/null || true' EXIT
sleep 3
echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
"$build/bin/bench_soak" "$here/config/scenarios/seed_helicopter.yaml" "${2:-600}" "${3:-100}" 2>&1 | grep -v ' INFO\] '
