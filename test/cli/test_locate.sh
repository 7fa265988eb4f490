#!/usr/bin/env bash
# End-to-end checks of `seageo locate`: exit codes (0/1/2), every input row exactly
# once in the output, no NaN, errors that name file and line, JSON, AOP, truth.
# Usage: test_locate.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
work=$w
demo=$src/data/demo_observations.csv
data_rows=$(grep -vcE '^\s*(#|$)' "$demo"); data_rows=$((data_rows - 1))

"$seageo" locate --config "$src/config/ellipsoid.yaml" --input "$demo" --out "$work/r.csv" 2>"$work/err"; rc=$?
check "demo exits 0" test $rc -eq 0
check "one output row per input row" test "$(($(wc -l <"$work/r.csv") - 1))" -eq "$data_rows"
check "ids in input order" test "$(cut -d, -f1 "$work/r.csv" | tail -n +2 | tr '\n' ' ')" = \
  "$(grep -vE '^\s*(#|$)' "$demo" | tail -n +2 | cut -d, -f1 | tr '\n' ' ')"
check "worked example exact" grep -q '^worked_example,240.000,336.000,OK,38.925867637,121.682998956,' "$work/r.csv"
check "no NaN or inf in output" bash -c "! grep -qiE 'nan|inf' '$work/r.csv'"
check "statuses accounted" grep -q 'locate: 9 rows: OK 6, NO_INTERSECTION 1, NO_POSE 0, INVALID_INPUT 2' "$work/err"
check "malformed row named with file:line" grep -q 'demo_observations.csv:13: .*heading_deg' "$work/err"

"$seageo" locate --input "$demo" --json >"$work/r.json" 2>/dev/null; rc=$?
check "json exits 0" test $rc -eq 0
check "json one object per row" test "$(grep -c '^{.*}$' "$work/r.json")" -eq "$data_rows"
check "json carries the reason" grep -q '"detail":"focal length' "$work/r.json"

"$seageo" locate --config "$src/config/ellipsoid.yaml" --input "$demo" --model aop --quiet >"$work/aop.csv"; rc=$?
check "aop exits 0" test $rc -eq 0
check "aop differs from iesi" bash -c "! cmp -s '$work/aop.csv' '$work/r.csv'"

"$seageo" locate --input "$demo" --on-error fail >/dev/null 2>"$work/err"; rc=$?
check "--on-error fail exits 1" test $rc -eq 1
check "--on-error fail names the line" grep -q 'demo_observations.csv:13:' "$work/err"

printf 'camera:\n  widht: 640\n' >"$work/bad.yaml"
"$seageo" locate --config "$work/bad.yaml" --input "$demo" >/dev/null 2>"$work/err"; rc=$?
check "unknown config key exits 2" test $rc -eq 2
check "unknown config key named" grep -q "bad.yaml:2: key 'camera.widht'" "$work/err"

printf 'surface:\n  model: egm96\n' >"$work/egm.yaml"
printf 'surface:\n  offset_m: 1.5\n' >"$work/tide.yaml"
"$seageo" locate --config "$work/egm.yaml" --config "$work/tide.yaml" --input "$demo" --quiet >"$work/layered.csv"
check "layered configs apply both files" bash -c "grep '^worked_example,' '$work/layered.csv' | cut -d, -f7 | grep -qE '^1[01]\.'"

