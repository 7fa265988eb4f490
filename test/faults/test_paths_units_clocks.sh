#!/usr/bin/env bash
# The field-fault classes of paths, units and clocks (docs/reliability.md): each case
# is made from one clean simulated flight and must end in a refusal that names what is
# wrong, or in results where nothing is confidently wrong and the report says why;
# never a command run from a name, never an input or a user's file destroyed.
# Usage: test_paths_units_clocks.sh SEAGEO SOURCE_DIR
set -u
seageo=$(readlink -f "$1")
src=$2
source "$src/test/cli/common.sh"
"$seageo" simulate --scenario "$src/test/data/short_flight.yaml" --out "$w/f" >/dev/null 2>&1
f=$w/f
config=$f/config.yaml
csv() { echo --ins "${1:-$f/ins.csv}" --pod "${2:-$f/pod.csv}" --detections "${3:-$f/detections.csv}"; }
run() {  # run OUT ARGS...: process, stderr to OUT.err; prints the exit code
  local out=$1; shift
  timeout 120 "$seageo" process --config "$config" --out "$out" --quiet "$@" 2>"$out.err" >/dev/null
  echo $?
}
loud() {  # as run, with the messages on stderr
  local out=$1; shift
  timeout 120 "$seageo" process --config "$config" --out "$out" --no-plots "$@" 2>"$out.err" >/dev/null
  echo $?
}
field() {  # field CSV STATUS...: how many rows have one of the statuses
  python3 -c "import csv,sys; print(sum(r['status'] in sys.argv[2:] for r in csv.DictReader(open(sys.argv[1]))))" "$@"
}
restamp() {  # restamp CSV OUT EXPR: CSV with every row's stamp (column 1) replaced by the awk EXPR
  awk -F, -v OFS=, "NR > 1 {\$1 = $3} {print}" "$1" >"$2"
}
near() {  # near RESULTS METRES: no OK row farther than METRES from its truth
  python3 -c "import csv,sys; e=[float(r['error_m']) for r in csv.DictReader(open(sys.argv[1])) if r['status']=='OK']; sys.exit(0 if not e or max(e) < float(sys.argv[2]) else 1)" "$@"
}
loud "$w/clean" $(csv) --truth "$f/truth.csv" >/dev/null
rows=$(($(wc -l <"$f/detections.csv") - 1))

# --- paths: never a shell, never an input, never someone else's file -----------------
out="$w/x'\$(touch PWNED)'"
rc=$(cd "$w" && run "$out" $(csv) --truth "$f/truth.csv")
check "an output folder named with a quote and \$(...): nothing run, the plots made" \
  bash -c "test $rc -eq 0 && test ! -e '$w/PWNED' && test -s \"\$1/map.png\"" _ "$out"
rc=$(run "$w/pilot's run" $(csv) --truth "$f/truth.csv")
check "an ordinary folder with an apostrophe keeps its plots" bash -c "test $rc -eq 0 && test -s \"$w/pilot's run/error_histogram.png\""
cp -r "$w/clean" "$w/d"
sum=$(sha256sum <"$w/d/tracks.csv")
rc=$(run "$w/d" $(csv) --truth "$w/d/tracks.csv" --no-plots)
check "process --truth D/tracks.csv --out D: exit 2 naming both, tracks.csv untouched" bash -c \
  "test $rc -eq 2 && grep -q -- '--out $w/d/tracks.csv is the input --truth $w/d/tracks.csv' '$w/d.err' && test \"\$(sha256sum <'$w/d/tracks.csv')\" = '$sum'"
ln -s "$w/d/tracks.csv" "$w/alias.csv"
rc=$(run "$w/d" $(csv) --truth "$w/alias.csv" --no-plots)
check "... also through a symbolic link to it" test "$rc" -eq 2
cp "$config" "$w/pod.yaml"
sum=$(sha256sum <"$w/pod.yaml")
"$seageo" calibrate --config "$w/pod.yaml" $(csv) --truth "$f/truth.csv" --out "$w/pod.yaml" >/dev/null 2>"$w/cal.err"; rc=$?
check "calibrate --config pod.yaml --out pod.yaml: exit 2, the configuration untouched" bash -c \
  "test $rc -eq 2 && grep -q 'is the input --config' '$w/cal.err' && test \"\$(sha256sum <'$w/pod.yaml')\" = '$sum'"
