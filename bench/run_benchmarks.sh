#!/usr/bin/env bash
# Runs the benchmarks and prints the figures quoted in the README:
#  1. bench_core: ns per target for frames of 100, as ratios to Geocentric Forward+Reverse;
#  2. seageo locate --input on 1,000,000 rows end to end (parse, locate, write),
#     next to `cat` of the same file as the I/O baseline, with peak memory;
#  3. seageo process on a simulated one-hour flight (30 Hz × 10 targets ≈ 1.08 M
#     detections, 180 k INS + 180 k pod rows): first as a user runs it by default
#     (truth, plots and all) beside the same run with --no-plots, and the plots'
#     share of it; then from CSV and from the LCM log, with and without truth, on the
#     EGM96 surface, on every core (--jobs), next to `cat` of the inputs.
# Usage: bench/run_benchmarks.sh [BUILD_DIR]   (default: build)
set -euo pipefail
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
cmake --build "$build" --target bench_core seageo -j2 >/dev/null
echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "== core (one thread)"
core=$("$build/bin/bench_core")
echo "$core"
# The end-to-end figures below are also given as a ratio to this: the core's cost of
# the same number of full results (position, uncertainty, geodesic ground range).
core_ns=$(echo "$core" | awk '/^full result: \+ geodesic/ {print $(NF-1)}')

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rows=1000000
"$build/bin/bench_core" --write-observations "$work/obs.csv" $rows
echo "== seageo locate --input, $rows rows ($(du -m "$work/obs.csv" | cut -f1) MB), median of 3"
measure() {  # prints "seconds max_rss_kB"
  /usr/bin/time -f '%e %M' "$@" 2>&1 >/dev/null | tail -n 1
}
median_of_3() {  # median_of_3 COMMAND... → "seconds max_rss_kB"
  local results=()
  for _ in 1 2 3; do results+=("$(measure "$@")"); done
  printf '%s\n' "${results[@]}" | sort -n | sed -n 2p
}
report() {  # report NAME ROWS "seconds rss"
  local seconds=${3% *} rss=${3#* }
  # /usr/bin/time has 10 ms resolution: a run that short is counted as 10 ms (rates are then lower bounds).
  [ "$seconds" = "0.00" ] && seconds=0.01
  printf '%-34s %6.2f s  %9.0f rows/s  %5.2f x core  peak RSS %5.0f MB\n' "$1" "$seconds" \
    "$(echo "$2 / $seconds" | bc -l)" "$(echo "$seconds / ($2 * $core_ns / 1000000000)" | bc -l)" \
    "$(echo "$rss / 1024" | bc -l)"
}
report "cat" $rows "$(median_of_3 cat "$work/obs.csv")"
report "locate --input" $rows \
  "$(median_of_3 "$build/bin/seageo" locate --quiet --input "$work/obs.csv" --out /dev/stdout)"

echo "== seageo process, simulated one-hour flight"
"$build/bin/seageo" simulate --scenario "$here/bench/one_hour_flight.yaml" --out "$work/hour" 2>/dev/null
f=$work/hour
detections=$(($(wc -l <"$f/detections.csv") - 1))
csv=(--ins "$f/ins.csv" --pod "$f/pod.csv" --detections "$f/detections.csv")
echo "   $detections detections, $(($(wc -l <"$f/ins.csv") - 1)) INS and $(($(wc -l <"$f/pod.csv") - 1)) pod rows"
report "cat of the three CSVs" "$detections" "$(median_of_3 cat "$f/ins.csv" "$f/pod.csv" "$f/detections.csv")"
# What a user runs: the default (plots included), beside the same run without plots.
default_run=$(median_of_3 "$build/bin/seageo" process --config "$f/config.yaml" "${csv[@]}" --truth "$f/truth.csv" --out "$work/o0" --quiet)
no_plots_run=$(median_of_3 "$build/bin/seageo" process --config "$f/config.yaml" "${csv[@]}" --truth "$f/truth.csv" --out "$work/o0n" --no-plots --quiet)
report "process CSV + truth (default)" "$detections" "$default_run"
report "process CSV + truth, --no-plots" "$detections" "$no_plots_run"
printf '   default run / --no-plots: %.2f x; the plots are %.0f %% of the default run\n' \
  "$(echo "${default_run% *} / ${no_plots_run% *}" | bc -l)" \
  "$(echo "100 * (${default_run% *} - ${no_plots_run% *}) / ${default_run% *}" | bc -l)"
report "process CSV" "$detections" \
  "$(median_of_3 "$build/bin/seageo" process --config "$f/config.yaml" "${csv[@]}" --out "$work/o1" --no-plots --quiet)"
printf 'tracking: {enabled: false}\n' >"$work/no_tracks.yaml"
report "process CSV, tracking off" "$detections" \
  "$(median_of_3 "$build/bin/seageo" process --config "$f/config.yaml" --config "$work/no_tracks.yaml" "${csv[@]}" --out "$work/o5" --no-plots --quiet)"
report "process CSV + truth" "$detections" \
  "$(median_of_3 "$build/bin/seageo" process --config "$f/config.yaml" "${csv[@]}" --truth "$f/truth.csv" --out "$work/o2" --no-plots --quiet)"
report "process CSV, EGM96 surface" "$detections" \
  "$(median_of_3 "$build/bin/seageo" process --config "$f/config.yaml" --config "$here/bench/egm96.yaml" "${csv[@]}" --out "$work/o4" --no-plots --quiet)"
report "process CSV + truth, --jobs $(nproc)" "$detections" \
  "$(median_of_3 "$build/bin/seageo" process --config "$f/config.yaml" "${csv[@]}" --truth "$f/truth.csv" --out "$work/o6" --no-plots --quiet --jobs "$(nproc)")"
report "process LCM log" "$detections" \
  "$(median_of_3 "$build/bin/seageo" process --config "$f/config.yaml" --lcm-log "$f/flight.lcmlog" --out "$work/o3" --no-plots --quiet)"
