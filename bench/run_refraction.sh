#!/usr/bin/env bash
# The long-range figures of docs/accuracy.md ("Long ranges"): bench_refraction — the
# refracted line of sight against an independent ray trace, the straight ray's error,
# and a Monte Carlo by 1-km bin from a 30 m mast with the air's k drawn from its σ,
# with k = 0.13, k = 0 and a laser range.
# Usage: bench/run_refraction.sh [DRAWS_PER_BIN] [BUILD_DIR]   (4000, build)
set -euo pipefail
# shellcheck source=record_section.sh
source "$(dirname "$0")/record_section.sh"
record_section refraction "Long ranges: refraction and laser range (bench/run_refraction.sh)" "$@"
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
draws=${1:-4000}
build=${2:-$here/build}
cmake --build "$build" --target bench_refraction -j2 >/dev/null
"$build/bin/bench_refraction" "$draws"
