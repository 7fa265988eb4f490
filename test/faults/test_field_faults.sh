#!/usr/bin/env bash
# `seageo` under the faults field logs bring. The corpus is made by
# make_faults.py from a clean simulated flight; each case ends in a clear error, or in
# results where every detection appears once, no OK result is far off, and the report
# says what was refused, repaired or lost. Outputs appear only when complete.
# Usage: test_field_faults.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$src/test/cli/common.sh"
here=$(dirname "$0")

"$seageo" simulate --scenario "$src/test/data/short_flight.yaml" --out "$w/clean" >/dev/null 2>&1
/usr/bin/python3 "$here/make_faults.py" "$w/clean" "$w/c" || { echo "FAIL make_faults.py"; exit 1; }
config=$w/clean/config.yaml
detections=$(($(wc -l <"$w/clean/detections.csv") - 1))

run() {  # run NAME ARGS...: process into $w/out/NAME; exit code on stdout, stderr in $w/out/NAME.err
  local name=$1; shift
  mkdir -p "$w/out"
  timeout 120 "$seageo" process --config "$config" --out "$w/out/$name" --no-plots "$@" 2>"$w/out/$name.err"
  echo $?
}
csv() { echo --ins "$1/ins.csv" --pod "$1/pod.csv" --detections "$1/detections.csv"; }
results() { echo "$w/out/$1/results.csv"; }
# accounted RESULTS N: N data rows, no NaN, no byte outside printable ASCII.
accounted() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
rows = data.decode("ascii").splitlines()[1:]
assert len(rows) == int(sys.argv[2]), f"{len(rows)} rows for {sys.argv[2]} detections"
assert all(0x20 <= b < 0x7F or b == 0x0A for b in data), "a byte that is not printable ASCII"
assert b"nan" not in data.lower() and b"inf" not in data.lower()
PY
}
# near_truth RESULTS METRES: every OK row within METRES of its truth (the clean flight's
# largest error is ~60 m), and at least one NO_POSE.
near_truth() {
  /usr/bin/python3 - "$1" "$2" "${3:-1}" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
worst = max(float(r["error_m"]) for r in rows if r["status"] == "OK")
no_pose = sum(r["status"] == "NO_POSE" for r in rows)
assert worst < float(sys.argv[2]), f"an OK result {worst:.0f} m from its truth"
assert no_pose >= int(sys.argv[3]), f"{no_pose} NO_POSE"
PY
}
refused() {  # refused REPORT_JSON STREAM COUNT REASON
  /usr/bin/python3 -c "import json,sys; s=json.load(open('$1'))['streams']; sys.exit(0 if s['$2_refused'] == $3 and s['$2_refused_reasons'].get('$4') == $3 else 1)"
}