cp "$src/data/demo_observations.csv" "$w/obs.csv"
"$seageo" locate --input "$w/obs.csv" --out "$w/obs.csv" 2>"$w/loc.err" >/dev/null; rc=$?
check "locate --input obs.csv --out obs.csv: exit 2, the input untouched" bash -c \
  "test $rc -eq 2 && cmp -s '$w/obs.csv' '$src/data/demo_observations.csv'"
"$seageo" convert $(csv) --to-csv "$f" 2>"$w/conv.err" >/dev/null; rc=$?
check "convert --to-csv into the inputs' own folder: exit 2 naming --to-csv" bash -c "test $rc -eq 2 && grep -q -- '--to-csv $f/ins.csv is the input --ins' '$w/conv.err'"
mkdir -p "$w/mine" && echo "my chart" >"$w/mine/map.png" && echo "notes" >"$w/mine/report.md"
rc=$(run "$w/mine" $(csv) --no-plots)
check "a user's report.md where process would write its own: exit 2 naming it, kept" bash -c \
  "test $rc -eq 2 && grep -q 'report.md' '$w/mine.err' && grep -q 'no seageo-manifest.txt lists' '$w/mine.err' && test \"\$(cat '$w/mine/report.md')\" = notes"
rm "$w/mine/report.md"
rc=$(loud "$w/mine" $(csv))
check "a user's map.png in a --no-plots run: kept, and said" bash -c \
  "test $rc -eq 0 && test \"\$(cat '$w/mine/map.png')\" = 'my chart' && grep -q 'kept map.png' '$w/mine.err'"
rc=$(run "$w/mine" $(csv))
check "... the same folder with plots: exit 2, map.png kept" bash -c "test $rc -eq 2 && test \"\$(cat '$w/mine/map.png')\" = 'my chart'"
rc=$(run "$w/ours" $(csv) --truth "$f/truth.csv")
rc2=$(loud "$w/ours" $(csv))
check "our own earlier plots are removed by a later --no-plots run, and said" bash -c \
  "test $rc -eq 0 -a $rc2 -eq 0 && test ! -e '$w/ours/map.png' && grep -q 'removed from an earlier run.*map.png' '$w/ours.err'"
echo "../victim.txt" >>"$w/ours/seageo-manifest.txt" && echo "precious" >"$w/victim.txt"
rc=$(run "$w/ours" $(csv) --no-plots)
check "a manifest naming a file elsewhere (../victim.txt) touches nothing outside its folder" bash -c \
  "test $rc -eq 0 && test \"\$(cat '$w/victim.txt')\" = precious"
echo "a file" >"$w/plainfile"
rc=$(run "$w/plainfile" $(csv) --no-plots)
check "--out naming a file, not a folder: exit 2, the file untouched" bash -c "test $rc -eq 2 && test \"\$(cat '$w/plainfile')\" = 'a file'"
echo "old" >"$w/target.csv" && ln -s "$w/target.csv" "$w/link.csv"
"$seageo" locate --input "$src/data/demo_observations.csv" --out "$w/link.csv" --quiet
check "locate --out a symbolic link: the file it names is written, the link kept" bash -c \
  "test -L '$w/link.csv' && grep -q '^id,' '$w/target.csv'"
mkfifo "$w/fifo"
(cat "$w/fifo" >"$w/fifo.out" &) ; sleep 0.2
"$seageo" locate --input "$src/data/demo_observations.csv" --out "$w/fifo" --quiet
sleep 0.3
check "locate --out a named pipe: written into it (not renamed over it)" bash -c "test -p '$w/fifo' && grep -q '^id,' '$w/fifo.out'"

