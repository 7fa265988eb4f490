#!/usr/bin/env bash
# Long ranges from a ship's mast: the refracted line of sight and laser ranges through
# every input (CSV, LCM log, bag, an old bag, KLV, locate), what the report says of
# them, and bad input (impossible ranges, k out of bounds, a duct).
# Usage: test_refraction.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
py() { python3 -c "$1"; }
cat >"$w/ship.yaml" <<'EOF'
# A pod 30 m above the sea looking at boats 5, 12 and 18 km out (the refracted horizon
# is 21 km), its rangefinder ranging each.
seed: 11
duration_s: 20
origin: {lat_deg: 38.90, lon_deg: 121.70}
platform: {path: hover, height_m: 39.3, course_deg: 0, wobble: {heading_deg: 0.1, pitch_deg: 0.2, roll_deg: 0.3, period_s: 9}}
pod: {mode: track, track_target: 2, focal_mm: 150}
targets:
  - {id: 1, north_m: 5000, east_m: 450}
  - {id: 2, north_m: 12000, east_m: 900}
  - {id: 3, north_m: 18000, east_m: 1300}
rates: {ins_hz: 50, pod_hz: 50, image_hz: 20}
rangefinder: {sigma_m: 1.0, targets: all}
EOF
"$seageo" simulate --scenario "$w/ship.yaml" --out "$w/sim" 2>/dev/null
f=$w/sim
check "simulate writes a range per detection" py "
import csv, sys
rows = list(csv.DictReader(open('$f/detections.csv')))
sys.exit(0 if rows and all(float(r['range_m']) > 4000 for r in rows) else 1)"
run() {  # run OUT ARGS...: process with the flight's configuration and truth
  local out=$1; shift
  "$seageo" process --config "$f/config.yaml" --truth "$f/truth.csv" --out "$w/$out" --no-plots --quiet "$@"
}
csv_in=(--ins "$f/ins.csv" --pod "$f/pod.csv")
run csv "${csv_in[@]}" --detections "$f/detections.csv"
run lcm --lcm-log "$f/flight.lcmlog"
run bag --bag "$f/flight.bag"
check "the ranges reach the locator from CSV, LCM log and bag alike" bash -c \
  "cmp -s '$w/csv/results.csv' '$w/lcm/results.csv' && cmp -s '$w/csv/results.csv' '$w/bag/results.csv'"
check "every located row has the sea height its range implies, the report counts them" py "
import csv, json, sys
rows = list(csv.DictReader(open('$w/csv/results.csv')))
ok = [r for r in rows if r['status'] == 'OK']
j = json.load(open('$w/csv/report.json'))
sys.exit(0 if len(ok) == len(rows) and all(r['range_sea_height_m'] != '' for r in ok)
         and j['laser_range']['ranged'] == len(ok) and j['atmosphere']['refraction_k'] == 0.13 else 1)"
check "with ranges every target is located within 0.2 % of its range (p95), 18 km out too" py "
import json, sys
j = json.load(open('$w/csv/report.json'))
t = j['targets']
sys.exit(0 if all(t[k]['rel_error']['p95'] < 0.002 for k in ('1', '2', '3')) and t['3']['counts']['OK'] > 0 else 1)"

# Without the rangefinder (an older detector's file) it reads as before. Noise-free, the
# refracted ray alone puts every boat where it is, 18 km out too; the straight ray of
# k = 0 is hundreds of metres off at 12 km and loses the 18 km boat (seen above where a
# straight line of sight would meet the sea).
cut -d, -f1-5 "$f/detections.csv" >"$w/unranged.csv"
run unranged "${csv_in[@]}" --detections "$w/unranged.csv"
check "a detections file without range_m reads as before: its column empty" py "
import csv, sys
rows = list(csv.DictReader(open('$w/unranged/results.csv')))
sys.exit(0 if rows and all(r['range_sea_height_m'] == '' for r in rows) else 1)"
sed -e 's/^rangefinder:.*//' -e 's/wobble: {[^}]*}/wobble: {heading_deg: 0, pitch_deg: 0, roll_deg: 0, period_s: 9}/' \
  "$w/ship.yaml" >"$w/calm.yaml"
