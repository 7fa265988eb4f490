#!/usr/bin/env bash
# The tracking figures of docs/accuracy.md: the drifting search (config/scenarios/
# drifting_search.yaml) flown RUNS times, each with its own draw of the errors that
# stay the same for a whole pass — INS heading/pitch/roll biases (1σ 0.05°, 0.03°,
# 0.03°), installation misalignment (0.02° per axis) and the sea's height against the
# geoid (0.5 m) — as the configuration's sigmas describe them; the tracks pooled
# against truth (bench/tracking_accuracy.py). Then the same runs with the INS errors
# declared white (tracking.correlated_ins: false), to show what that does to coverage.
# Then association by position: the same flight with a detector whose ids are the
# targets' or new in every image, 0, 0.5 or 2 false alarms per image and 10 % of
# detections missed, ASSOCIATION_RUNS flights each, scored against the truth of each
# detection (bench/association_score.py); the calibration flight before calibration
# (a scanning pod, the installation's σ tens of metres on the sea), a fifth as many
# flights; flights of a sea rougher than configured (20 and 50 false alarms per image
# where 0.5 are configured, half as many flights); and flights of pure clutter (no target
# detected, 2 false alarms per image).
# Usage: bench/run_tracking.sh [RUNS] [BUILD_DIR] [ASSOCIATION_RUNS]   (20, build, 50)
set -euo pipefail
# The output goes to the terminal and, when the run succeeds, into docs/benchmarks.md.
# shellcheck source=record_section.sh
source "$(dirname "$0")/record_section.sh"
record_section tracking "Tracking accuracy and association (bench/run_tracking.sh)" "$@"
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-20}
build=${2:-$here/build}
association_runs=${3:-50}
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

# One row of the association table: FLIGHTS flights of SCENARIO (seeds 2001 …, no
# detection dropped by the scenario itself) with the detector IDS and CLUTTER false alarms
# per image (CLUTTER@CONFIGURED: tracking.clutter_per_image set to CONFIGURED, not to
# CLUTTER), p_detect 0.9, each sed expression after them applied to the scenario too.
association_row() {  # association_row LABEL SCENARIO IDS CLUTTER[@CONFIGURED] FLIGHTS [-e SED]...
  local label=$1 scenario=$2 ids=$3 clutter=${4%@*} configured=${4#*@} flights=$5 pairs=() run n f
  shift 5
  printf 'tracking: {clutter_per_image: %s}\n' "$configured" >"$work/clutter.yaml"
  for run in $(seq 1 "$flights"); do
    n=a_$run
    sed -e "s/^seed: [0-9]*/seed: $((2000 + run))/" -e "s/detection: 0.05}/detection: 0.0}/" "$@" "$scenario" >"$work/$n.yaml"
    printf 'detector: {ids: %s, clutter_per_image: %s, p_detect: 0.9}\n' "$ids" "$clutter" >>"$work/$n.yaml"
    "$build/bin/seageo" simulate --scenario "$work/$n.yaml" --out "$work/$n.f" 2>/dev/null
    f=$work/$n.f
    "$build/bin/seageo" process --config "$f/config.yaml" --config "$work/clutter.yaml" --ins "$f/ins.csv" \
      --pod "$f/pod.csv" --detections "$f/detections.csv" --truth "$f/truth.csv" \
      --truth-detections "$f/truth_detections.csv" --out "$work/$n.p" --no-plots --quiet
    pairs+=("$f:$work/$n.p")
  done
  /usr/bin/python3 "$here/bench/association_score.py" "$label" "${pairs[@]}"
  rm -rf "$work"/a_*
}
echo "== association by position: drifting_search, 10 % of detections missed, $association_runs flights per row"
echo "(GOSPA c = 50 m, p = 2, alpha = 2 per row time, then averaged; parts in m^2; switches per target per 5 min)"
header="| detector ids, false alarms per image | flights | GOSPA mean m | localisation / missed / false m² | id switches per target | confirmed clutter tracks | false-track s | targets never tracked | time to a track, max s | track p95 ≥ 10 s m | images with a detection plausible for two tracks % | detections a soft assignment would weigh ≥ 1 % elsewhere % |"
echo "$header"
echo "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"
for ids in persistent per_image; do
  for clutter in 0 0.5 2; do
    association_row "$ids, $clutter" "$here/config/scenarios/drifting_search.yaml" "$ids" "$clutter" "$association_runs"
  done
done
# A sea rougher than configured: clutter_per_image left at 0.5 (docs/tracking.md, "Clutter seen").
for clutter in 20 50; do
  association_row "per_image, $clutter (configured 0.5)" "$here/config/scenarios/drifting_search.yaml" per_image \
    "$clutter@0.5" "$(((association_runs + 1) / 2))"
done
# Before calibration: calibration_orbit's pod scanning ±15° across targets that cross,
# its installation right but its σ 0.3° (tens of metres on the sea, correlated), its
# latencies unknown. The truth set is the targets in view: a confirmed track coasting on
# a target the scan has left counts as false there.
calibration_runs=$(((association_runs + 4) / 5))
echo "== association by position before calibration: calibration_orbit with its installation right, $calibration_runs flights"
echo "$header"
echo "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"
association_row "per_image, 0.5" "$here/config/scenarios/calibration_orbit.yaml" per_image 0.5 "$calibration_runs" \
  -e 's/^install_misalignment_deg: .*/install_misalignment_deg: [0, 0, 0]/'
echo "== pure clutter: no target detected, 2 false alarms per image, 5 flights of 10,000 images"
printf 'tracking: {clutter_per_image: 2}\n' >"$work/clutter.yaml"
confirmed=0 tentative=0
for run in 1 2 3 4 5; do
  sed -e "s/^seed: 14/seed: $((3000 + run))/" -e "s/^duration_s: 300/duration_s: 333.4/" \
    "$here/config/scenarios/drifting_search.yaml" >"$work/c$run.yaml"
  printf 'detector: {ids: per_image, clutter_per_image: 2, p_detect: 0}\n' >>"$work/c$run.yaml"
  "$build/bin/seageo" simulate --scenario "$work/c$run.yaml" --out "$work/c$run" 2>/dev/null
  f=$work/c$run
  "$build/bin/seageo" process --config "$f/config.yaml" --config "$work/clutter.yaml" --ins "$f/ins.csv" \
    --pod "$f/pod.csv" --detections "$f/detections.csv" --out "$work/c$run.p" --no-plots --quiet
  read -r c t < <(/usr/bin/python3 -c "
import json; t = json.load(open('$work/c$run.p/report.json'))['tracks']
print(len(t['latest']), t.get('unconfirmed_tracks', 0))")
  confirmed=$((confirmed + c)) tentative=$((tentative + t))
  rm -rf "$work/c$run" "$work/c$run.p"
done
echo "   confirmed tracks: $confirmed; tentative tracks never confirmed: $tentative"
