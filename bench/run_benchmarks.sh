#!/usr/bin/env bash
# Runs the benchmarks behind the figures of docs/benchmarks.md:
#  1. bench_core: ns per target for frames of 100, as ratios to Geocentric Forward+Reverse;
#     bench_tracker: ns per detection of association and track update at 10 targets with
#     clutter, by position and by the detector's ids, against the same floor, and the
#     instructions it executes per detection (callgrind: the same every run);
#  2. seageo locate --input on 1,000,000 rows end to end (parse, locate, write),
#     next to `cat` of the same file as the I/O baseline, with peak memory;
#  3. seageo process on a simulated one-hour flight (30 Hz × 10 targets ≈ 1.08 M
#     detections, 180 k INS + 180 k pod rows): first as a user runs it by default
#     (truth, plots and all) beside the same run with --no-plots, and the plots'
#     share of it; then from CSV and from the LCM log, with and without truth, on the
#     EGM96 surface, on every core (--jobs), next to `cat` of the inputs. These runs
#     write the outputs the throughput goal counts (results, tracks and their exports);
#     the area searched (coverage.*), which the default also sweeps, is measured beside
#     them as its own pair.
# Usage: bench/run_benchmarks.sh [BUILD_DIR]   (default: build)
set -euo pipefail
# The output goes to the terminal and, when the run succeeds, into docs/benchmarks.md.
# shellcheck source=record_section.sh
source "$(dirname "$0")/record_section.sh"
record_section core_and_end_to_end "Core, end to end and instructions (bench/run_benchmarks.sh)" "$@"
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
cmake --build "$build" --target bench_core bench_tracker seageo -j2 >/dev/null
echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "== core (one thread)"
core=$("$build/bin/bench_core")
echo "$core"
# The end-to-end figures below are also given as a ratio to this: the core's cost of
# the same number of full results (position, uncertainty, geodesic ground range).
core_ns=$(echo "$core" | awk '/^full result: \+ geodesic/ {print $(NF-1)}')
echo "== tracker (one thread; association and track update, no output)"
"$build/bin/bench_tracker"
# The same cases' instructions (callgrind, one pass each, less the making of the images):
# the same every run, where the times move with the VM.
tracker_instructions() {  # tracker_instructions CASE → the count
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$build/bin/bench_tracker" --once "$1" 2>&1 >/dev/null |
    awk '/refs:/ {gsub(",", "", $NF); print $NF}'
}
tracker_setup=$(tracker_instructions setup)
tracker_detections=$("$build/bin/bench_tracker" --once setup | awk '{print $1}')
for case in position detector_id; do
  printf 'instructions per detection, association by %-11s %6.0f\n' "$case" \
    "$(echo "($(tracker_instructions "$case") - $tracker_setup) / $tracker_detections" | bc -l)"
