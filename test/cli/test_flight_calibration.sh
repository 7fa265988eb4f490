#!/usr/bin/env bash
# calibrate --from-flight end to end: the bundled flight to calibrate from through CSV,
# LCM log, bag and KLV; the overlay applied; a staring hover (exit 3, the reason);
# landmarks; track ids for a detector without ids; bad input.
# Usage: test_flight_calibration.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
# The value of KEY (a dotted path of the overlay, e.g. time_matching.pod_offset_s), or
# "absent": the overlay is read as the indented YAML the tool writes.
value() {
  python3 - "$1" "$2" <<'EOF'
import re, sys
path, key = sys.argv[1], sys.argv[2].split('.')
stack = []
for line in open(path):
    m = re.match(r'^( *)([A-Za-z_.]+):\s*(.*)$', line.rstrip())
    if not m:
        continue
    depth = len(m.group(1)) // 2
    stack = stack[:depth] + [m.group(2)]
    if stack == key:
        print(m.group(3))
        sys.exit(0)
print('absent')
EOF
}
near() { python3 -c "import sys; sys.exit(0 if abs(float('$1') - ($2)) <= $3 else 1)" 2>/dev/null; }

# A 3-minute cut of the bundled flight (its latencies and installation error unknown to
# its configuration).
sed 's/^duration_s: 300/duration_s: 180/' "$src/config/scenarios/calibration_orbit.yaml" >"$w/orbit.yaml"
"$seageo" simulate --scenario "$w/orbit.yaml" --out "$w/sim" 2>/dev/null
f=$w/sim
check "the flight's configuration does not compensate the latencies" \
  test "$(value "$f/config.yaml" time_matching.ins_offset_s)" = 0
csv=(--ins "$f/ins.csv" --pod "$f/pod.csv" --detections "$f/detections.csv")
"$seageo" calibrate --from-flight --config "$f/config.yaml" "${csv[@]}" --out "$w/overlay.yaml" --report "$w/report.md" \
  >"$w/out.txt" 2>"$w/err"; rc=$?
