#!/usr/bin/env bash
# The figures of docs/benchmarks.md "Calibration from the flight": bench_flight_calibration
# over FLIGHTS flights of config/scenarios/calibration_orbit.yaml (each term's error, σ
# and NEES), and the flights it must refuse (a staring hover, a pod holding its target).
# Usage: bench/run_flight_calibration.sh [FLIGHTS] [BUILD_DIR]   (50, build)
set -euo pipefail
# shellcheck source=record_section.sh
source "$(dirname "$0")/record_section.sh"
record_section flight_calibration "Calibration from the flight (bench/run_flight_calibration.sh)" "$@"
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
flights=${1:-50}
build=${2:-$here/build}
cmake --build "$build" --target bench_flight_calibration -j2 >/dev/null
"$build/bin/bench_flight_calibration" "$flights"