# --- values no camera can have, and patterns of the wrong unit -------------------------
printf '' >"$w/empty.yaml"
"$seageo" process --config "$w/empty.yaml" $(csv) --out "$w/e" --no-plots --quiet 2>"$w/empty.err"; rc=$?
check "an empty configuration: exit 2 naming the file" bash -c "test $rc -eq 2 && grep -q 'empty.yaml: the configuration is empty' '$w/empty.err'"
printf 'camera:\n  pixel_pitch_mm: [15, 15]\n' >"$w/um.yaml"
"$seageo" process --config "$config" --config "$w/um.yaml" $(csv) --out "$w/e" --no-plots --quiet 2>"$w/um.err"; rc=$?
check "pixel_pitch_mm: 15 (micrometres): exit 2 naming the key" bash -c "test $rc -eq 2 && grep -q \"um.yaml:2: key 'camera.pixel_pitch_mm'\" '$w/um.err'"
printf 'camera:\n  principal_point_px: [1280, 1024]\n' >"$w/pp.yaml"
"$seageo" process --config "$config" --config "$w/pp.yaml" $(csv) --out "$w/e" --no-plots --quiet 2>"$w/pp.err"; rc=$?
check "a principal point outside the image: exit 2 naming the key and the image size" bash -c \
  "test $rc -eq 2 && grep -q \"pp.yaml:2: key 'camera.principal_point_px'.*outside the 640x512 image\" '$w/pp.err'"
awk -F, -v OFS=, 'NR > 1 {$4 = sprintf("%.4f", $4 / 1000)} {print}' "$f/pod.csv" >"$w/pod_metres.csv"
rc=$(loud "$w/metres" $(csv "$f/ins.csv" "$w/pod_metres.csv"))
check "focal lengths in metres: every detection INVALID_INPUT with the reason, none located" bash -c \
  "test $rc -eq 0 && test $(field "$w/metres/results.csv" INVALID_INPUT) -eq $rows && grep -q 'focal length too short' '$w/metres/report.md'"
# Centimetres pass the field of view (a 5 mm lens is legal), not the lens's zoom range:
awk -F, -v OFS=, 'NR > 1 {$4 = sprintf("%.4f", $4 / 10)} {print}' "$f/pod.csv" >"$w/pod_cm.csv"
printf 'camera:\n  focal_range_mm: [25, 150]\n' >"$w/zoom.yaml"
rc=$(loud "$w/cm" --config "$w/zoom.yaml" $(csv "$f/ins.csv" "$w/pod_cm.csv"))
check "focal lengths in centimetres, the lens's range configured: every detection INVALID_INPUT naming the range" bash -c \
  "test $rc -eq 0 && test $(field "$w/cm/results.csv" INVALID_INPUT) -eq $rows && grep -q 'outside the lens.s range (camera.focal_range_mm)' '$w/cm/report.md'"
rc=$(loud "$w/zoom" --config "$w/zoom.yaml" $(csv) --truth "$f/truth.csv")
check "... millimetres within it: the clean run's results" bash -c "test $rc -eq 0 && cmp -s '$w/zoom/results.csv' '$w/clean/results.csv'"
printf 'camera:\n  focal_range_mm: [150, 25]\n' >"$w/zoom_bad.yaml"
"$seageo" process --config "$config" --config "$w/zoom_bad.yaml" $(csv) --out "$w/e" --no-plots --quiet 2>"$w/zoom_bad.err"; rc=$?
check "a lens range longest first: exit 2 naming the key" bash -c "test $rc -eq 2 && grep -q \"zoom_bad.yaml:2: key 'camera.focal_range_mm'\" '$w/zoom_bad.err'"
python3 - "$f/pod.csv" "$w/pod_rad.csv" <<'PY'
import math, sys
rows = open(sys.argv[1]).read().splitlines()
out = [rows[0]]
for k, r in enumerate(rows[1:]):  # a pod that slews (+-15 degrees), reporting radians
    f = r.split(",")
    pan = float(f[1]) + 15 * math.sin(k / 100.0)
    out.append(",".join([f[0], "%.8f" % math.radians(pan), "%.8f" % math.radians(float(f[2]))] + f[3:]))
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
rc=$(loud "$w/rad" $(csv "$f/ins.csv" "$w/pod_rad.csv"))
check "pod angles in radians: a warning naming pod_rad.csv and radians, on stderr and first in the report" bash -c \
  "test $rc -eq 0 && grep -q 'pod_rad.csv: pan and tilt never leave .*radians' '$w/rad.err' && grep -A3 '^## Warnings' '$w/rad/report.md' | grep -q radians"
