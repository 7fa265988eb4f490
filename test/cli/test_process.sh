#!/usr/bin/env bash
# End-to-end checks of simulate → process / convert: the same results from CSV, LCM
# log and bag, every detection exactly once, the report/map/plot files, and bad
# input (malformed rows with file:line, --on-error, unsorted and duplicate stamps,
# empty and early-ending streams, clock jumps, an LCM event that does not decode).
# Usage: test_process.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
rows() { grep -vcE '^\s*(#|$)' "$1" | awk '{print $1 - 1}'; }
status_count() { cut -d, -f6 "$1" | grep -c "^$2$"; }
process() {  # process OUT_DIR ARGS...
  local out=$1; shift
  "$seageo" process --config "$w/sim/config.yaml" --truth "$w/sim/truth.csv" --out "$out" --no-plots --quiet "$@"
}
csv_in() { echo --ins "$1/ins.csv" --pod "$1/pod.csv" --detections "$1/detections.csv"; }

"$seageo" simulate --scenario "$src/test/data/short_flight.yaml" --out "$w/sim" 2>/dev/null
check "simulate exits 0 and writes every format" \
  test -s "$w/sim/ins.csv" -a -s "$w/sim/pod.csv" -a -s "$w/sim/detections.csv" -a -s "$w/sim/truth.csv" \
  -a -s "$w/sim/flight.lcmlog" -a -s "$w/sim/flight.bag" -a -s "$w/sim/config.yaml"
"$seageo" simulate --scenario "$src/test/data/short_flight.yaml" --out "$w/sim2" 2>/dev/null
check "simulate is deterministic" bash -c "cmp -s '$w/sim/detections.csv' '$w/sim2/detections.csv' && cmp -s '$w/sim/flight.lcmlog' '$w/sim2/flight.lcmlog'"
"$seageo" simulate --scenario "$src/test/data/short_flight.yaml" --out "$w/sim3" --seed 8 2>/dev/null
check "another seed, other noise" bash -c "! cmp -s '$w/sim/ins.csv' '$w/sim3/ins.csv'"

process "$w/csv" $(csv_in "$w/sim"); rc=$?
check "process CSV exits 0" test $rc -eq 0
process "$w/lcm" --lcm-log "$w/sim/flight.lcmlog"
process "$w/bag" --bag "$w/sim/flight.bag"
check "LCM log gives identical results.csv" cmp -s "$w/csv/results.csv" "$w/lcm/results.csv"
check "bag gives identical results.csv" cmp -s "$w/csv/results.csv" "$w/bag/results.csv"
# A bag recorded before PodState had the gimbal roll (its md5 8a940c02…, three doubles
# after the header) still reads, the roll 0: the same results.
python3 - "$w/sim/flight.bag" "$w/two_axis.bag" 2>/dev/null <<'PY'
import sys, rosbag
with rosbag.Bag(sys.argv[1]) as bag_in, rosbag.Bag(sys.argv[2], "w") as bag_out:
    for topic, (datatype, data, md5, pos, pytype), stamp in bag_in.read_messages(raw=True):
        if datatype == "sea_target_geolocation/PodState":
            data, md5 = data[:-8], "8a940c020987089a74f0c901878d6c78"
        bag_out.write(topic, (datatype, data, md5, pos, pytype), stamp, raw=True)
PY
process "$w/two_axis" --bag "$w/two_axis.bag"
check "a bag of the two-axis PodState gives identical results.csv" cmp -s "$w/csv/results.csv" "$w/two_axis/results.csv"
check "every detection exactly once" test "$(rows "$w/csv/results.csv")" -eq "$(rows "$w/sim/detections.csv")"
check "results have truth columns (then the track each detection fed)" bash -c "head -1 '$w/csv/results.csv' | grep -q '^stamp,frame,target_id,u_px,v_px,status,.*,error_m,rel_error,track_id,range_sea_height_m$'"
check "all located" test "$(status_count "$w/csv/results.csv" OK)" -eq "$(rows "$w/sim/detections.csv")"
check "no NaN in results" bash -c "! grep -qiE 'nan|inf' '$w/csv/results.csv'"
check "geojson parses" python3 -c "import json,sys; d=json.load(open('$w/csv/results.geojson')); sys.exit(0 if d['type']=='FeatureCollection' and len(d['features'])>5 else 1)"
check "kml parses" python3 -c "import xml.etree.ElementTree as E; E.parse('$w/csv/results.kml')"
check "report.json parses with per-target stats" python3 -c "import json,sys; d=json.load(open('$w/csv/report.json')); sys.exit(0 if d['overall']['error_m']['p95']>0 and len(d['targets'])==3 else 1)"
check "report.md has per-target and range tables" bash -c "grep -q '## Per target' '$w/csv/report.md' && grep -q '## Error vs range' '$w/csv/report.md'"
# Relative p95 under 2 % for this seed-like geometry (Table 2.1 noise, < 2 km).
check "accuracy within the seed's 5 % claim with margin" python3 -c "import json,sys; d=json.load(open('$w/csv/report.json')); sys.exit(0 if d['overall']['rel_error']['p95']<0.02 else 1)"

