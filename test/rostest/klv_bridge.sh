#!/usr/bin/env bash
# Simulates a short flight, converts its MPEG-TS with seageo convert --klv (process
# --klv's streams), simulates it again with video, then runs klv_bridge.test: two
# KlvBridges on UDP 127.0.0.1 fed by the test. Usage: klv_bridge.sh SEAGEO SOURCE_DIR WORK_DIR
set -euo pipefail
seageo=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$seageo" simulate --scenario "$src/test/data/short_flight.yaml" --out "$work/sim" >/dev/null
"$seageo" convert --klv "$work/sim/flight.ts" --detections "$work/sim/detections.csv" --config "$work/sim/config.yaml" \
  --to-csv "$work/klv" 2>/dev/null
{ cat "$src/test/data/short_flight.yaml"; echo "video: true"; } >"$work/video.yaml"
"$seageo" simulate --scenario "$work/video.yaml" --out "$work/video" >/dev/null
# (Not --text: with it rostest exits 0 even when the test fails.)
exec rostest "$src/test/rostest/klv_bridge.test" ts:="$work/sim/flight.ts" ins_csv:="$work/klv/ins.csv" \
  pod_csv:="$work/klv/pod.csv" config_files:="$work/sim/config.yaml" video_ts:="$work/video/flight.ts" \
  video_detections:="$work/video/detections.csv"