o=$w/overlay.yaml
# The goals: each latency to 2 ms, each angle to 0.01°.
check "from CSV: exit 0, every term written within the goals" bash -c "test $rc -eq 0 &&
  near() { python3 -c \"import sys; sys.exit(0 if abs(float('\$1') - (\$2)) <= \$3 else 1)\"; } &&
  near $(value "$o" time_matching.ins_offset_s) -0.030 0.002 && near $(value "$o" time_matching.pod_offset_s) -0.010 0.002 &&
  near $(value "$o" install.heading_deg) 180.3 0.01 && near $(value "$o" install.pitch_deg) 0.1 0.01 &&
  near $(value "$o" install.roll_deg) -0.1 0.01"
check "the overlay keeps each term's sigma and the correlations" bash -c \
  "grep -q 'sigma_deg: \[' '$o' && grep -q '^  correlation:' '$o' && grep -q 'determined: true' '$o'"
check "the report: terms, targets before/after, residuals by rate and azimuth" bash -c "
  grep -q '^| .time_matching.ins_offset_s. | 0.0 ms | -' '$w/report.md' &&
  grep -q '^## Targets: scatter' '$w/report.md' && grep -q 'angular rate' '$w/report.md' &&
  grep -q 'viewing azimuth' '$w/report.md' && cmp -s '$w/report.md' '$w/out.txt'"
check "clean inputs: no warnings in the report" bash -c "! grep -q '^## Warnings' '$w/report.md' && ! grep -q 'warning' '$w/err'"
# The same flight with its heading written as an ENU yaw (90 - heading): every term would
# be fitted to a turned ray. Said first, as process says it.
awk -F, -v OFS=, 'NR > 1 {$5 = sprintf("%.8f", (450 - $5) % 360)} {print}' "$f/ins.csv" >"$w/ins_yaw.csv"
"$seageo" calibrate --from-flight --config "$f/config.yaml" --ins "$w/ins_yaw.csv" --pod "$f/pod.csv" \
  --detections "$f/detections.csv" --out "$w/yaw.yaml" --report "$w/yaw.md" >/dev/null 2>"$w/yaw.err"
# (Its targets then seem to race across the sea, and calibrate stops: the warning says why.)
check "a heading written as an ENU yaw: the warning on stderr, before the calibration's own verdict" bash -c \
  "head -1 '$w/yaw.err' | grep -q 'calibrate: warning: .*ins_yaw.csv: the heading turns against the course over ground.*an ENU yaw'"
# A report with a warning: the detections in the image's top-left quarter only (legal,
# but what a binned image gives); the flight still calibrates, and the report says it.
awk -F, 'NR == 1 || ($4 < 320 && $5 < 256)' "$f/detections.csv" >"$w/det_quarter.csv"
"$seageo" calibrate --from-flight --config "$f/config.yaml" --ins "$f/ins.csv" --pod "$f/pod.csv" \
  --detections "$w/det_quarter.csv" --out "$w/quarter.yaml" --report "$w/quarter.md" >/dev/null 2>"$w/quarter.err"
check "detections in the top-left quarter only: the warning first in the report, before the terms" bash -c \
  "sed -n '/^## Warnings/,/^## Terms/p' '$w/quarter.md' | grep -q 'det_quarter.csv: every pixel .* top-left quarter'"
for input in lcm bag; do
  if [ $input = lcm ]; then from=(--lcm-log "$f/flight.lcmlog"); else from=(--bag "$f/flight.bag"); fi
  "$seageo" calibrate --from-flight --config "$f/config.yaml" "${from[@]}" --out "$w/$input.yaml" >/dev/null 2>&1
  check "from the $input: the same terms as from CSV (0.05 ms, 0.0005°: the formats' rounding)" bash -c "
    near() { python3 -c \"import sys; sys.exit(0 if abs(float('\$1') - (\$2)) <= \$3 else 1)\"; } &&
    near $(value "$w/$input.yaml" time_matching.ins_offset_s) $(value "$o" time_matching.ins_offset_s) 5e-5 &&
    near $(value "$w/$input.yaml" install.heading_deg) $(value "$o" install.heading_deg) 5e-4"
done

# Applied, the overlay removes the error the latencies and the installation made.
run() { "$seageo" process --config "$f/config.yaml" "$@" --truth "$f/truth.csv" --no-plots --quiet; }
run "${csv[@]}" --out "$w/before"
run --config "$o" "${csv[@]}" --out "$w/after"
check "applied: the median error falls to less than a third" python3 -c "
import json, sys
b = json.load(open('$w/before/report.json'))['overall']['error_m']['median']
a = json.load(open('$w/after/report.json'))['overall']['error_m']['median']
print('median error', b, '->', a)
sys.exit(0 if a < b / 3 else 1)"

# KLV: the terms go under klv:, which --klv applies on top of the standard's conventions.
klv=(--klv "$f/flight.ts" --detections "$f/detections.csv")
"$seageo" calibrate --from-flight --config "$f/config.yaml" "${klv[@]}" --out "$w/klv.yaml" >/dev/null 2>&1; rc=$?
check "from KLV: exit 0, the terms under klv: (no install angles, no time_matching)" bash -c "test $rc -eq 0 &&
  test '$(value "$w/klv.yaml" install.heading_deg)' = absent && test '$(value "$w/klv.yaml" time_matching.ins_offset_s)' = absent &&
  near() { python3 -c \"import sys; sys.exit(0 if abs(float('\$1') - (\$2)) <= \$3 else 1)\"; } &&
  near $(value "$w/klv.yaml" klv.heading_deg) 0.3 0.01 && near $(value "$w/klv.yaml" klv.pod_offset_s) -0.010 0.002"
run "${klv[@]}" --out "$w/klv_before"
run --config "$w/klv.yaml" "${klv[@]}" --out "$w/klv_after"
check "KLV with the overlay: the median error falls to less than a third" python3 -c "
import json, sys
b = json.load(open('$w/klv_before/report.json'))['overall']['error_m']['median']
a = json.load(open('$w/klv_after/report.json'))['overall']['error_m']['median']
sys.exit(0 if a < b / 3 else 1)"

# A staring hover: the latencies and the heading are refused (exit 3), with the reason
# and the manoeuvre; what it does determine is written.
sed -e 's/^duration_s: 180/duration_s: 60/' -e 's/path: orbit/path: hover/' -e 's/mode: scan/mode: track/' \
  -e 's/wobble: {.*}/wobble: {heading_deg: 0, pitch_deg: 0, roll_deg: 0, period_s: 9}/' "$w/orbit.yaml" >"$w/hover.yaml"
"$seageo" simulate --scenario "$w/hover.yaml" --out "$w/hover" 2>/dev/null
h=$w/hover
"$seageo" calibrate --from-flight --config "$h/config.yaml" --ins "$h/ins.csv" --pod "$h/pod.csv" \
  --detections "$h/detections.csv" --out "$w/hover_overlay.yaml" >/dev/null 2>"$w/err"; rc=$?
check "a staring hover: exit 3, the latencies not written, the reason and a slew named" bash -c "test $rc -eq 3 &&
  test '$(value "$w/hover_overlay.yaml" time_matching.ins_offset_s)' = absent &&
  grep -q 'not written: time_matching.pod_offset_s' '$w/err' && grep -q 'slew' '$w/err' &&
  grep -q 'determined: false' '$w/hover_overlay.yaml'"
# Landmarks make the installation observable in the same hover: the still raft (found
# by its gate) and the four drifting targets' reported tracks (bound to their ids, as
# AIS targets would be); or the surveyed targets' truth.csv.
python3 - "$h/truth.csv" "$w/landmarks.csv" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
with open(sys.argv[2], 'w') as out:
    out.write('id,lat_deg,lon_deg,height_m,stamp,target_id\n')
    raft = next(r for r in rows if r['target_id'] == '1')
    out.write(f"100,{raft['lat_deg']},{raft['lon_deg']},{raft['height_m']},,\n")
    for r in rows:
        if r['target_id'] != '1':
            out.write(f"{200 + int(r['target_id'])},{r['lat_deg']},{r['lon_deg']},{r['height_m']},{r['stamp']},{r['target_id']}\n")
EOF
hover_in=(--ins "$h/ins.csv" --pod "$h/pod.csv" --detections "$h/detections.csv")
"$seageo" calibrate --from-flight --config "$h/config.yaml" "${hover_in[@]}" --landmarks "$w/landmarks.csv" \
  --out "$w/landmarked.yaml" >"$w/out.txt" 2>&1; rc=$?
check "the hover with landmarks: exit 3 (latencies), the installation written within 0.01°" bash -c "test $rc -eq 3 &&
  near() { python3 -c \"import sys; sys.exit(0 if abs(float('\$1') - (\$2)) <= \$3 else 1)\"; } &&
  near $(value "$w/landmarked.yaml" install.heading_deg) 180.3 0.01 && near $(value "$w/landmarked.yaml" install.pitch_deg) 0.1 0.01 &&
  near $(value "$w/landmarked.yaml" install.roll_deg) -0.1 0.01 && grep -q '^| 1 | 100 |' '$w/out.txt' && grep -q '^| 5 | 205 |' '$w/out.txt'"
"$seageo" calibrate --from-flight --config "$h/config.yaml" "${hover_in[@]}" --truth "$h/truth.csv" \
  --out "$w/surveyed.yaml" >/dev/null 2>&1; rc=$?
check "the hover with its surveyed targets (--truth): the same installation within 0.002°" bash -c "test $rc -eq 3 &&
  near() { python3 -c \"import sys; sys.exit(0 if abs(float('\$1') - (\$2)) <= \$3 else 1)\"; } &&
  near $(value "$w/surveyed.yaml" install.heading_deg) $(value "$w/landmarked.yaml" install.heading_deg) 0.002"

# A detector without ids: refused by detector id, naming the way out; by track it works.
python3 - "$f/detections.csv" "$w/anonymous.csv" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
with open(sys.argv[2], 'w') as out:
    out.write('stamp,frame,target_id,u_px,v_px\n')
    for r in rows:
        out.write(f"{r['stamp']},{r['frame']},,{r['u_px']},{r['v_px']}\n")
EOF
anon=(--ins "$f/ins.csv" --pod "$f/pod.csv" --detections "$w/anonymous.csv")
"$seageo" calibrate --from-flight --config "$f/config.yaml" "${anon[@]}" --out "$w/x.yaml" >/dev/null 2>"$w/err"; rc=$?
check "detections without ids: exit 1, saying so and naming --ids track" bash -c \
  "test $rc -eq 1 && grep -q 'the detections have no ids' '$w/err' && test ! -e '$w/x.yaml'"
"$seageo" calibrate --from-flight --config "$f/config.yaml" "${anon[@]}" --ids track --out "$w/tracked.yaml" \
  >/dev/null 2>&1; rc=$?
# Tracked with the uncalibrated terms, five targets 50-100 m apart wander and their
# tracks break (a third of the detections feed none): fewer terms are determined than
# by the detector's ids. What is written must still be right, and what is not, honest.
check "--ids track: exit 0 or 3; each written term within the goals, each estimate within 3 sigma" python3 - "$w/tracked.yaml" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
truth = {'time_matching.ins_offset_s': (-0.030, 0.002), 'time_matching.pod_offset_s': (-0.010, 0.002),
         'install.heading_deg': (180.3, 0.01), 'install.pitch_deg': (0.1, 0.01), 'install.roll_deg': (-0.1, 0.01)}
written = 0
for term, (value, goal) in truth.items():
    block = re.search(re.escape(term) + r':\n((?:      .*\n)+)', text).group(1)
    v = float(re.search(r'value: (\S+)', block).group(1))
    sigma = float(re.search(r'sigma: (\S+)', block).group(1))
    determined = 'determined: true' in block
    written += determined
    if abs(v - value) > 3 * sigma or (determined and abs(v - value) > goal):
        print(term, v, sigma, determined)
        sys.exit(1)
sys.exit(0 if written >= 1 else 1)
EOF
test $rc -eq 0 || test $rc -eq 3 || { echo "FAIL --ids track exit $rc"; failures=$((failures + 1)); }

# The health check: the orbit with the pod holding its target and its configuration
# right says nothing; the same flight remounted 0.2° in roll at 150 s is flagged in the
# report and report.json within a minute.
sed -e 's/^duration_s: 180/duration_s: 300/' -e 's/mode: scan/mode: track/' -e 's/, known: false}.*/}/' \
  -e 's/install_misalignment_deg: \[0.3, 0.1, -0.1\]/install_misalignment_deg: [0, 0, 0]/' "$w/orbit.yaml" >"$w/right.yaml"
{ cat "$w/right.yaml"; echo 'change: {at_s: 150, install_deg: [0, 0, 0.2]}'; } >"$w/remounted.yaml"
for flight in right remounted; do
  "$seageo" simulate --scenario "$w/$flight.yaml" --out "$w/$flight" 2>/dev/null
  d=$w/$flight
  "$seageo" process --config "$d/config.yaml" --ins "$d/ins.csv" --pod "$d/pod.csv" --detections "$d/detections.csv" \
    --out "$w/${flight}_p" --no-plots --quiet
done
check "health: a right configuration is not warned of (report and report.json)" bash -c "
  grep -q 'Calibration health.*stayed within its limit' '$w/right_p/report.md' &&
  python3 -c \"import json, sys; h = json.load(open('$w/right_p/report.json'))['tracks']['calibration_health']; sys.exit(0 if h['judged'] and h['warning_s'] == 0 and h['worst_mean_nis'] < 2.3 else 1)\""
check "health: a 0.2° remount is warned of within 60 s" bash -c "
  grep -q 'the installation or a latency has changed' '$w/remounted_p/report.md' &&
  python3 -c \"import json, sys; h = json.load(open('$w/remounted_p/report.json'))['tracks']['calibration_health']; t0 = float(open('$w/remounted/detections.csv').readlines()[1].split(',')[0]); print('flagged', h['first_warning'] - t0 - 150, 's after the remount'); sys.exit(0 if 0 <= h['first_warning'] - t0 - 150 <= 60 else 1)\""

printf 'id,lat_deg,lon_deg,height_m\n1,95,121.6,0\n' >"$w/bad_landmarks.csv"
# Landmarks in the health check: the raft (still, found by its reach) agrees with the
# right flight; on the flight whose installation is off from the start, unknown to a
# configuration sure of it, the raft flags what the tracks absorbed.
python3 - "$w/right/truth.csv" "$w/raft.csv" <<'EOF'
import csv, sys
raft = next(r for r in csv.DictReader(open(sys.argv[1])) if r['target_id'] == '1')
open(sys.argv[2], 'w').write(f"id,lat_deg,lon_deg,height_m\n1,{raft['lat_deg']},{raft['lon_deg']},{raft['height_m']}\n")
EOF
d=$w/right
"$seageo" process --config "$d/config.yaml" --ins "$d/ins.csv" --pod "$d/pod.csv" --detections "$d/detections.csv" \
  --landmarks "$w/raft.csv" --out "$w/raft_right" --no-plots --quiet
sed -e 's/install_misalignment_deg: \[0, 0, 0\]/install_misalignment_deg: [0.3, 0.1, -0.1]/' \
  -e 's/install_deg: 0.3}/install_deg: 0.02}/' "$w/right.yaml" >"$w/off.yaml"
"$seageo" simulate --scenario "$w/off.yaml" --out "$w/off" 2>/dev/null
d=$w/off
"$seageo" process --config "$d/config.yaml" --ins "$d/ins.csv" --pod "$d/pod.csv" --detections "$d/detections.csv" \
  --landmarks "$w/raft.csv" --out "$w/raft_off" --no-plots --quiet
check "health: a landmark agrees with the right flight and flags an installation off from the start" python3 -c "
import json, sys
right = json.load(open('$w/raft_right/report.json'))['tracks']['calibration_health']
off = json.load(open('$w/raft_off/report.json'))['tracks']['calibration_health']
print('right', right['landmark_rows'], right['landmark_mean_nis'], right['warning_s'], '| off', off['landmark_rows'], off['landmark_mean_nis'], off['warning_s'])
sys.exit(0 if right['warning_s'] == 0 and right['landmark_mean_nis'] is not None and off['landmark_mean_nis'] > 10 and off['warning_s'] > 0 else 1)"
"$seageo" process --config "$d/config.yaml" --ins "$d/ins.csv" --pod "$d/pod.csv" --detections "$d/detections.csv" \
  --landmarks "$w/bad_landmarks.csv" --out "$w/raft_bad" --no-plots --quiet 2>"$w/err"; rc=$?
check "process --landmarks with a bad row: exit 1 naming it, nothing written" bash -c \
  "test $rc -eq 1 && grep -q 'bad_landmarks.csv:2' '$w/err' && test ! -e '$w/raft_bad/results.csv'"

# Bad input and paths: each a refusal naming what is missing.
head -20 "$f/detections.csv" >"$w/few.csv"
"$seageo" calibrate --from-flight --config "$f/config.yaml" --ins "$f/ins.csv" --pod "$f/pod.csv" \
  --detections "$w/few.csv" --out "$w/x.yaml" >/dev/null 2>"$w/err"; rc=$?
check "targets seen in a few images: exit 1, naming the images needed" bash -c \
  "test $rc -eq 1 && grep -q 'no target was located in 30 images or more' '$w/err'"
"$seageo" calibrate --from-flight --config "$f/config.yaml" "${csv[@]}" --out "$f/ins.csv" >/dev/null 2>"$w/err"; rc=$?
check "--out onto an input: exit 2, nothing overwritten" bash -c \
  "test $rc -eq 2 && head -1 '$f/ins.csv' | grep -q '^stamp,'"
"$seageo" calibrate --from-flight --config "$f/config.yaml" --points "$w/landmarks.csv" --out "$w/x.yaml" \
  >/dev/null 2>"$w/err"; rc=$?
check "--from-flight with --points: exit 2" test $rc -eq 2
"$seageo" calibrate --config "$f/config.yaml" "${csv[@]}" --landmarks "$w/landmarks.csv" --out "$w/x.yaml" \
  >/dev/null 2>"$w/err"; rc=$?
check "--landmarks without --from-flight: exit 2" test $rc -eq 2
"$seageo" calibrate --from-flight --config "$f/config.yaml" "${csv[@]}" --landmarks "$w/bad_landmarks.csv" \
  --out "$w/x.yaml" >/dev/null 2>"$w/err"; rc=$?
check "a landmark off the Earth: exit 1 naming its line" bash -c \
  "test $rc -eq 1 && grep -q 'bad_landmarks.csv:2: not a position on Earth' '$w/err'"
exit $((failures > 0))