"$seageo" process --config "$w/sim/config.yaml" $(csv_in "$w/sim") --truth "$w/sim/truth.csv" --out "$w/plots" --quiet 2>"$w/plots.err"
check "plots are made" test -s "$w/plots/error_histogram.png" -a -s "$w/plots/map.png" -a -s "$w/plots/error_vs_range.png"
check "--quiet: nothing on stderr, matplotlib's warnings included" test ! -s "$w/plots.err"
# The plots are drawn from what seageo gathered, not from a CSV: the same map from every input.
"$seageo" process --config "$w/sim/config.yaml" --lcm-log "$w/sim/flight.lcmlog" --truth "$w/sim/truth.csv" --out "$w/plots_lcm" --quiet
"$seageo" process --config "$w/sim/config.yaml" --bag "$w/sim/flight.bag" --truth "$w/sim/truth.csv" --out "$w/plots_bag" --quiet
check "the same map.png and GeoJSON (platform track included) from CSV, LCM log and bag" bash -c \
  "cmp -s '$w/plots/map.png' '$w/plots_lcm/map.png' && cmp -s '$w/plots/map.png' '$w/plots_bag/map.png' &&
   cmp -s '$w/plots/results.geojson' '$w/plots_bag/results.geojson' && grep -q platform_track '$w/plots_bag/results.geojson'"
check "GeoJSON and KML keep the GIS conventions (rings, times, altitude modes, styles)" \
  python3 "$src/test/tools/check_gis.py" "$w/plots/results.geojson" "$w/plots/results.kml"
# The checker itself fails on a clockwise ring.
python3 - "$w/plots/results.geojson" "$w/cw.geojson" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
ring = next(f for f in d["features"] if f["geometry"]["type"] == "Polygon")["geometry"]["coordinates"][0]
ring.reverse()
json.dump(d, open(sys.argv[2], "w"))
PY
check "the GIS check fails on a clockwise ring" bash -c "! python3 '$src/test/tools/check_gis.py' '$w/cw.geojson' '$w/plots/results.kml' >/dev/null"

# --jobs: every output byte-identical to one thread's, through several batches, the
# filter's second pass and the LCM reader (the seed-like MEMS orbit: 10,803 detections).
"$seageo" simulate --scenario "$src/config/scenarios/mems_helicopter.yaml" --out "$w/mems" 2>/dev/null
printf 'filter: {enabled: true}\n' >"$w/filter_on.yaml"
for jobs in 1 2 3; do
  "$seageo" process --config "$w/mems/config.yaml" --config "$w/filter_on.yaml" --lcm-log "$w/mems/flight.lcmlog" \
    --truth "$w/mems/truth.csv" --out "$w/jobs$jobs" --no-plots --quiet --jobs $jobs
