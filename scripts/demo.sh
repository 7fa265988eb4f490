#!/usr/bin/env bash
# README command 1: set up, build, simulate the bundled seed-like flight (helicopter
# at 200 m off Dalian, 640×512 IR camera, four targets within 3 km, the seed's
# Table 2.1 sensor accuracies), process it against truth, and print the report.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
seageo=$root/build/bin/seageo
out=$root/out/demo
rm -rf "$out"
mkdir -p "$out"
"$seageo" simulate --scenario "$root/config/scenarios/seed_helicopter.yaml" --out "$out/flight"
"$seageo" process --config "$out/flight/config.yaml" \
  --ins "$out/flight/ins.csv" --pod "$out/flight/pod.csv" --detections "$out/flight/detections.csv" \
  --truth "$out/flight/truth.csv" --out "$out/results"
echo
sed -n '/^## Targets/,/^## Streams/p' "$out/results/report.md" | sed '$d'
cat <<TXT

Outputs in $out/results:
  results.csv                 every detection, with status, position, uncertainty and error
  tracks.csv                  each target's track: position, drift, CEP95 once a second
  tracks.gpx, tracks.nmea     the tracks for a SAR desk (GPX waypoints + tracks; NMEA TLL/TTM)
  report.md, report.json      this report, per target and overall
  results.geojson, results.kml  open in QGIS or Google Earth (platform, truth, estimates, tracks with times, latest ellipses, drift arrows)
  map.png, error_histogram.png, error_vs_range.png
The same flight as an LCM log and a rosbag: $out/flight/flight.lcmlog, flight.bag
(seageo process --lcm-log ... or --bag ... gives the same results.csv).
Single observations, e.g. the worked example of docs/frames.md (on the ellipsoid, as docs/frames.md states it):
  build/bin/seageo locate --config config/ellipsoid.yaml --input data/demo_observations.csv
TXT