printf 'noise: {none: true}\nconfig: {surface: {model: ellipsoid}}\n' >>"$w/calm.yaml"
"$seageo" simulate --scenario "$w/calm.yaml" --out "$w/calm" 2>/dev/null
c=$w/calm
calm() { "$seageo" process --config "$c/config.yaml" --truth "$c/truth.csv" --ins "$c/ins.csv" --pod "$c/pod.csv" \
  --detections "$c/detections.csv" --no-plots --quiet "$@"; }
printf 'atmosphere: {refraction_k: 0}\nsigmas: {refraction_k: 0}\n' >"$w/straight.yaml"
calm --out "$w/refracted"
calm --out "$w/straight" --config "$w/straight.yaml"
check "noise-free, refracted: every boat within 0.1 % of its range; straight: 12 km off by 2 %, 18 km lost" py "
import csv, json, sys
j = json.load(open('$w/refracted/report.json'))['targets']
s = json.load(open('$w/straight/report.json'))['targets']
lost = [r['status'] for r in csv.DictReader(open('$w/straight/results.csv')) if r['target_id'] == '3']
ok = all(j[k]['counts']['OK'] > 0 and j[k]['rel_error']['p95'] < 0.001 for k in ('1', '2', '3'))
sys.exit(0 if ok and s['2']['rel_error']['median'] > 0.02 and lost.count('NO_INTERSECTION') == len(lost) else 1)"

# A bag recorded before TargetDetection had range_m (DetectionArray md5 3cf58f0d…: each
# detection 24 bytes) still reads, not ranged: the same results as the unranged CSV.
python3 - "$f/flight.bag" "$w/old.bag" 2>/dev/null <<'PY'
import struct, sys, rosbag
with rosbag.Bag(sys.argv[1]) as bag_in, rosbag.Bag(sys.argv[2], "w") as bag_out:
    for topic, (datatype, data, md5, pos, pytype), stamp in bag_in.read_messages(raw=True):
        if datatype == "sea_target_geolocation/DetectionArray":
            at = 12 + 4 + struct.unpack_from("<I", data, 12)[0] + 8
            count = struct.unpack_from("<I", data, at)[0]
            body = b"".join(data[at + 4 + 32 * i: at + 4 + 32 * i + 24] for i in range(count))
            data, md5 = data[:at + 4] + body, "3cf58f0dc2a6431b56097c8f79b8e38c"
        bag_out.write(topic, (datatype, data, md5, pos, pytype), stamp, raw=True)
PY
run old_bag --bag "$w/old.bag"
check "a bag of the DetectionArray without ranges reads, not ranged" cmp -s "$w/unranged/results.csv" "$w/old_bag/results.csv"

# The 5 km boat ranged 2 km short, as if its range hit a ship's bridge 12 m above the
# sea 3 km out: with a calibrated installation (0.01°) the range's point is beyond 3σ
# above the sea: said, counted, located by the range alone.
py "
import csv
rows = list(csv.DictReader(open('$f/detections.csv')))
with open('$w/short.csv', 'w') as out:
    out.write('stamp,frame,target_id,u_px,v_px,range_m\n')
    for r in rows:
        if r['target_id'] == '1':
            out.write(','.join([r['stamp'], r['frame'], r['target_id'], r['u_px'], r['v_px'], '%.4f' % (float(r['range_m']) - 2000)]) + '\n')
"
printf 'sigmas: {install_deg: 0.01}\n' >"$w/calibrated.yaml"
run short "${csv_in[@]}" --detections "$w/short.csv" --config "$w/calibrated.yaml"
check "ranges that end above the sea beyond 3 sigma are counted in report.json and said in report.md" py "
import json, sys
r = json.load(open('$w/short/report.json'))['laser_range']
text = open('$w/short/report.md').read()
sys.exit(0 if r['above_sea'] > 0.9 * r['ranged'] and r['mean_sea_height_m'] > 8 and 'beyond 3σ above the sea' in text else 1)"