done
same_outputs() {  # same_outputs DIR_A DIR_B: every file of A is in B, byte for byte
  for f in "$1"/*; do cmp -s "$f" "$2/$(basename "$f")" || return 1; done
}
check "--jobs 2 and 3 give byte-identical outputs (results, report, maps, tracks, filter)" bash -c \
  "$(declare -f same_outputs); test -s '$w/jobs1/filter.csv' && same_outputs '$w/jobs1' '$w/jobs2' && same_outputs '$w/jobs1' '$w/jobs3'"
"$seageo" process --config "$w/sim/config.yaml" $(csv_in "$w/sim") --out "$w/jobs0" --jobs 0 2>/dev/null; rc=$?
check "--jobs 0 is a usage error" test $rc -eq 2

# convert round trips are byte-identical.
"$seageo" convert --bag "$w/sim/flight.bag" --to-csv "$w/conv" 2>/dev/null
check "bag → CSV identical to the simulated CSV" bash -c "cmp -s '$w/conv/ins.csv' '$w/sim/ins.csv' && cmp -s '$w/conv/pod.csv' '$w/sim/pod.csv' && cmp -s '$w/conv/detections.csv' '$w/sim/detections.csv'"
"$seageo" convert $(csv_in "$w/conv") --to-lcm-log "$w/conv.lcmlog" 2>/dev/null
check "CSV → LCM identical to the simulated log" cmp -s "$w/conv.lcmlog" "$w/sim/flight.lcmlog"
"$seageo" convert --lcm-log "$w/sim/flight.lcmlog" --to-bag "$w/conv.bag" 2>/dev/null
process "$w/conv_bag" --bag "$w/conv.bag"
check "LCM → bag gives the same results" cmp -s "$w/conv_bag/results.csv" "$w/csv/results.csv"

# --- bad input -------------------------------------------------------------------
mkdir -p "$w/bad"
cp "$w/sim/pod.csv" "$w/sim/detections.csv" "$w/bad/"
awk 'NR==50{print "1682906401.0,38.8,north,180,0,0,0"; next} {print}' "$w/sim/ins.csv" >"$w/bad/ins.csv"
process "$w/bad_out" $(csv_in "$w/bad") 2>/dev/null; rc=$?
"$seageo" process --config "$w/sim/config.yaml" $(csv_in "$w/bad") --out "$w/bad_out2" --no-plots 2>"$w/err" >/dev/null
check "malformed INS row skipped, run succeeds" test $rc -eq 0
check "malformed INS row named file:line" grep -q "bad/ins.csv:50: column 'lon_deg'" "$w/err"
"$seageo" process --config "$w/sim/config.yaml" $(csv_in "$w/bad") --out "$w/bad_out3" --no-plots --on-error fail 2>/dev/null; rc=$?
check "--on-error fail exits 1" test $rc -eq 1
check "--on-error fail writes no results" test ! -e "$w/bad_out3/results.csv"

cp "$w/sim/ins.csv" "$w/sim/pod.csv" "$w/bad/"
awk -F, 'NR==20{print $1",x,"$3","$4","$5; next} {print}' "$w/sim/detections.csv" >"$w/bad/detections.csv"
process "$w/bad_det" $(csv_in "$w/bad")
check "malformed detection is an INVALID_INPUT row keeping its stamp" bash -c "test \$(cut -d, -f6 '$w/bad_det/results.csv' | grep -c INVALID_INPUT) -eq 1 && grep -q '^[0-9.]*,x,.*,INVALID_INPUT' '$w/bad_det/results.csv'"
check "still every detection once" test "$(rows "$w/bad_det/results.csv")" -eq "$(rows "$w/sim/detections.csv")"
"$seageo" process --config "$w/sim/config.yaml" $(csv_in "$w/bad") --out "$w/bad_det2" --no-plots --on-error fail 2>"$w/err"; rc=$?
check "malformed detection with --on-error fail: exit 1, file:line, nothing written" \
  bash -c "test $rc -eq 1 && grep -q 'bad/detections.csv:20: ' '$w/err' && test ! -e '$w/bad_det2/results.csv'"

# INS rows a little out of order (neighbours swapped, 20 ms) and repeated (the same row
# twice): sorted and de-duplicated, the same results.
cp "$w/sim/detections.csv" "$w/bad/"
awk 'NR == 1 {print; next} NR % 50 == 25 {held = $0; next} held != "" {print; print held; held = ""; next}
     NR >= 100 && NR <= 110 {print; print; next} {print} END {if (held != "") print held}' "$w/sim/ins.csv" >"$w/bad/ins.csv"
process "$w/unsorted" $(csv_in "$w/bad")
check "unsorted + duplicate INS give the same results" cmp -s "$w/unsorted/results.csv" "$w/csv/results.csv"
check "report counts the repairs" python3 -c "import json,sys; d=json.load(open('$w/unsorted/report.json'))['streams']; sys.exit(0 if d['ins_duplicates']==11 and d['ins_out_of_order']>0 else 1)"

# INS log that ends half-way, and a clock jump of +100 s in the pod log.
lines=$(wc -l <"$w/sim/ins.csv")
head -n $((lines / 2)) "$w/sim/ins.csv" >"$w/bad/ins.csv"
awk -F, -v OFS=, 'NR>1 && NR>300 && NR<400 {$1 = $1 + 100} {print}' "$w/sim/pod.csv" >"$w/bad/pod.csv"
process "$w/early" $(csv_in "$w/bad")
check "early end and clock jump: NO_POSE rows, nothing lost" bash -c "test \$(cut -d, -f6 '$w/early/results.csv' | grep -c NO_POSE) -gt 100 && test \$(($(rows "$w/sim/detections.csv"))) -eq \$(grep -vc '^stamp' '$w/early/results.csv')"
check "NO_POSE reasons in the report" grep -q 'NO_POSE: image after the stream ends' "$w/early/report.md"

head -1 "$w/sim/ins.csv" >"$w/bad/ins.csv"
cp "$w/sim/pod.csv" "$w/bad/"
process "$w/empty_ins" $(csv_in "$w/bad"); rc=$?
check "header-only INS: exit 0, every detection NO_POSE" bash -c "test $rc -eq 0 && test \$(cut -d, -f6 '$w/empty_ins/results.csv' | grep -c NO_POSE) -eq $(rows "$w/sim/detections.csv")"
: >"$w/bad/ins.csv"
"$seageo" process $(csv_in "$w/bad") --out "$w/x" --no-plots 2>"$w/err"; rc=$?
check "empty INS file exits 1 naming it" bash -c "test $rc -eq 1 && grep -q 'ins.csv:1: empty file' '$w/err'"
"$seageo" process --ins "$w/sim/ins.csv" --out "$w/x" 2>/dev/null; rc=$?
check "incomplete inputs exit 2" test $rc -eq 2
printf 'time_matching:\n  mode: closest\n' >"$w/bad.yaml"
"$seageo" process --config "$w/bad.yaml" $(csv_in "$w/sim") --out "$w/x" 2>"$w/err"; rc=$?
check "bad config exits 2 naming the key" bash -c "test $rc -eq 2 && grep -q 'time_matching.mode' '$w/err'"

# An LCM log with an event that does not decode on DETECTIONS.
cp "$w/sim/flight.lcmlog" "$w/bad.lcmlog"
python3 - "$w/bad.lcmlog" <<'PY'
import struct, sys
channel = b"DETECTIONS"
data = bytes(range(40))  # wrong fingerprint: does not decode
with open(sys.argv[1], "ab") as f:
    f.write(struct.pack(">IqqII", 0xEDA1DA01, 999999, 1682906410000000, len(channel), len(data)) + channel + data)
PY
"$seageo" process --config "$w/sim/config.yaml" --lcm-log "$w/bad.lcmlog" --out "$w/badlcm" --no-plots --quiet; rc=$?
check "undecodable LCM event: exit 0 and one INVALID_INPUT row" bash -c "test $rc -eq 0 && test \$(cut -d, -f6 '$w/badlcm/results.csv' | grep -c INVALID_INPUT) -eq 1"

# The line-of-sight filter: applied when enabled, reported side by side, plotted.
printf 'filter:\n  enabled: true\n' >"$w/filter.yaml"
"$seageo" process --config "$w/sim/config.yaml" --config "$w/filter.yaml" $(csv_in "$w/sim") \
  --truth "$w/sim/truth.csv" --out "$w/filtered" --quiet
check "filter: report compares with and without, NIS given" bash -c "grep -q '| without filter |' '$w/filtered/report.md' && grep -q 'mean NIS' '$w/filtered/report.md'"
check "filter: report.json has the filter block" python3 -c "import json,sys; d=json.load(open('$w/filtered/report.json'))['filter']; sys.exit(0 if d['nis_mean']>0 and 'without_filter' in d else 1)"
check "filter: raw and filtered angles written and plotted" test -s "$w/filtered/filter.csv" -a -s "$w/filtered/filter_angles.png"
check "filter: still every detection once" test "$(rows "$w/filtered/results.csv")" -eq "$(rows "$w/sim/detections.csv")"
check "filter: results differ from unfiltered" bash -c "! cmp -s '$w/filtered/results.csv' '$w/csv/results.csv'"

# Every bundled scenario simulates and processes with every detection accounted for.
for scenario in "$src"/config/scenarios/*.yaml; do
  name=$(basename "$scenario" .yaml)
  "$seageo" simulate --scenario "$scenario" --out "$w/sc_$name" 2>/dev/null
  "$seageo" process --config "$w/sc_$name/config.yaml" --lcm-log "$w/sc_$name/flight.lcmlog" \
    --truth "$w/sc_$name/truth.csv" --out "$w/sc_$name/r" --no-plots --quiet
  check "scenario $name: detections made and all accounted for" bash -c \
    "test $(rows "$w/sc_$name/detections.csv" 2>/dev/null || echo 0) -gt 500 && test \$(grep -vc '^stamp' '$w/sc_$name/r/results.csv') -eq $(rows "$w/sc_$name/detections.csv" 2>/dev/null || echo -1)"
done

echo "cli_process: $failures failed"
test $failures -eq 0
