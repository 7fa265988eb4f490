#!/usr/bin/env bash
# seageo calibrate end to end: a simulated calibration pass with a known 0.5/−0.3/0.2°
# installation error is recovered from the log and from a points CSV, the written
# install.yaml applies with a second --config and improves process results, and bad
# input gets exit codes and messages.
# Usage: test_calibrate.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
yaml_install() {  # yaml_install FILE → "h p r"
  python3 -c "import re,sys; t=open('$1').read(); print(*[re.search(k+r': *([-0-9.e]+)', t).group(1) for k in ('heading_deg','pitch_deg','roll_deg')])"
}
"$seageo" simulate --scenario "$src/config/scenarios/calibration_pass.yaml" --out "$w/sim" 2>/dev/null
"$seageo" calibrate --config "$w/sim/config.yaml" --lcm-log "$w/sim/flight.lcmlog" --truth "$w/sim/truth.csv" \
  --out "$w/install.yaml" --write-points "$w/points.csv" --curve >"$w/report.md" 2>/dev/null; rc=$?
check "calibrate from a log exits 0" test $rc -eq 0
read -r h p r <<<"$(yaml_install "$w/install.yaml")"
# 0.01°: the bound asked of calibration without noise; with Table 2.1 noise over 7000 detections the
# estimate is within a few thousandths (1σ ≈ 0.001°).
check "installation recovered to 0.01 deg" python3 -c "import sys; sys.exit(0 if abs($h-180.5)<0.01 and abs($p+0.3)<0.01 and abs($r-0.2)<0.01 else 1)"
check "report has before/after and the points curve" bash -c "grep -q '| before |' '$w/report.md' && grep -q '| after |' '$w/report.md' && grep -q 'held-out RMS' '$w/report.md'"
check "yaml has install sigma and a calibration block" bash -c "grep -q 'sigma_deg: \[' '$w/install.yaml' && grep -q '^calibration:' '$w/install.yaml'"

"$seageo" calibrate --config "$w/sim/config.yaml" --points "$w/points.csv" --out "$w/install2.yaml" >/dev/null 2>&1; rc=$?
read -r h2 p2 r2 <<<"$(yaml_install "$w/install2.yaml")"
check "calibrate from the points CSV gives the same angles" python3 -c "import sys; sys.exit(0 if $rc==0 and abs($h-$h2)<1e-5 and abs($p-$p2)<1e-5 and abs($r-$r2)<1e-5 else 1)"

csv=(--ins "$w/sim/ins.csv" --pod "$w/sim/pod.csv" --detections "$w/sim/detections.csv" --truth "$w/sim/truth.csv" --no-plots --quiet)
"$seageo" process --config "$w/sim/config.yaml" "${csv[@]}" --out "$w/before"
"$seageo" process --config "$w/sim/config.yaml" --config "$w/install.yaml" "${csv[@]}" --out "$w/after"
check "applying install.yaml cuts the p95 error by more than half" python3 -c "
import json, sys
b = json.load(open('$w/before/report.json'))['overall']['error_m']['p95']
a = json.load(open('$w/after/report.json'))['overall']['error_m']['p95']
sys.exit(0 if a < 0.5 * b else 1)"

head -3 "$w/points.csv" | cut -d, -f1-13 >"$w/no_truth.csv"
"$seageo" calibrate --points "$w/no_truth.csv" --out "$w/x.yaml" >/dev/null 2>"$w/err"; rc=$?
check "points without truth columns: exit 1 naming the column" bash -c "test $rc -eq 1 && grep -q \"missing column 'truth_lat_deg'\" '$w/err'"
head -2 "$w/points.csv" >"$w/one.csv"
"$seageo" calibrate --points "$w/one.csv" --out "$w/x.yaml" >/dev/null 2>"$w/err"; rc=$?
check "a single point: exit 1 saying two are needed" bash -c "test $rc -eq 1 && grep -q 'at least 2' '$w/err'"
"$seageo" calibrate --points "$w/points.csv" --lcm-log "$w/sim/flight.lcmlog" --out "$w/x.yaml" >/dev/null 2>&1; rc=$?
check "points and logs together: exit 2" test $rc -eq 2
{ head -12 "$w/points.csv"; echo "broken,1,2,3"; } >"$w/broken.csv"
"$seageo" calibrate --points "$w/broken.csv" --out "$w/x.yaml" >/dev/null 2>"$w/err"; rc=$?
check "a malformed point is named and skipped" bash -c "test $rc -eq 0 && grep -q 'broken.csv:13' '$w/err'"
"$seageo" calibrate --points "$w/broken.csv" --out "$w/x.yaml" --on-error fail >/dev/null 2>&1; rc=$?
check "--on-error fail exits 1" test $rc -eq 1

echo "cli_calibrate: $failures failed"
test $failures -eq 0
