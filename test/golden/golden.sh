#!/usr/bin/env bash
# Every command on the bundled scenarios, its outputs checked against the digests in
# outputs.sha256 beside this script: a refactoring must give byte-identical results.
# A change that is meant to alter results regenerates the digests with --write and
# says why in its commit.
# Usage: golden.sh SEAGEO SOURCE_DIR [--write]
set -u
seageo=$(readlink -f "$1")
src=$(readlink -f "$2")
write=${3:-}
export PATH=/usr/bin:/bin:$PATH
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1  # relative paths: the reports name their inputs
run() { "$seageo" "$@" >>log.txt 2>&1 || echo "exit $? from: seageo $*" >>failures.txt; }
# The digests from before association by position: tracks by the detector's ids.
printf 'tracking: {association: detector_id}\n' >by_id.yaml

for scenario in "$src"/config/scenarios/*.yaml "$src"/test/data/short_flight.yaml; do
  n=$(basename "$scenario" .yaml)
  run simulate --scenario "$scenario" --out "$n"
  c=$n/config.yaml
  csv=(--ins "$n/ins.csv" --pod "$n/pod.csv" --detections "$n/detections.csv")
  run process --config "$c" --config by_id.yaml "${csv[@]}" --truth "$n/truth.csv" --out "$n.csv" --no-plots --quiet
  run process --config "$c" --config by_id.yaml --lcm-log "$n/flight.lcmlog" --truth "$n/truth.csv" --out "$n.lcm" \
    --no-plots --quiet
  run process --config "$c" --config by_id.yaml --bag "$n/flight.bag" --truth "$n/truth.csv" --out "$n.bag" \
    --no-plots --quiet
  run convert --lcm-log "$n/flight.lcmlog" --to-csv "$n.from_lcm"
  run convert --bag "$n/flight.bag" --to-lcm-log "$n.from_bag.lcmlog"
  run convert "${csv[@]}" --to-bag "$n.from_csv.bag"
done
# Association by position (the default): the seed's flight as it is, and a detector with
# per-image ids, false alarms and missed detections, from CSV and from the LCM log.
run process --config seed_helicopter/config.yaml --ins seed_helicopter/ins.csv --pod seed_helicopter/pod.csv \
  --detections seed_helicopter/detections.csv --truth seed_helicopter/truth.csv --out seed_by_position --no-plots --quiet
sed 's/^duration_s: 300/duration_s: 60/' "$src/config/scenarios/drifting_search.yaml" >per_image.yaml
printf 'detector: {ids: per_image, clutter_per_image: 0.5, p_detect: 0.9}\n' >>per_image.yaml
run simulate --scenario per_image.yaml --out per_image
pt=(--truth per_image/truth.csv --truth-detections per_image/truth_detections.csv)
run process --config per_image/config.yaml --ins per_image/ins.csv --pod per_image/pod.csv \
  --detections per_image/detections.csv "${pt[@]}" --out per_image.csv --no-plots --quiet
run process --config per_image/config.yaml --lcm-log per_image/flight.lcmlog "${pt[@]}" --out per_image.lcm \
  --no-plots --quiet
# The filter, the seed's nearest rule and the flat-earth model: the other compositions.
printf 'filter: {enabled: true}\n' >filter.yaml
run process --config mems_helicopter/config.yaml --config filter.yaml --config by_id.yaml --ins mems_helicopter/ins.csv \
  --pod mems_helicopter/pod.csv --detections mems_helicopter/detections.csv --truth mems_helicopter/truth.csv \
  --out mems_filtered --no-plots --quiet
printf 'time_matching: {mode: nearest}\n' >nearest.yaml
run process --config ship_mast_hover/config.yaml --config nearest.yaml --config by_id.yaml --lcm-log ship_mast_hover/flight.lcmlog \
  --truth ship_mast_hover/truth.csv --out ship_nearest --no-plots --quiet
run process --config short_flight/config.yaml --config by_id.yaml --model aop --bag short_flight/flight.bag --truth short_flight/truth.csv \
  --out short_aop --no-plots --quiet
run locate --input "$src/data/demo_observations.csv" --out locate.csv --quiet
run locate --config "$src/config/ellipsoid.yaml" --input "$src/data/demo_observations.csv" --json --out locate.json --quiet
run locate --config "$src/config/ellipsoid.yaml" --model aop --input "$src/data/demo_observations.csv" --out aop.csv --quiet
"$seageo" calibrate --config calibration_pass/config.yaml --ins calibration_pass/ins.csv --pod calibration_pass/pod.csv \
  --detections calibration_pass/detections.csv --truth calibration_pass/truth.csv --out install.yaml \
  --write-points points.csv --curve >calibrate.txt 2>&1 || echo "calibrate failed" >>failures.txt
run calibrate --config calibration_pass/config.yaml --points points.csv --out install_from_points.yaml
"$seageo" analyze sensitivity >sensitivity.md 2>&1 || echo "sensitivity failed" >>failures.txt
"$seageo" analyze sensitivity --csv --input "$src/data/demo_observations.csv" --step heading=0.1,1 --step pixel_u=2 \
  >sensitivity.csv 2>&1 || echo "sensitivity --csv failed" >>failures.txt
run analyze montecarlo --samples 40 --heights 30,150,1000 --out montecarlo --no-plots

if [ -s failures.txt ]; then
  head -5 failures.txt
  echo "golden: commands failed"
  exit 1
fi
# The file formats, byte for byte (what outside tools read); the prose meant for people
# (report.md, the analyze and calibrate text, the manifests' comments) is checked by the
# CLI tests for what it says, so that rewording it does not move a digest. Its numbers
# are in report.json, digested here.
find . -type f \( -name '*.csv' -o -name '*.json' -o -name '*.geojson' -o -name '*.kml' -o -name '*.gpx' \
  -o -name '*.nmea' -o -name '*.lcmlog' -o -name '*.bag' -o -name '*.klv' -o -name '*.ts' -o -name '*.yaml' \) \
  -print0 | sort -z | xargs -0 sha256sum >digests.txt
if [ "$write" = --write ]; then
  cp digests.txt "$src/test/golden/outputs.sha256"
  echo "golden: wrote $(wc -l <digests.txt) digests"
  exit 0
fi
if diff "$src/test/golden/outputs.sha256" digests.txt >diff.txt; then
  echo "golden: $(wc -l <digests.txt) outputs byte-identical"
  exit 0
fi
echo "golden: outputs differ from test/golden/outputs.sha256:"
grep '^[<>]' diff.txt | head -40
exit 1