awk -F, -v OFS=, 'NR > 1 {$4 = sprintf("%.6f", $4 / 640); $5 = sprintf("%.6f", $5 / 512)} {print}' "$f/detections.csv" >"$w/det_norm.csv"
rc=$(loud "$w/norm" $(csv "$f/ins.csv" "$f/pod.csv" "$w/det_norm.csv"))
check "pixels normalised to [0, 1]: a warning naming the file" bash -c "test $rc -eq 0 && grep -q 'det_norm.csv: every pixel .* inside \[0, 1\]' '$w/norm.err'"
awk -F, -v OFS=, 'NR > 1 {$4 = sprintf("%.6f", $4 / 2); $5 = sprintf("%.6f", $5 / 2)} {print}' "$f/detections.csv" >"$w/det_binned.csv"
rc=$(loud "$w/binned" $(csv "$f/ins.csv" "$f/pod.csv" "$w/det_binned.csv"))
check "pixels of a half-size (binned) image: a warning" bash -c "test $rc -eq 0 && grep -q 'top-left quarter' '$w/binned.err'"

# A heading written counter-clockwise (an ENU yaw, 90 - heading) on a flight that turns 95°:
sed 's/radius_m: 1500/radius_m: 300/' "$src/test/data/short_flight.yaml" >"$w/turn.yaml"
"$seageo" simulate --scenario "$w/turn.yaml" --out "$w/turn" >/dev/null 2>&1
awk -F, -v OFS=, 'NR > 1 {$5 = sprintf("%.8f", (450 - $5) % 360)} {print}' "$w/turn/ins.csv" >"$w/ins_yaw.csv"
for c in yaw clean; do
  ins=$w/ins_yaw.csv; [ $c = clean ] && ins=$w/turn/ins.csv
  timeout 120 "$seageo" process --config "$w/turn/config.yaml" --ins "$ins" --pod "$w/turn/pod.csv" \
    --detections "$w/turn/detections.csv" --out "$w/turn_$c" --no-plots 2>"$w/turn_$c.err" >/dev/null
  echo $? >"$w/turn_$c.rc"
done
check "an INS heading as an ENU yaw (90 - heading): a warning naming ins_yaw.csv, on stderr and first in the report" bash -c \
  "test \$(cat '$w/turn_yaw.rc') -eq 0 && grep -q 'ins_yaw.csv: the heading turns against the course over ground.*an ENU yaw' '$w/turn_yaw.err' && grep -A3 '^## Warnings' '$w/turn_yaw/report.md' | grep -q 'ENU yaw'"
check "... the same flight's true heading: no word of it" bash -c \
  "test \$(cat '$w/turn_clean.rc') -eq 0 && ! grep -q 'turns against' '$w/turn_clean.err' '$w/turn_clean/report.md'"

# --- clocks -------------------------------------------------------------------------------
t0=$(sed -n 2p "$f/ins.csv" | cut -d, -f1)
awk -F, -v OFS=, -v t="$(echo "$t0 + 10" | bc)" 'NR > 1 && $1 >= t {$1 = sprintf("%.6f", $1 - 4)} {print}' "$f/ins.csv" >"$w/ins_reboot.csv"
rc=$(loud "$w/reboot" $(csv "$w/ins_reboot.csv") --truth "$f/truth.csv")
check "an INS clock 4 s back from 10 s on: NO_POSE naming the jump, no OK row off" bash -c \
  "test $rc -eq 0 && $(declare -f near); near '$w/reboot/results.csv' 100 && grep -q 'ins_reboot.csv:[0-9]*' '$w/reboot/report.md' && grep -q 'clock went back' '$w/reboot.err'"
python3 - "$f/ins.csv" "$w/ins_two_drivers.csv" <<'PY'
import sys
rows = open(sys.argv[1]).read().splitlines()
out = [rows[0]]
for i, r in enumerate(rows[1:]):
    f = r.split(",")
    g = list(f)
    g[4] = "%.8f" % (float(f[4]) + 0.6)  # the other driver's heading, 0.6 degrees off
    out += [",".join(g), r] if i % 2 else [r, ",".join(g)]
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
rc=$(loud "$w/drivers" $(csv "$w/ins_two_drivers.csv") --truth "$f/truth.csv")
check "two INS drivers on one stream (every stamp twice, values apart): refused, nothing located off" bash -c \
  "test $rc -eq 0 && test $(field "$w/drivers/results.csv" OK) -eq 0 && grep -q 'two samples at one stamp disagree' '$w/drivers/report.md'"