# Impossible ranges: each row INVALID_INPUT with the reason, none dropped.
head -1 "$f/detections.csv" >"$w/bad.csv"
sed -n 2p "$f/detections.csv" | awk -F, -v OFS=, '{for (v in a) {}; print $1,$2,$3,$4,$5,"0"; print $1,$2,$3,$4,$5,"-3"; print $1,$2,$3,$4,$5,"nan"; print $1,$2,$3,$4,$5,"5e6"; print $1,$2,$3,$4,$5,"abc"; print $1,$2,$3,$4,$5,""}' >>"$w/bad.csv"
run bad "${csv_in[@]}" --detections "$w/bad.csv"
check "ranges <= 0, NaN, over 100 km or not a number are INVALID_INPUT with the reason; empty is none" py "
import csv, json, sys
rows = list(csv.DictReader(open('$w/bad/results.csv')))
j = json.load(open('$w/bad/report.json'))
laser = sum(n for k, n in j['not_located'].items() if 'laser range' in k)
sys.exit(0 if [r['status'] for r in rows] == ['INVALID_INPUT'] * 5 + ['OK'] and laser == 4 else 1)"

# The coefficient's bounds, in a configuration and in a scenario, and a duct.
printf 'atmosphere: {refraction_k: 3}\n' >"$w/k3.yaml"
run k3 "${csv_in[@]}" --detections "$w/unranged.csv" --config "$w/k3.yaml" 2>"$w/k3.err"; rc=$?
check "k outside [-2, 2] is refused naming the key" bash -c "test $rc -ne 0 && grep -q 'refraction_k' '$w/k3.err'"
printf 'atmosphere: {refraction_k: -2.5}\n' | cat "$w/ship.yaml" - >"$w/bad_scenario.yaml"
"$seageo" simulate --scenario "$w/bad_scenario.yaml" --out "$w/bad_sim" 2>"$w/bad_sim.err"; rc=$?
check "a scenario's k outside [-2, 2] is refused naming the key" bash -c "test $rc -ne 0 && grep -q 'refraction_k' '$w/bad_sim.err'"
printf 'atmosphere: {refraction_k: 1.2}\n' >"$w/duct.yaml"
run duct "${csv_in[@]}" --detections "$w/unranged.csv" --config "$w/duct.yaml"
check "k >= 1 is said to be a duct in the report's warnings and report.json" py "
import json, sys
j = json.load(open('$w/duct/report.json'))
sys.exit(0 if j['atmosphere']['duct'] and any('duct' in x for x in j['warnings']) else 1)"

# One observation with a range on the command line.
"$seageo" locate --ins-lat-deg 38.9 --ins-lon-deg 121.7 --ins-height-m 39.3 --heading-deg 0 --pitch-deg 0 \
  --roll-deg 0 --pan-deg 0 --tilt-deg -0.2 --focal-mm 150 --u-px 320 --v-px 256 --range-m 6000 --json \
  --out "$w/one.json" --quiet
check "locate --range-m gives the sea height and its sigma" py "
import json, sys
d = json.loads(open('$w/one.json').readline())
sys.exit(0 if d['status'] == 'OK' and abs(d['slant_range_m'] - 6000) < 60 and d['range_sea_height_sigma_m'] > 0 else 1)"

# KLV: tag 21 is the producer's slant range to the image centre; with --klv-range it is
# the laser range of the detections in the beam (the tracked boat, at the centre).
"$seageo" process --klv "$f/flight.ts" --detections "$w/unranged.csv" --out "$w/klv" --no-plots --quiet
"$seageo" process --klv "$f/flight.ts" --klv-range --detections "$w/unranged.csv" --out "$w/klv_range" --no-plots --quiet
check "--klv-range: tag 21 (the simulated rangefinder's, at the image centre) ranges the tracked boat only, as the CSV's ranges do" py "
import csv, json, sys
a = json.load(open('$w/klv/report.json'))['laser_range']['ranged']
rows = [r for r in csv.DictReader(open('$w/klv_range/results.csv')) if r['range_sea_height_m'] != '']
n = sum(1 for line in open('$w/unranged.csv') if line.split(',')[2] == '2')
csv_rows = {(r['stamp'], r['target_id']): r for r in csv.DictReader(open('$w/csv/results.csv'))}
# Against the CSV run with every range: the same sea heights within the KLV's quantisation
# of the pose and the range (measured: 4 mm median, 8 mm at most).
diffs = sorted(abs(float(r['range_sea_height_m']) - float(csv_rows[(r['stamp'], '2')]['range_sea_height_m'])) for r in rows)
sys.exit(0 if a == 0 and len(rows) > 0.95 * n and all(r['target_id'] == '2' for r in rows)
         and diffs[len(diffs) // 2] < 0.05 else 1)"

echo "$failures failures"
exit $((failures > 0))
