#!/usr/bin/env bash
# Runs the benchmarks and prints the figures quoted in the README:
#  1. bench_core: ns per target for frames of 100, as ratios to Geocentric Forward+Reverse;
#  2. seageo locate --input on 1,000,000 rows end to end (parse, locate, write),
#     next to `cat` of the same file as the I/O baseline, with peak memory.
# Usage: bench/run_benchmarks.sh [BUILD_DIR]   (default: build)
set -euo pipefail
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
cmake --build "$build" --target bench_core seageo -j2 >/dev/null
echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "== core (one thread)"
"$build/bin/bench_core"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rows=1000000
"$build/bin/bench_core" --write-observations "$work/obs.csv" $rows
echo "== seageo locate --input, $rows rows ($(du -m "$work/obs.csv" | cut -f1) MB), median of 3"
measure() {  # prints "seconds max_rss_kB"
  /usr/bin/time -f '%e %M' "$@" 2>&1 >/dev/null | tail -n 1
}
for what in cat locate; do
  results=()
  for _ in 1 2 3; do
    if [ $what = cat ]; then
      results+=("$(measure cat "$work/obs.csv")")
    else
      results+=("$(measure "$build/bin/seageo" locate --quiet --input "$work/obs.csv" --out /dev/stdout)")
    fi
  done
  median=$(printf '%s\n' "${results[@]}" | sort -n | sed -n 2p)
  seconds=${median% *}
  rss=${median#* }
  printf '%-8s %6.2f s  %8.0f rows/s  peak RSS %5.0f MB\n' $what "$seconds" \
    "$(echo "$rows / $seconds" | bc -l)" "$(echo "$rss / 1024" | bc -l)"
done