# --- 1. out-of-range samples --------------------------------------------------------
for c in "ins_lat_91:ins:INS latitude not a number in [-90, 90]" "ins_lon_400:ins:INS longitude not a number in [-180, 360]" \
         "ins_pitch_95:ins:INS pitch not a number in [-90, 90]" "pod_focal_zero:pod:focal length not a number in (0, 10000] mm"; do
  name=${c%%:*}; rest=${c#*:}; stream=${rest%%:*}; reason=${rest#*:}
  rc=$(run "$name" $(csv "$w/c/$name") --truth "$w/c/$name/truth.csv")
  check "$name: exit 0, every detection once" bash -c "$(declare -f accounted); test $rc -eq 0 && accounted '$(results "$name")' $detections"
  check "$name: no OK result far off, the images that needed it NO_POSE" bash -c "$(declare -f near_truth); near_truth '$(results "$name")' 200"
  check "$name: refused once with its reason in report.json" refused "$w/out/$name/report.json" "$stream" 1 "$reason"
  check "$name: the file and line on stderr" grep -q "$stream.csv:[0-9]*: .*(sample refused)" "$w/out/$name.err"
  check "$name: the NO_POSE reason in report.md" grep -qF "NO_POSE: a sample needed at this time was refused: $reason" "$w/out/$name/report.md"
done

# --- 2. text that is not quite our CSV ---------------------------------------------
run clean_csv $(csv "$w/clean") --truth "$w/clean/truth.csv" >/dev/null
rc=$(run truth_bom $(csv "$w/c/truth_bom") --truth "$w/c/truth_bom/truth.csv")
check "truth with a byte-order mark: the same report as without" bash -c "test $rc -eq 0 && diff <(grep -v '^Inputs' '$w/out/truth_bom/report.md') <(grep -v '^Inputs' '$w/out/clean_csv/report.md') >/dev/null"
rc=$(run truth_no_stamp $(csv "$w/c/truth_no_stamp") --truth "$w/c/truth_no_stamp/truth.csv")
check "several truth rows for a target without stamps: exit 1 naming it" bash -c "test $rc -eq 1 && grep -q \"truth.csv:[0-9]*: a second row for target 2\" '$w/out/truth_no_stamp.err'"
for c in "ins_semicolons:separated by ';'" "ins_tabs:separated by tabs" "ins_upper_case:lower case"; do
  name=${c%%:*}; hint=${c#*:}
  rc=$(run "$name" $(csv "$w/c/$name"))
  check "$name: exit 1 naming the columns found and why" bash -c "test $rc -eq 1 && grep -q \"missing column 'stamp' (the header has\" '$w/out/$name.err' && grep -q \"$hint\" '$w/out/$name.err'"
done
rc=$(run quoted $(csv "$w/c/detections_quoted"))
check "a quote never closed: exit 0, that row INVALID_INPUT, every other row written" bash -c "$(declare -f accounted); test $rc -eq 0 && accounted '$(results quoted)' $detections && test \$(grep -c ',INVALID_INPUT,' '$(results quoted)') -eq 1"
run clean_no_truth $(csv "$w/clean") >/dev/null
rc=$(run label_quoted $(csv "$w/c/detections_label_quoted"))
check "every field quoted, a label with commas and quotes: the same results as the plain file" bash -c "test $rc -eq 0 && cmp -s '$(results label_quoted)' '$(results clean_no_truth)'"
rc=$(run quoted_fail $(csv "$w/c/detections_quoted") --on-error fail)
check "--on-error fail: exit 1 and no results at all" bash -c "test $rc -eq 1 && ! ls '$w/out/quoted_fail'/*.csv >/dev/null 2>&1"
"$seageo" locate --input "$src/data/demo_observations.csv" --on-error fail --out "$w/out/locate_fail.csv" 2>/dev/null
check "locate --on-error fail: no output file" test ! -e "$w/out/locate_fail.csv"
tail_rows=$(/usr/bin/python3 -c "
import sys
lines = open('$w/c/detections_binary_tail/detections.csv', 'rb').read().split(b'\n')[1:]
print(sum(1 for l in lines if l.strip(b' \t\r') and not l.strip(b' \t\r').startswith(b'#')))")
rc=$(run binary_tail $(csv "$w/c/detections_binary_tail"))
check "a binary tail (power cut): exit 0, every line a row, nothing binary copied out" bash -c "$(declare -f accounted); test $rc -eq 0 && accounted '$(results binary_tail)' $tail_rows"

# --- 3. stream names ------------------------------------------------------------------
run clean_bag --bag "$w/clean/flight.bag" >/dev/null
run clean_lcm --lcm-log "$w/clean/flight.lcmlog" >/dev/null
rc=$(run bag_namespaced --bag "$w/c/bag_namespaced/flight.bag")
check "a bag of our launch files' topics (/seageo/…): found by type, same results" bash -c "test $rc -eq 0 && cmp -s '$(results bag_namespaced)' '$(results clean_bag)' && grep -q 'INS from /seageo/ins' '$w/out/bag_namespaced.err'"
rc=$(run bag_topics --bag "$w/c/bag_namespaced/flight.bag" --ins-topic /seageo/ins --pod-topic /seageo/pod --detections-topic /seageo/detections)
check "... and by --ins-topic/--pod-topic/--detections-topic" bash -c "test $rc -eq 0 && cmp -s '$(results bag_topics)' '$(results clean_bag)'"
rc=$(run bag_wrong_topic --bag "$w/c/bag_namespaced/flight.bag" --ins-topic /ins)
check "a topic that is not in the bag: exit 1 listing what is" bash -c "test $rc -eq 1 && grep -q \"no topic '/ins'\" '$w/out/bag_wrong_topic.err' && grep -q '/seageo/pod' '$w/out/bag_wrong_topic.err'"
rc=$(run lcm_lower --lcm-log "$w/c/lcm_lower_case/flight.lcmlog")
check "an LCM log with lower-case channels: found by type, same results" bash -c "test $rc -eq 0 && cmp -s '$(results lcm_lower)' '$(results clean_lcm)' && grep -q \"INS from 'ins'\" '$w/out/lcm_lower.err'"
rc=$(run lcm_wrong_channel --lcm-log "$w/c/lcm_lower_case/flight.lcmlog" --detections-channel DETECTIONS)
check "--detections-channel not in the log: exit 1 naming the channels" bash -c "test $rc -eq 1 && grep -q \"'detections'\" '$w/out/lcm_wrong_channel.err'"
gzip -c "$w/clean/flight.lcmlog" >"$w/flight.lcmlog.gz"
for c in "flight.bag:a rosbag" "ins.csv:text" "../flight.lcmlog.gz:gzip"; do
  file=$w/clean/${c%%:*}; what=${c#*:}
  rc=$(run not_lcm --lcm-log "$file")
  check "$(basename "$file") as --lcm-log: exit 1, it says what it is" bash -c "test $rc -eq 1 && grep -q 'not an LCM log: it is $what' '$w/out/not_lcm.err'"
done
rc=$(run not_bag --bag "$w/clean/ins.csv")
check "a CSV as --bag: exit 1" bash -c "test $rc -eq 1 && grep -q 'not a rosbag' '$w/out/not_bag.err'"

# --- 4. LCM logs with damage -----------------------------------------------------------
for name in lcm_flipped_sync lcm_huge_length; do
  rc=$(run "$name" --lcm-log "$w/c/$name/flight.lcmlog" --truth "$w/c/$name/truth.csv")
  check "$name: exit 0 (no crash), all but one image's detections read, the damage reported" bash -c "test $rc -eq 0 && test \$(( \$(wc -l <'$(results "$name")') - 1 )) -ge $((detections - 5)) && python3 -c \"import json,sys; d=json.load(open('$w/out/$name/report.json'))['streams']['damage']; sys.exit(0 if d['resyncs'] == 1 and d['lost_events'] == 1 else 1)\" && grep -q 'damaged input' '$w/out/$name/report.md'"
done
rc=$(run lcm_cut --lcm-log "$w/c/lcm_cut/flight.lcmlog")
check "an LCM log cut in its last events: exit 0, the cut reported" bash -c "test $rc -eq 0 && grep -q 'cut short' '$w/out/lcm_cut/report.md' && grep -q 'cut short' '$w/out/lcm_cut.err'"
rc=$(run lcm_lat_91 --lcm-log "$w/c/lcm_ins_lat_91/flight.lcmlog" --truth "$w/c/lcm_ins_lat_91/truth.csv")
check "an LCM INS event at latitude 91: refused, no OK result far off" bash -c "$(declare -f near_truth refused); test $rc -eq 0 && near_truth '$(results lcm_lat_91)' 200 && refused '$w/out/lcm_lat_91/report.json' ins 1 'INS latitude not a number in [-90, 90]'"

# --- 5. bags ----------------------------------------------------------------------------------
rc=$( (ulimit -v 3000000; run bag_huge --bag "$w/c/bag_huge_array/flight.bag") )
check "a DetectionArray claiming 10^9 detections: no allocation from it, one INVALID_INPUT row" bash -c "test $rc -eq 0 && test \$(grep -c ',INVALID_INPUT,' '$(results bag_huge)') -eq 1 && grep -q 'declares more array elements' '$w/out/bag_huge/report.md'"
rc=$(run bag_lat_91 --bag "$w/c/bag_ins_lat_91/flight.bag" --truth "$w/c/bag_ins_lat_91/truth.csv")
check "a bag INS message at latitude 91: refused, no OK result far off" bash -c "$(declare -f near_truth refused); test $rc -eq 0 && near_truth '$(results bag_lat_91)' 200 && refused '$w/out/bag_lat_91/report.json' ins 1 'INS latitude not a number in [-90, 90]'"
rc=$(run bag_cut --bag "$w/c/bag_cut/flight.bag")
check "a bag cut short (no index): read front to back, said so" bash -c "test $rc -eq 0 && grep -q 'has no index' '$w/out/bag_cut/report.md' && test -s '$(results bag_cut)'"

# --- 6. outputs that appear only when complete -----------------------------------------------
"$seageo" simulate --scenario "$here/long_flight.yaml" --out "$w/long" >/dev/null 2>&1
long_rows=$(($(wc -l <"$w/long/detections.csv") - 1))
complete_or_absent() {  # DIR: no results.csv, or one with every row; never a partial file
  /usr/bin/python3 - "$1" "$long_rows" <<'PY'
import os, sys
d, n = sys.argv[1], int(sys.argv[2])
names = os.listdir(d) if os.path.isdir(d) else []
assert not [f for f in names if ".partial-" in f and not f.startswith(".")], names
p = os.path.join(d, "results.csv")
if os.path.exists(p):
    data = open(p, "rb").read()
    rows = data.count(b"\n") - 1
    assert data.endswith(b"\n") and rows == n, f"results.csv with {rows} of {n} rows"
PY
}
for signal in KILL INT TERM; do
  for delay in 0.05 0.15 0.3 0.6; do
    rm -rf "$w/killed"
    "$seageo" process --config "$w/long/config.yaml" $(csv "$w/long") --out "$w/killed" --no-plots --quiet &
    pid=$!
    sleep $delay
    kill -$signal $pid 2>/dev/null
    wait $pid 2>/dev/null
    check "SIG$signal after ${delay} s: no results.csv that looks complete and is not" complete_or_absent "$w/killed"
    if [ "$signal" != KILL ]; then
      check "SIG$signal after ${delay} s: no temporary file left" bash -c "! ls -a '$w/killed' 2>/dev/null | grep -q partial"
    fi
  done
done
"$seageo" process --config "$config" $(csv "$w/clean") --truth "$w/clean/truth.csv" --out "$w/rerun" --quiet
"$seageo" process --config "$config" $(csv "$w/clean") --out "$w/rerun" --no-plots --quiet
check "a run into an earlier run's directory leaves none of its files" bash -c "test ! -e '$w/rerun/map.png' && ! head -1 '$w/rerun/results.csv' | grep -q error_m"
(
  trap '' XFSZ
  ulimit -f 100  # 100 kB: results.csv does not fit, as on a full disk
  timeout 60 "$seageo" process --config "$w/long/config.yaml" $(csv "$w/long") --out "$w/full" --no-plots --quiet 2>"$w/full.err"
  echo $? >"$w/full.rc"
  timeout 60 "$seageo" convert $(csv "$w/long") --to-bag "$w/full.bag" 2>"$w/fullbag.err"
  echo $? >"$w/fullbag.rc"
)
check "a full disk: exit 1, the file and the reason named, no results.csv" bash -c "test \$(cat '$w/full.rc') -eq 1 && grep -q 'results.csv: write failed: File too large' '$w/full.err' && test ! -e '$w/full/results.csv'"
check "convert --to-bag on a full disk: exit 1 (no abort), no bag" bash -c "test \$(cat '$w/fullbag.rc') -eq 1 && grep -q 'full.bag: cannot write bag' '$w/fullbag.err' && test ! -e '$w/full.bag'"

# --- 7. configuration --------------------------------------------------------------------------
yaml_error() {  # yaml_error NAME TEXT EXPECT
  printf "$2" >"$w/$1.yaml"
  "$seageo" locate --config "$w/$1.yaml" --input "$src/data/demo_observations.csv" >/dev/null 2>"$w/$1.err"
  local rc=$?
  check "config $1: exit 2 naming file and line" bash -c "test $rc -eq 2 && grep -q \"$1.yaml:$3\" '$w/$1.err'"
}
yaml_error duplicate_key 'surface:\n  model: egm96\n  model: ellipsoid\n' "3: key 'surface.model': given twice (first at line 2)"
yaml_error duplicate_section 'surface:\n  model: egm96\ncamera:\n  width: 640\nsurface:\n  offset_m: 1\n' "5: key 'surface': given twice"
yaml_error second_document 'surface:\n  model: egm96\n---\nsurface:\n  model: ellipsoid\n' "[0-9]*: a second YAML document"
yaml_error quoted_true 'filter:\n  enabled: "true"\n' "2: key 'filter.enabled': expected true or false, got the quoted string"

# --- 8. honest answers at the edges ------------------------------------------------------------
"$seageo" locate --config "$src/config/ellipsoid.yaml" --model aop --ins-lat-deg 38.86 --ins-lon-deg 121.64 \
  --ins-height-m 100 --heading-deg 0 --pitch-deg 0 --roll-deg 0 --pan-deg 180 --tilt-deg -0.05 --focal-mm 50 \
  --u-px 320 --v-px 256 --json >"$w/aop.json" 2>/dev/null
check "AOP just below the horizon: NO_INTERSECTION, not a point thousands of km away" grep -q '"status":"NO_INTERSECTION","detail":"flat-earth intersection beyond the horizon"' "$w/aop.json"
"$seageo" calibrate --config "$config" $(csv "$w/clean") --truth "$w/clean/truth.csv" --out "$w/cal.yaml" --write-points "$w/pts.csv" >/dev/null 2>&1
(head -1 "$w/pts.csv"; for _ in $(seq 50); do sed -n 2p "$w/pts.csv"; done) >"$w/repeated.csv"
"$seageo" calibrate --config "$config" --points "$w/repeated.csv" --out "$w/rep.yaml" >/dev/null 2>"$w/rep.err"; rc=$?
check "calibrate on one point repeated 50 times: refused, nothing written" bash -c "test $rc -eq 1 && grep -q 'distinct surveyed observations' '$w/rep.err' && test ! -e '$w/rep.yaml'"
"$seageo" analyze montecarlo --heights=-10,100 --ranges 1000 --out "$w/mc" --no-plots >/dev/null 2>"$w/mc.err"; rc=$?
check "montecarlo with a negative height: exit 2" bash -c "test $rc -eq 2 && grep -q 'heights' '$w/mc.err'"
"$seageo" analyze montecarlo --heights 30 --ranges 2000,40000 --samples 50 --out "$w/mc" --no-plots >/dev/null 2>&1
check "montecarlo beyond the horizon: the cell marked, no percentages" grep -q '^40000,30,beyond the horizon,,' "$w/mc/montecarlo.csv"
printf 'duration_s: 3600\nrates: {ins_hz: 10000, pod_hz: 50, image_hz: 30}\n' >"$w/absurd.yaml"
timeout 20 "$seageo" simulate --scenario "$w/absurd.yaml" --out "$w/absurd" >/dev/null 2>"$w/absurd.err"; rc=$?
check "simulate asking for 36 M INS samples: exit 2 with the limit, at once" bash -c "test $rc -eq 2 && grep -q 'at most 20000000' '$w/absurd.err'"

# --- 9. memory and pipes -------------------------------------------------------------------
/usr/bin/python3 - "$w/long/detections.csv" "$w/baddet.csv" <<'PY'
import sys
rows = open(sys.argv[1]).read().splitlines()
out = [rows[0]] + [r.rsplit(",", 1)[0] + f",x{i}" for i, r in enumerate(rows[1:])]
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
"$seageo" process --config "$w/long/config.yaml" --ins "$w/long/ins.csv" --pod "$w/long/pod.csv" --detections "$w/baddet.csv" --out "$w/bad" --no-plots --quiet
check "$long_rows distinct bad values: the report's reasons stay one line" bash -c "test \$(grep -c 'INVALID_INPUT: ' '$w/bad/report.md') -eq 1 && test \$(stat -c %s '$w/bad/report.md') -lt 8000"
hangs=0
for i in 1 2 3 4 5 6; do
  rm -f "$w/p_ins" "$w/p_pod" "$w/p_det"; mkfifo "$w/p_ins" "$w/p_pod" "$w/p_det"
  cat "$w/clean/ins.csv" >"$w/p_ins" & cat "$w/clean/pod.csv" >"$w/p_pod" & cat "$w/clean/detections.csv" >"$w/p_det" &
  timeout 30 "$seageo" process --config "$config" --ins "$w/p_ins" --pod "$w/p_pod" --detections "$w/p_det" --out "$w/piped" --no-plots --quiet || hangs=$((hangs + 1))
  wait
done
check "named pipes as inputs: opened once, 6 runs of 6 complete" test $hangs -eq 0
"$seageo" process --config "$config" $(csv "$w/clean") --out "$w/files" --no-plots --quiet
check "named pipes: the same results as the files" cmp -s "$w/piped/results.csv" "$w/files/results.csv"

echo "test_field_faults: $failures failed"
exit $((failures > 0))
