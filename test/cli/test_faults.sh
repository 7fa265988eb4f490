#!/usr/bin/env bash
# Fault injection over `seageo process`: INS and pod dropouts, a clock jump
# backwards, a burst of NaN, a stream that never starts, detections stamped far from
# the streams, and an LCM log flooded with garbage. Each must end in statuses (every
# detection exactly once, NO_POSE where there is no pose and OK elsewhere), reports
# that count what was dropped, exit 0, and no NaN anywhere in the outputs.
# Usage: test_faults.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
"$seageo" simulate --scenario "$src/test/data/short_flight.yaml" --out "$w/sim" >/dev/null 2>&1
t0=$(sed -n 2p "$w/sim/ins.csv" | cut -d, -f1)
max_gap=$(grep 'max_gap_s' "$w/sim/config.yaml" | awk '{print $2}')

run() {  # run NAME ARGS... : process into $w/NAME; prints the exit code
  local name=$1; shift
  timeout 120 "$seageo" process --config "$w/sim/config.yaml" --out "$w/$name" --no-plots --quiet "$@" 2>"$w/$name.err"
  echo $?
}
csv_in() { echo --ins "$1/ins.csv" --pod "$1/pod.csv" --detections "$1/detections.csv"; }
fresh() { rm -rf "$w/f" && mkdir -p "$w/f" && cp "$w/sim/"*.csv "$w/f/"; }
# without_rows FILE FROM_S TO_S: drops the data rows in [t0+FROM, t0+TO).
without_rows() {
  awk -F, -v a="$(echo "$t0 + $2" | bc)" -v b="$(echo "$t0 + $3" | bc)" 'NR == 1 || $1 < a || $1 >= b' "$1" >"$1.tmp" &&
    mv "$1.tmp" "$1"
}
# statuses RESULTS FROM_S TO_S EXPECT_INSIDE: every detection once; inside the
# interval shrunk by max_gap_s the status is EXPECT_INSIDE, well outside it is OK.
statuses() {
  python3 - "$1" "$w/sim/detections.csv" "$t0" "$2" "$3" "$4" "$max_gap" <<'PY'
import csv, sys
results, detections, t0, a, b, inside, gap = sys.argv[1], sys.argv[2], *map(float, sys.argv[3:6]), sys.argv[6], float(sys.argv[7])
rows = list(csv.DictReader(open(results)))
n = sum(1 for _ in csv.DictReader(open(detections)))
assert len(rows) == n, f"{len(rows)} results for {n} detections"
keys = {(r["stamp"], r["target_id"]) for r in rows}
assert len(keys) == n, "a detection appears twice"
bad = []
for r in rows:
    t = float(r["stamp"]) - t0
    if a + gap + 0.05 < t < b - gap - 0.05 and r["status"] != inside:
        bad.append((t, r["status"]))
    if (t < a - 0.1 or t > b + gap + 0.1) and r["status"] != "OK":
        bad.append((t, r["status"]))
    for k in ("lat_deg", "lon_deg", "cep95_m"):
        assert r[k].lower() not in ("nan", "inf", "-inf"), r
assert not bad, bad[:5]
assert sum(r["status"] == inside for r in rows) > 0
PY
}
no_nan() { ! grep -rqiE '(^|[,: ])-?(nan|inf)([,} ]|$)' "$1"; }

fresh; without_rows "$w/f/ins.csv" 6 9
rc=$(run ins_dropout $(csv_in "$w/f"))
check "INS dropout 6-9 s: exit 0" test "$rc" -eq 0
check "INS dropout: NO_POSE in the gap, OK around, every detection once" statuses "$w/ins_dropout/results.csv" 6 9 NO_POSE
check "INS dropout: no NaN in any output" no_nan "$w/ins_dropout"

fresh; without_rows "$w/f/pod.csv" 11 13
rc=$(run pod_dropout $(csv_in "$w/f"))
check "pod dropout 11-13 s: NO_POSE in the gap, OK around" bash -c "test $rc -eq 0 && $(declare -f statuses); w='$w' t0='$t0' max_gap='$max_gap' statuses '$w/pod_dropout/results.csv' 11 13 NO_POSE"

# Clock jump backwards: from 10 s on, the INS clock reads 4 s early (stamps repeat and
# go back). A discontinuity, not disorder: no INS sample after it is used, the images
# after 10 s are NO_POSE naming the jump (file:line), nothing crashes or is lost.
fresh
awk -F, -v OFS=, -v t="$(echo "$t0 + 10" | bc)" 'NR > 1 && $1 >= t {$1 = sprintf("%.6f", $1 - 4)} {print}' \
  "$w/sim/ins.csv" >"$w/f/ins.csv"
rc=$(run jump_back $(csv_in "$w/f"))
check "clock jump backwards: exit 0, every detection once, no NaN" bash -c "test $rc -eq 0 && test \$(grep -vc '^stamp' '$w/jump_back/results.csv') -eq \$(grep -vc '^stamp' '$w/sim/detections.csv') && ! grep -qiE 'nan|inf' '$w/jump_back/results.csv'"
check "clock jump backwards: the jump named in the report, the images after it NO_POSE for it" bash -c "grep -q 'INS clock jump.*went back 3.9[0-9]* s at .*ins.csv:[0-9]*' '$w/jump_back/report.md' && grep -q 'NO_POSE: the INS clock went back' '$w/jump_back/report.md' && $(declare -f statuses); w='$w' t0='$t0' max_gap='$max_gap' statuses '$w/jump_back/results.csv' 9.9 20 NO_POSE"

