#!/usr/bin/env bash
# Simulates a short flight (with latencies and dropouts), processes its bag with
# seageo, then replays the bag through the ROS graph under rostest and compares.
# Usage: replay.sh SEAGEO SOURCE_DIR WORK_DIR VARIANT (nodelet | node | filter | outages |
#        outages_filter | loop | restart_frame_chain | kill_geolocator | kill_manager |
#        per_image | rough_sea | ranged | cot): per_image is a detector whose ids mean nothing
#        from image to image, with false alarms and missed detections (association by
#        position), rough_sea the same with 20 false alarms an image where 0.5 are
#        configured (the Tracker assumes the clutter it sees, as process does); ranged
#        a pod whose rangefinder ranges every target (TargetDetection.range_m); the
#        outage variants replay a bag with INS and pod outages and a detector ahead of and
#        behind the streams (make_outages.py); cot adds the CotSender, sending to
#        127.0.0.1 only, its events compared with seageo convert --cot's, and the
#        Geolocator's area searched with process's coverage.geojson; loop plays
#        the bag twice (rosbag play --loop: ROS time goes back); the others kill a job a third of the way through
#        (it respawns) and compare what was published.
set -euo pipefail
seageo=$1 src=$2 work=$3 variant=$4
rm -rf "$work" && mkdir -p "$work"
sed -e 's/duration_s: 120/duration_s: 20/' \
    -e 's/latency_s: {ins: 0.0, pod: 0.0}/latency_s: {ins: 0.012, pod: -0.008}/' \
    -e 's/dropouts: {ins: 0.0, pod: 0.0, detection: 0.0}/dropouts: {ins: 0.02, pod: 0.02, detection: 0.0}/' \
    "$src/config/scenarios/seed_helicopter.yaml" >"$work/scenario.yaml"
if [ "$variant" = per_image ]; then
  printf 'detector: {ids: per_image, clutter_per_image: 0.5, p_detect: 0.9}\n' >>"$work/scenario.yaml"
fi
if [ "$variant" = rough_sea ]; then  # 20 false alarms an image, the configuration's 0.5 left as it is
  printf 'detector: {ids: per_image, clutter_per_image: 20, p_detect: 0.9}\n' >>"$work/scenario.yaml"
fi
if [ "$variant" = ranged ]; then
  printf 'rangefinder: {sigma_m: 1.0, targets: all}\n' >>"$work/scenario.yaml"
fi
"$seageo" simulate --scenario "$work/scenario.yaml" --out "$work/sim" >/dev/null
configs="$work/sim/config.yaml"
bag=$work/sim/flight.bag
args=()
case "$variant" in
  nodelet) ;;
  node) args+=(standalone:=true) ;;
  filter|outages_filter)
    printf 'filter:\n  enabled: true\n' >"$work/filter.yaml"
    configs="$configs,$work/filter.yaml"
    args+=(use_filter:=true) ;;&
  outages|outages_filter)
    /usr/bin/python3 "$src/test/rostest/make_outages.py" "$work/sim/flight.bag" "$work/outages.bag"
    bag=$work/outages.bag
    args+=(min_no_pose:=300) ;;
  filter) ;;
  loop) args+=(loops:=2) ;;
  restart_frame_chain) args+=(standalone:=true kill_node:=/seageo/frame_chain kill_loses:=false) ;;
  kill_geolocator) args+=(standalone:=true kill_node:=/seageo/geolocator) ;;
  kill_manager) args+=(kill_node:=/seageo/seageo_manager) ;;
  per_image|ranged|rough_sea) ;;
  cot)
    # (and the area searched, live against offline: intervals of 5 s in the 20 s flight)
    printf 'coverage: {interval_s: 5}\n' >"$work/coverage.yaml"
    configs="$configs,$work/coverage.yaml"
    "$seageo" convert --bag "$bag" --config "$work/sim/config.yaml" --config "$work/coverage.yaml" \
      --cot "$work/offline.cot" 2>/dev/null
    args+=(cot:=true cot_destination:=udp://127.0.0.1:46969 cot_port:=46969 cot_offline:="$work/offline.cot"
           coverage_offline:="$work/process/coverage.geojson" work_dir:="$work") ;;
  *) echo "unknown variant $variant" >&2; exit 2 ;;
esac
config_args=()
IFS=, read -ra files <<<"$configs"
for f in "${files[@]}"; do config_args+=(--config "$f"); done
"$seageo" process --bag "$bag" "${config_args[@]}" --out "$work/process" --quiet --no-plots
if [ "$variant" = rough_sea ]; then  # (the variant must make process raise the clutter it assumes)
  /usr/bin/python3 -c "
import json, sys
a = json.load(open('$work/process/report.json'))['tracks']['association']
sys.exit(0 if a['clutter_raised_images'] > 0 else 'rough_sea: process never raised the clutter it assumes')"
fi
# (Not --text: with it rostest exits 0 even when the test fails.)
exec rostest "$src/test/rostest/replay.test" bag:="$bag" config_files:="$configs" \
  results_csv:="$work/process/results.csv" tracks_csv:="$work/process/tracks.csv" \
  report_json:="$work/process/report.json" "${args[@]}"