"$seageo" locate --input "$work/missing.csv" >/dev/null 2>"$work/err"; rc=$?
check "missing input exits 1" test $rc -eq 1
"$seageo" locate --config "$src/config/ellipsoid.yaml" --input <(cat "$demo") --quiet >"$work/pipe.csv"; rc=$?
check "input from a pipe" bash -c "test $rc -eq 0 && cmp -s '$work/pipe.csv' '$work/r.csv'"
: >"$work/empty.csv"
"$seageo" locate --input "$work/empty.csv" >/dev/null 2>"$work/err"; rc=$?
check "empty input exits 1 with a message" bash -c "test $rc -eq 1 && grep -q 'empty file' '$work/err'"
head -n 4 "$demo" | grep -v '^#' >"$work/header_only.csv"
"$seageo" locate --input "$work/header_only.csv" >"$work/h.csv" 2>/dev/null; rc=$?
check "header-only input exits 0 with header only" bash -c "test $rc -eq 0 && test \$(wc -l <'$work/h.csv') -eq 1"
sed 's/,pan_deg,/,pan,/' "$demo" >"$work/nopan.csv"
"$seageo" locate --input "$work/nopan.csv" >/dev/null 2>"$work/err"; rc=$?
check "missing column exits 1 naming it" bash -c "test $rc -eq 1 && grep -q \"missing column 'pan_deg'\" '$work/err'"

# Truncated last line (no newline, half a row) still appears, as INVALID_INPUT.
{ grep -v '^#' "$demo" | head -n 3; printf 'cut,38.86,121.64'; } >"$work/truncated.csv"
"$seageo" locate --input "$work/truncated.csv" --quiet >"$work/t.csv"; rc=$?
check "truncated file exits 0" test $rc -eq 0
check "truncated row reported INVALID_INPUT" grep -q '^cut,,,INVALID_INPUT' "$work/t.csv"

# Truth columns add error_m,rel_error; an empty truth leaves them empty.
{
  echo "id,ins_lat_deg,ins_lon_deg,ins_height_m,heading_deg,pitch_deg,roll_deg,pan_deg,tilt_deg,focal_mm,u_px,v_px,truth_lat_deg,truth_lon_deg,truth_height_m"
  echo "seed_printed,38.864295959,121.640563965,86.9,246.54,-0.22,2.09,36.88,1.82,50,240,336,38.92577726,121.68292988,0"
  echo "no_truth,38.864295959,121.640563965,86.9,246.54,-0.22,2.09,36.88,1.82,50,240,336,,,"
} >"$work/truth.csv"
"$seageo" locate --config "$src/config/ellipsoid.yaml" --input "$work/truth.csv" --quiet >"$work/tr.csv"; rc=$?
check "truth exits 0" test $rc -eq 0
check "truth adds error columns (before the laser range's)" bash -c "head -1 '$work/tr.csv' | grep -q ',cep95_m,error_m,rel_error,range_sea_height_m$'"
check "error vs the seed's printed answer is 11.7 m" bash -c "grep '^seed_printed,' '$work/tr.csv' | cut -d, -f13 | grep -qE '^11\.[67]'"
check "row without truth has empty error" grep -qE '^no_truth,.*,,$' "$work/tr.csv"

# One observation from options (on the ellipsoid, as docs/frames.md states it).
"$seageo" locate --config "$src/config/ellipsoid.yaml" --ins-lat-deg 38.864295959 --ins-lon-deg 121.640563965 --ins-height-m 86.9 --heading-deg 246.54 \
  --pitch-deg -0.22 --roll-deg 2.09 --pan-deg 36.88 --tilt-deg 1.82 --focal-mm 50 --u-px 240 --v-px 336 \
  >"$work/one.csv" 2>/dev/null; rc=$?
check "single observation exits 0" test $rc -eq 0
check "single observation exact" grep -q '^1,240.000,336.000,OK,38.925867637,121.682998956,' "$work/one.csv"
"$seageo" locate --ins-lat-deg 38.86 >/dev/null 2>"$work/err"; rc=$?
check "incomplete observation exits 2 naming options" bash -c "test $rc -eq 2 && grep -q -- '--focal-mm' '$work/err'"
"$seageo" locate --model flat --input "$demo" >/dev/null 2>&1; rc=$?
check "bad --model exits 2" test $rc -eq 2
"$seageo" >/dev/null 2>&1; rc=$?
check "no subcommand exits 2" test $rc -eq 2
"$seageo" locate --help >"$work/help" 2>&1; rc=$?
check "locate --help exits 0 and documents --input" bash -c "test $rc -eq 0 && grep -q -- '--input' '$work/help'"

echo "cli_locate: $failures failed"
test $failures -eq 0
