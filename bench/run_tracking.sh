#!/usr/bin/env bash
# The tracking figures of docs/accuracy.md: the drifting search (config/scenarios/
# drifting_search.yaml) flown RUNS times, each with its own draw of the errors that
# stay the same for a whole pass — INS heading/pitch/roll biases (1σ 0.05°, 0.03°,
# 0.03°), installation misalignment (0.02° per axis) and the sea's height against the
# geoid (0.5 m) — as the configuration's sigmas describe them; the tracks pooled
# against truth (bench/tracking_accuracy.py). Then the same runs with the INS errors
# declared white (tracking.correlated_ins: false), to show what that does to coverage.
# Usage: bench/run_tracking.sh [RUNS] [BUILD_DIR]   (default 20 runs, build)
set -euo pipefail
# The output goes to the terminal and, when the run succeeds, into docs/benchmarks.md.
# shellcheck source=record_section.sh
source "$(dirname "$0")/record_section.sh"
record_section tracking "Tracking accuracy (bench/run_tracking.sh)" "$@"
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-20}
build=${2:-$here/build}
cmake --build "$build" --target seageo -j2 >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf 'surface: {offset_m: 0.0}\n' >"$work/sea.yaml"
printf 'tracking: {correlated_ins: false}\n' >"$work/white.yaml"
honest=() white=()
for run in $(seq 1 "$runs"); do
  # One draw per run (Python's Mersenne Twister, seeded by the run number).
  read -r h p r i1 i2 i3 sea < <(/usr/bin/python3 -c "
import random; g = random.Random($run)
print(*[round(g.gauss(0, s), 5) for s in (0.05, 0.03, 0.03, 0.02, 0.02, 0.02, 0.5)])")
  sed -e "s/^seed: 14/seed: $((1000 + run))/" \
      -e "s/heading: {white_deg: 0.01, bias_deg: 0.05}/heading: {white_deg: 0.01, bias_deg: $h}/" \
      -e "s/pitch: {white_deg: 0.01, bias_deg: -0.03}/pitch: {white_deg: 0.01, bias_deg: $p}/" \
      -e "s/roll: {white_deg: 0.01, bias_deg: 0.03}/roll: {white_deg: 0.01, bias_deg: $r}/" \
      -e "s/^install_misalignment_deg: \[0, 0, 0\]/install_misalignment_deg: [$i1, $i2, $i3]/" \
      -e "s/surface: {model: egm96, offset_m: 0.0}/surface: {model: egm96, offset_m: $sea}/" \
      "$here/config/scenarios/drifting_search.yaml" >"$work/s$run.yaml"
  "$build/bin/seageo" simulate --scenario "$work/s$run.yaml" --out "$work/f$run" 2>/dev/null
  f=$work/f$run
  csv=(--ins "$f/ins.csv" --pod "$f/pod.csv" --detections "$f/detections.csv" --truth "$f/truth.csv")
  # The processing knows the nominal sea (offset 0), not this run's.
  "$build/bin/seageo" process --config "$f/config.yaml" --config "$work/sea.yaml" "${csv[@]}" \
    --out "$work/h$run" --no-plots --quiet
  "$build/bin/seageo" process --config "$f/config.yaml" --config "$work/sea.yaml" --config "$work/white.yaml" \
    "${csv[@]}" --out "$work/w$run" --no-plots --quiet
  honest+=("$work/h$run") white+=("$work/w$run")
done
echo "== $runs drifting searches, correlated errors in the track covariance (the default)"
/usr/bin/python3 "$here/bench/tracking_accuracy.py" "${honest[@]}"
echo "== the same, INS errors declared white (tracking.correlated_ins: false)"
/usr/bin/python3 "$here/bench/tracking_accuracy.py" "${white[@]}"