# NaN burst: 40 INS rows (0.8 s) with NaN attitude. They parse (nan is a number) and
# are refused with their reason, counted in both reports; the detections they would
# have served have no pose.
fresh
awk -F, -v OFS=, 'NR >= 300 && NR < 340 {$5 = "nan"; $6 = "NaN"} {print}' "$w/sim/ins.csv" >"$w/f/ins.csv"
burst_from=$(sed -n 300p "$w/sim/ins.csv" | cut -d, -f1); burst_to=$(sed -n 340p "$w/sim/ins.csv" | cut -d, -f1)
rc=$(run nan_burst $(csv_in "$w/f"))
check "NaN burst: exit 0, the 40 samples refused with their reason in both reports" bash -c "test $rc -eq 0 && grep -q '40 refused' '$w/nan_burst/report.md' && grep -q 'refused: INS heading not a number in \[-360, 360\]: 40' '$w/nan_burst/report.md' && python3 -c \"import json,sys; d=json.load(open('$w/nan_burst/report.json'))['streams']; sys.exit(0 if d['ins_refused'] == 40 and d['ins_refused_reasons'] == {'INS heading not a number in [-360, 360]': 40} else 1)\""
check "NaN burst: NO_POSE where it was, OK around, no NaN out" bash -c "$(declare -f statuses); w='$w' t0='$t0' max_gap='$max_gap' statuses '$w/nan_burst/results.csv' $(echo "$burst_from - $t0" | bc) $(echo "$burst_to - $t0" | bc) NO_POSE && ! grep -rqiE ',(nan|inf),' '$w/nan_burst'"

# A pod stream that never starts (header only): every detection NO_POSE, exit 0.
fresh; head -1 "$w/sim/pod.csv" >"$w/f/pod.csv"
rc=$(run no_pod $(csv_in "$w/f"))
check "pod never starts: exit 0, every detection NO_POSE" bash -c "test $rc -eq 0 && test \$(cut -d, -f6 '$w/no_pod/results.csv' | grep -c '^NO_POSE$') -eq \$(grep -vc '^stamp' '$w/sim/detections.csv')"

# Detections stamped an hour after the streams (a detector clock gone wrong).
fresh
awk -F, -v OFS=, 'NR > 1 && NR % 10 == 0 {$1 = sprintf("%.6f", $1 + 3600)} {print}' "$w/sim/detections.csv" >"$w/f/detections.csv"
rc=$(run future $(csv_in "$w/f"))
check "detections an hour late: those NO_POSE, the rest OK, none lost" python3 - "$w/future/results.csv" "$w/f/detections.csv" "$t0" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
n = sum(1 for _ in csv.DictReader(open(sys.argv[2])))
late = [r for r in rows if float(r["stamp"]) > float(sys.argv[3]) + 1000]
sys.exit(0 if len(rows) == n and late and all(r["status"] == "NO_POSE" for r in late)
         and all(r["status"] == "OK" for r in rows if r not in late) else 1)
PY

# An LCM log flooded with garbage: 3000 undecodable events on each channel between
# the real ones. Each garbage DETECTIONS event is one INVALID_INPUT row; the garbage
# INS/POD events are counted; every real detection is still located.
python3 - "$w/sim/flight.lcmlog" "$w/flood.lcmlog" <<'PY'
import random, struct, sys
random.seed(3)
data = open(sys.argv[1], "rb").read()
events, pos = [], 0
while pos + 28 <= len(data):
    sync, num, ts, clen, dlen = struct.unpack(">IqqII", data[pos:pos + 28])
    events.append((ts, data[pos + 28:pos + 28 + clen], data[pos + 28 + clen:pos + 28 + clen + dlen]))
    pos += 28 + clen + dlen
for k in range(9000):
    ts = events[random.randrange(len(events))][0]
    junk = bytes(random.randrange(256) for _ in range(random.randrange(0, 80)))
    events.append((ts, [b"INS", b"POD", b"DETECTIONS"][k % 3], junk))
events.sort(key=lambda e: e[0])
with open(sys.argv[2], "wb") as f:
    for i, (ts, ch, payload) in enumerate(events):
        f.write(struct.pack(">IqqII", 0xEDA1DA01, i, ts, len(ch), len(payload)) + ch + payload)
PY
rc=$(run flood --lcm-log "$w/flood.lcmlog")
check "LCM garbage flood: exit 0, 3000 INVALID_INPUT rows, every real detection OK" bash -c "test $rc -eq 0 && test \$(cut -d, -f6 '$w/flood/results.csv' | grep -c '^INVALID_INPUT$') -eq 3000 && test \$(cut -d, -f6 '$w/flood/results.csv' | grep -c '^OK$') -eq \$(grep -vc '^stamp' '$w/sim/detections.csv')"
check "LCM garbage flood: rejected INS and pod events counted in the report" python3 -c "import json,sys; d=json.load(open('$w/flood/report.json'))['streams']; sys.exit(0 if d['ins_refused'] == 3000 and d['pod_refused'] == 3000 else 1)"

echo "test_faults: $failures failed"
exit $((failures > 0))