awk -F, -v OFS=, -v t="$(echo "$t0 + 8" | bc)" 'NR > 1 && !done && $1 >= t {$1 = sprintf("%.6f", $1 + 3600); done = 1} {print}' "$f/ins.csv" >"$w/ins_ahead.csv"
rc=$(loud "$w/ahead" $(csv "$w/ins_ahead.csv") --truth "$f/truth.csv")
check "one INS stamp an hour ahead: a glitch, the rest of the flight located as before" bash -c \
  "test $rc -eq 0 && test $(field "$w/ahead/results.csv" OK) -ge $((rows - 10))"
restamp "$f/detections.csv" "$w/det_seconds.csv" 'sprintf("%.6f", int($1))'
rc=$(loud "$w/seconds" $(csv "$f/ins.csv" "$f/pod.csv" "$w/det_seconds.csv"))
check "detection stamps in whole seconds: INVALID_INPUT, the quantum named" bash -c \
  "test $rc -eq 0 && test $(field "$w/seconds/results.csv" OK) -lt 10 && grep -q 'stamps step by 1.000 s' '$w/seconds/report.md'"
restamp "$f/detections.csv" "$w/det_frozen.csv" '"1682906401.000000"'
rc=$(loud "$w/frozen" $(csv "$f/ins.csv" "$f/pod.csv" "$w/det_frozen.csv"))
check "one frozen stamp for every frame: every detection INVALID_INPUT" bash -c \
  "test $rc -eq 0 && test $(field "$w/frozen/results.csv" INVALID_INPUT) -eq $rows"
restamp "$f/detections.csv" "$w/det_ms.csv" 'sprintf("%.3f", $1 * 1000)'
rc=$(loud "$w/det_ms" $(csv "$f/ins.csv" "$f/pod.csv" "$w/det_ms.csv"))
check "detection stamps in milliseconds: every detection NO_POSE, the warning names milliseconds" bash -c \
  "test $rc -eq 0 && test $(field "$w/det_ms/results.csv" NO_POSE) -eq $rows && grep -q \"det_ms.csv: no detection's stamp .*: the detections' stamps in milliseconds\" '$w/det_ms.err' && grep -q 'in milliseconds' '$w/det_ms/report.md'"
restamp "$f/pod.csv" "$w/pod_ms.csv" 'sprintf("%.3f", $1 * 1000)'
rc=$(loud "$w/pod_ms" $(csv "$f/ins.csv" "$w/pod_ms.csv"))
check "pod stamps in milliseconds: done (the area searched not swept over the years between), named" bash -c \
  "test $rc -eq 0 && test $(field "$w/pod_ms/results.csv" NO_POSE) -eq $rows && grep -q \"pod_ms.csv: no pod sample's stamp .*: the pod's stamps in milliseconds\" '$w/pod_ms.err'"
restamp "$f/detections.csv" "$w/det_local.csv" 'sprintf("%.6f", $1 + 8 * 3600)'
rc=$(loud "$w/det_local" $(csv "$f/ins.csv" "$f/pod.csv" "$w/det_local.csv"))
check "detections on local time (UTC+8): every detection NO_POSE, 8 h named" bash -c \
  "test $rc -eq 0 && test $(field "$w/det_local/results.csv" NO_POSE) -eq $rows && grep -q '8 h ahead: one stream on local time' '$w/det_local.err'"
awk -F, -v OFS=, -v t="$(echo "$t0 + 8" | bc)" 'NR > 1 && $1 >= t {$1 = sprintf("%.6f", $1 + 619315200)} {print}' "$f/ins.csv" >"$w/ins_rollover.csv"
timeout 10 "$seageo" convert --config "$config" $(csv "$w/ins_rollover.csv") --cot "$w/rollover.cot" >/dev/null 2>"$w/rollover.err"
rc=$?
check "an INS 1024 weeks ahead from 8 s on (GPS week rollover): convert --cot done at once, the first 8 s's platform" bash -c \
  "test $rc -eq 0 && grep -q ' [1-9][0-9]* platform events' '$w/rollover.err' && test -s '$w/rollover.cot'"

