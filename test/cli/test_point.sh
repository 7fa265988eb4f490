#!/usr/bin/env bash
# End-to-end checks of `seageo point`: the pan and tilt it gives, put into `seageo
# locate` at the image centre, locate the position asked for (on the ellipsoid and on
# EGM96, with an MSL INS height, with an installation and a reversed pan sign); a point
# in the air is looked up at; a position beyond the horizon or out of range is refused
# with a status and exit 1; bad usage exits 2.
# Usage: test_point.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
work=$w

# One pose, one target; CSV columns of point: status,pan_deg,tilt_deg,...
pose=(--ins-lat-deg 38.90 --ins-lon-deg 121.60 --ins-height-m 300 --heading-deg 30 --pitch-deg 2 --roll-deg -1.5)
round_trip() {  # NAME CONFIG... -- LAT LON: point, then locate the image centre
  local name=$1; shift
  local configs=()
  while [ "$1" != "--" ]; do configs+=(--config "$1"); shift; done
  shift
  local lat=$1 lon=$2
  "$seageo" point "${configs[@]}" "${pose[@]}" --focal-mm 50 --lat-deg "$lat" --lon-deg "$lon" >"$work/p.csv"
  check "$name: point exits 0" test $? -eq 0
  local pan tilt
  pan=$(tail -n 1 "$work/p.csv" | cut -d, -f2); tilt=$(tail -n 1 "$work/p.csv" | cut -d, -f3)
  "$seageo" locate "${configs[@]}" "${pose[@]}" --pan-deg "$pan" --tilt-deg "$tilt" --focal-mm 50 \
    --u-px 320 --v-px 256 --quiet >"$work/l.csv"
  local got_lat got_lon
  got_lat=$(tail -n 1 "$work/l.csv" | cut -d, -f5); got_lon=$(tail -n 1 "$work/l.csv" | cut -d, -f6)
  # pan/tilt are printed to 1e-6°: at 5 km that is 0.09 mm; 1e-7° of latitude is 11 mm.
  check "$name: locate at the centre gives the position ($got_lat $got_lon)" \
    python3 -c "import sys; sys.exit(0 if abs($got_lat-$lat) < 1e-7 and abs($got_lon-$lon) < 1e-7 else 1)"
}
round_trip "ellipsoid" "$src/config/ellipsoid.yaml" -- 38.9200 121.6300
round_trip "ellipsoid, behind" "$src/config/ellipsoid.yaml" -- 38.8800 121.5800
round_trip "egm96 default" -- 38.9350 121.6100
printf 'ins:\n  height_reference: msl\ninstall: {heading_deg: 170, pitch_deg: 1.5, roll_deg: -0.7}\npod: {pan_positive: cw}\n' \
  >"$work/odd.yaml"
round_trip "msl height, installation, pan cw" "$work/odd.yaml" -- 38.9100 121.6500

"$seageo" point --config "$src/config/ellipsoid.yaml" "${pose[@]}" --focal-mm 50 --lat-deg 38.92 --lon-deg 121.63 \
  --height-m 5000 >"$work/up.csv" 2>"$work/up.err"
check "a point in the air (5000 m, an aircraft): exit 0" test $? -eq 0
check "... looked up at (negative depression), the centre there" \
  python3 -c "import csv,sys; r=list(csv.DictReader(open('$work/up.csv')))[0]; sys.exit(0 if r['status']=='OK' and float(r['depression_deg'])<0 and float(r['centre_error_m'])<0.01 else 1)"
"$seageo" point --config "$src/config/ellipsoid.yaml" "${pose[@]}" --focal-mm 50 --lat-deg 39.60 --lon-deg 121.60 \
  >"$work/far.csv" 2>/dev/null
check "a point beyond the horizon (78 km from 300 m): exit 1" test $? -eq 1
check "... NO_INTERSECTION, before the target" grep -q '^NO_INTERSECTION,.*before the target' "$work/far.csv"
"$seageo" point "${pose[@]}" --focal-mm 50 --lat-deg 95 --lon-deg 121 >"$work/bad.csv" 2>/dev/null
check "latitude 95: INVALID_INPUT, exit 1" bash -c "test $? -eq 1 && grep -q '^INVALID_INPUT' '$work/bad.csv'"
"$seageo" point "${pose[@]}" --lat-deg 38.92 --lon-deg 121.63 >/dev/null 2>&1
check "no focal length: usage, exit 2" test $? -eq 2
"$seageo" point --json "${pose[@]}" --focal-mm 50 --lat-deg 38.92 --lon-deg 121.63 >"$work/p.json"
check "json: one object with the angles" grep -q '^{"status":"OK","pan_deg":[-0-9.]*,"tilt_deg":' "$work/p.json"
check "no NaN anywhere" bash -c "! grep -qi 'nan' '$work'/*.csv '$work/p.json'"

echo "point: $failures failures"
[ "$failures" -eq 0 ]