done

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rows=1000000
"$build/bin/bench_core" --write-observations "$work/obs.csv" $rows
echo "== seageo locate --input, $rows rows ($(du -m "$work/obs.csv" | cut -f1) MB), median of 3"
measure() {  # prints "seconds max_rss_kB cpu_seconds" (cpu: user + system)
  /usr/bin/time -f '%e %M %U %S' "$@" 2>&1 >/dev/null | tail -n 1 | awk '{print $1, $2, $3 + $4}'
}
median_of_3() {  # median_of_3 COMMAND... → "seconds max_rss_kB cpu_seconds"
  local results=()
  for _ in 1 2 3; do results+=("$(measure "$@")"); done
  printf '%s\n' "${results[@]}" | sort -n | sed -n 2p
}
report() {  # report NAME ROWS "seconds rss [cpu]"
  local seconds rss
  read -r seconds rss _ <<<"$3"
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
printf 'coverage: {enabled: false}\n' >"$work/goal.yaml"
printf 'coverage: {enabled: true}\n' >"$work/with_coverage.yaml"
seageo=("$build/bin/seageo" process --config "$f/config.yaml" --config "$work/goal.yaml" --quiet)
printf 'tracking: {enabled: false}\n' >"$work/no_tracks.yaml"
# The ratios compare two runs: they are measured interleaved (A B A B …, five
# each), so that this VM's drift over a minute falls on both alike. The ratio is that
# of the medians of elapsed time; beside it the ratio of the best runs (noise on a
# shared VM only ever adds time) and of the median CPU time (user + system).
pair() {  # pair "NAME A" "NAME B" "WHAT B/A IS" A ARGS... -- B ARGS...
  local name_a=$1 name_b=$2 what=$3 a=() b=() ra=() rb=()
  shift 3
  while [ "$1" != "--" ]; do a+=("$1"); shift; done
  shift
  b=("$@")
  for _ in 1 2 3 4 5; do
    ra+=("$(measure "${seageo[@]}" "${a[@]}")")
    rb+=("$(measure "${seageo[@]}" "${b[@]}")")
  done
  local ma mb
  ma=$(printf '%s\n' "${ra[@]}" | sort -n | sed -n 3p)
  mb=$(printf '%s\n' "${rb[@]}" | sort -n | sed -n 3p)
  report "$name_a" "$detections" "$ma"
  report "$name_b" "$detections" "$mb"
  local best_a best_b cpu_a cpu_b
  best_a=$(printf '%s\n' "${ra[@]}" | sort -n | sed -n 1p | cut -d' ' -f1)
  best_b=$(printf '%s\n' "${rb[@]}" | sort -n | sed -n 1p | cut -d' ' -f1)
  cpu_a=$(printf '%s\n' "${ra[@]}" | cut -d' ' -f3 | sort -n | sed -n 3p)
  cpu_b=$(printf '%s\n' "${rb[@]}" | cut -d' ' -f3 | sort -n | sed -n 3p)
  printf '   %s: %.2f (best runs %.2f, CPU time %.2f)\n' "$what" "$(echo "${mb%% *} / ${ma%% *}" | bc -l)" \
    "$(echo "$best_b / $best_a" | bc -l)" "$(echo "$cpu_b / $cpu_a" | bc -l)"
}
# What a user runs: the default (plots included), beside the same run without plots.
# (the area searched on, as by default)
pair "process CSV + truth, --no-plots" "process CSV + truth (default)" "default run / --no-plots (x)" \
  --config "$work/with_coverage.yaml" "${csv[@]}" --truth "$f/truth.csv" --out "$work/o0n" --no-plots -- \
  --config "$work/with_coverage.yaml" "${csv[@]}" --truth "$f/truth.csv" --out "$work/o0"
pair "process CSV" "process CSV + truth" "time with truth / without (x; speed = its inverse)" \
  "${csv[@]}" --out "$work/o1" --no-plots -- "${csv[@]}" --truth "$f/truth.csv" --out "$work/o2" --no-plots
pair "process CSV (ellipsoid)" "process CSV, EGM96 surface" "time on EGM96 / on the ellipsoid (x)" \
  "${csv[@]}" --out "$work/o1" --no-plots -- --config "$here/bench/egm96.yaml" "${csv[@]}" --out "$work/o4" --no-plots
pair "process CSV + truth, --jobs 1" "process CSV + truth, --jobs $(nproc)" "time on $(nproc) threads / on one (x)" \
  "${csv[@]}" --truth "$f/truth.csv" --out "$work/o2" --no-plots -- "${csv[@]}" --truth "$f/truth.csv" --out "$work/o6" --no-plots --jobs "$(nproc)"
report "process CSV, tracking off" "$detections" \
  "$(median_of_3 "${seageo[@]}" --config "$work/no_tracks.yaml" "${csv[@]}" --out "$work/o5" --no-plots)"
pair "process CSV" "process LCM log" "time from the LCM log / from CSV (x)" \
  "${csv[@]}" --out "$work/o1" --no-plots -- --lcm-log "$f/flight.lcmlog" --out "$work/o3" --no-plots
pair "process CSV" "process CSV + the area searched" "time with the area searched / without (x)" \
  "${csv[@]}" --out "$work/o1" --no-plots -- --config "$work/with_coverage.yaml" "${csv[@]}" --out "$work/o7" --no-plots

# Instructions executed, counted by callgrind on a five-minute flight (90 k detections):
# the same every run, where the times above move ±10 % with the VM. They leave out
# what instructions do not show (cache misses, page faults, the bytes written), so they
# sit below the time ratios; the two together bound the cost.
echo "== instructions (callgrind), simulated five-minute flight"
sed 's/^duration_s: 3600/duration_s: 300/' "$here/bench/one_hour_flight.yaml" >"$work/five_minutes.yaml"
"$build/bin/seageo" simulate --scenario "$work/five_minutes.yaml" --out "$work/five" 2>/dev/null
f5=$work/five
csv5=(--ins "$f5/ins.csv" --pod "$f5/pod.csv" --detections "$f5/detections.csv")
instructions() {  # instructions ARGS... → the count
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$build/bin/seageo" process --config "$f5/config.yaml" \
    --config "$work/goal.yaml" --quiet --no-plots "$@" 2>&1 >/dev/null | awk '/refs:/ {gsub(",", "", $NF); print $NF}'
}
plain5=$(instructions "${csv5[@]}" --out "$work/i1")
printf 'tracking: {association: detector_id}\n' >"$work/by_id.yaml"
by_id5=$(instructions --config "$work/by_id.yaml" "${csv5[@]}" --out "$work/i4")
off5=$(instructions --config "$work/no_tracks.yaml" "${csv5[@]}" --out "$work/i5")
truth5=$(instructions "${csv5[@]}" --truth "$f5/truth.csv" --out "$work/i2")
egm5=$(instructions --config "$here/bench/egm96.yaml" "${csv5[@]}" --out "$work/i3")
coverage5=$(instructions --config "$work/with_coverage.yaml" "${csv5[@]}" --out "$work/i6")
detections5=$(($(wc -l <"$f5/detections.csv") - 1))
printf '%-34s %6.0f instructions per detection\n' "process CSV" "$(echo "$plain5 / $detections5" | bc -l)" \
  "process CSV + truth" "$(echo "$truth5 / $detections5" | bc -l)" \
  "process CSV, EGM96 surface" "$(echo "$egm5 / $detections5" | bc -l)"
printf '%-34s %6.0f instructions per detection\n' "process CSV, tracks by detector id" \
  "$(echo "$by_id5 / $detections5" | bc -l)" "process CSV, tracking off" "$(echo "$off5 / $detections5" | bc -l)"
printf '   tracks by position (the default) cost %.0f instructions per detection more than tracking off, by id %.0f\n' \
  "$(echo "($plain5 - $off5) / $detections5" | bc -l)" "$(echo "($by_id5 - $off5) / $detections5" | bc -l)"
printf '%-34s %6.0f instructions per detection\n' "process CSV + the area searched" \
  "$(echo "$coverage5 / $detections5" | bc -l)"
printf '   instructions with truth / without: %.3f; on EGM96 / on the ellipsoid: %.3f; with the area searched / without: %.3f\n' \
  "$(echo "$truth5 / $plain5" | bc -l)" "$(echo "$egm5 / $plain5" | bc -l)" "$(echo "$coverage5 / $plain5" | bc -l)"