# --- files joined, streams damaged, ids that do not last ---------------------------------
python3 - "$f/ins.csv" "$w/ins_joined.csv" "$w/ins_joined_short.csv" <<'PY'
import sys
rows = open(sys.argv[1]).read().splitlines()
mid, order = len(rows) // 2, [0, 1, 2, 3, 6, 5, 4]
header = rows[0].split(",")
second = [",".join(r.split(",")[i] for i in order) for r in rows[mid:]]
open(sys.argv[2], "w").write("\n".join(rows[:mid] + [",".join(header[i] for i in order)] + second) + "\n")
short = [",".join(r.split(",")[:6]) for r in rows[mid:]]
open(sys.argv[3], "w").write("\n".join(rows[:mid] + [",".join(header[:6])] + short) + "\n")
PY
rc=$(loud "$w/joined" $(csv "$w/ins_joined.csv"))
check "two INS exports joined with cat, the second in another column order: re-mapped, the same results" bash -c \
  "test $rc -eq 0 && cmp -s <(cut -d, -f1-14 '$w/joined/results.csv') <(cut -d, -f1-14 '$w/clean/results.csv') && grep -q 'a second header row' '$w/joined/report.md'"
rc=$(loud "$w/joined_short" $(csv "$w/ins_joined_short.csv"))
check "... the second without a column: exit 1 naming the line" bash -c "test $rc -eq 1 && grep -q \"ins_joined_short.csv:[0-9]*: a second header row without the column(s) 'roll_deg'\" '$w/joined_short.err'"
python3 - "$f/flight.ts" "$w/lost.ts" <<'PY'
import sys
from collections import Counter
data = open(sys.argv[1], "rb").read()
packets = [data[i:i + 188] for i in range(0, len(data) - 187, 188)]
pid = lambda p: ((p[1] & 0x1F) << 8) | p[2]
klv = Counter(pid(p) for p in packets).most_common(1)[0][0]
drop = {i for n, i in enumerate(i for i, p in enumerate(packets) if pid(p) == klv) if n % 40 == 20}
open(sys.argv[2], "wb").write(b"".join(p for i, p in enumerate(packets) if i not in drop))
PY
rc=$(loud "$w/lost" --klv "$w/lost.ts" --detections "$f/detections.csv")
check "a transport stream with lost packets: the gaps counted as damage" bash -c \
  "test $rc -eq 0 && grep -q 'damaged input' '$w/lost/report.md' && grep -q 'gaps in the KLV stream.s continuity counters' '$w/lost/report.md'"
awk -F, -v OFS=, 'NR > 1 {$3 = 5000 + NR} {print}' "$f/detections.csv" >"$w/det_newids.csv"
rc=$( (ulimit -v 1500000; loud "$w/newids" $(csv "$f/ins.csv" "$f/pod.csv" "$w/det_newids.csv")) )
check "a new id for every detection (association by position): the clean run's tracks, every detection located" bash -c \
  "test $rc -eq 0 && cmp -s <(cut -d, -f1-14 '$w/newids/tracks.csv') <(cut -d, -f1-14 '$w/clean/tracks.csv') && test $(field "$w/newids/results.csv" OK) -eq $rows"
printf 'tracking: {association: detector_id}\n' >"$w/by_id.yaml"
rc=$( (ulimit -v 1500000; loud "$w/newids_by_id" --config "$w/by_id.yaml" $(csv "$f/ins.csv" "$f/pod.csv" "$w/det_newids.csv")) )
check "... by the detector's ids: no track confirmed, said, outputs small, every detection located" bash -c \
  "test $rc -eq 0 && grep -q 'do not last from image to image' '$w/newids_by_id/report.md' && test \$(du -k '$w/newids_by_id/tracks.csv' | cut -f1) -lt 8 && test $(field "$w/newids_by_id/results.csv" OK) -eq $rows"

echo "test_paths_units_clocks: $failures failed"
exit $((failures > 0))
