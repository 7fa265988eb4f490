#!/usr/bin/env bash
# The files a rescue crew's tools read, end to end: tracks.cot.xml (each event valid by
# test/data/cot/event.xsd on its own and in the document, one per confirmed target),
# convert --cot (timed events, one per line, in time order, rate limited, the platform
# with its sensor), tracks.opendrift.geojson (loads in OGR, each Feature in the form
# OpenDrift's seed_from_geojson reads, the drift beside the seed), coverage.geojson and
# .kml (the area searched: OGR, RFC 7946 rings, areas that add up, the band), the cot: and
# coverage: keys checked.
# Usage: test_crew_tools.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
py() { /usr/bin/python3 -c "$@"; }
xsd=$src/test/data/cot/event.xsd

sed 's/^duration_s: 300/duration_s: 90/' "$src/config/scenarios/drifting_search.yaml" >"$w/drift.yaml"
"$seageo" simulate --scenario "$w/drift.yaml" --out "$w/sim" 2>/dev/null
csv_in=(--ins "$w/sim/ins.csv" --pod "$w/sim/pod.csv" --detections "$w/sim/detections.csv")
"$seageo" process --config "$w/sim/config.yaml" "${csv_in[@]}" --out "$w/p" --no-plots --quiet; rc=$?
check "process exits 0" test $rc -eq 0

# --- Cursor-on-Target -----------------------------------------------------------------
check "tracks.cot.xml is valid by the CoT event schema" xmllint --noout --schema "$xsd" "$w/p/tracks.cot.xml"
mkdir -p "$w/events"
py "
import re
lines = [l for l in open('$w/p/tracks.cot.xml') if l.startswith('<event ')]
for i, l in enumerate(lines):
    open('$w/events/%03d.xml' % i, 'w').write('<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n' + l)
"
check "each event of tracks.cot.xml is valid on its own" bash -c "xmllint --noout --schema '$xsd' '$w'/events/*.xml 2>/dev/null"
# The schema must refuse at least what MITRE's base event schema (Event-PUBLIC.xsd, CoT 2.0)
# refuses: one of its rules broken in each copy of an event.
mutate() {  # NAME SED-EXPRESSION: the first event with the expression applied must be refused
  sed -e "$2" "$w/events/000.xml" >"$w/events/bad.xml"
  check "the schema refuses an event with $1" bash -c "! cmp -s '$w/events/000.xml' '$w/events/bad.xml' &&
    ! xmllint --noout --schema '$xsd' '$w/events/bad.xml' 2>/dev/null"
}
mutate "version 1.9" 's/version="2.0"/version="1.9"/'
mutate "a type that is not dash-separated words" 's/ type="a-u-S"/ type="a--u-S"/'
mutate "a type with two options" 's/ type="a-u-S"/ type="a-u-S;x;y"/'
mutate "a how of a dangling dash" 's/ how="m-[ip]"/ how="m-"/'
mutate "no uid" 's/ uid="[^"]*"//'
mutate "a time that is no xs:dateTime" 's/ time="\([0-9-]*\)T/ time="\1 /'
mutate "no stale" 's/ stale="[^"]*"//'
mutate "latitude 91" 's/ lat="[^"]*"/ lat="91"/'
mutate "longitude -180.5" 's/ lon="[^"]*"/ lon="-180.5"/'
mutate "a height that is no number" 's/ hae="[^"]*"/ hae="sea"/'
mutate "no ce" 's/ ce="[^"]*"//'
mutate "no le" 's/ le="[^"]*"//'
mutate "no point" 's/<point [^>]*\/>//'
mutate "an attribute the schema does not know" 's/<event /<event colour="red" /'
rm -f "$w/events/bad.xml"
check "one event per confirmed target, uids unique, the same targets as tracks.csv" py "
import csv, re, sys
uids = re.findall(r'<event [^>]*uid=\"([^\"]+)\"', open('$w/p/tracks.cot.xml').read())
ids = {r['target_id'] for r in csv.DictReader(open('$w/p/tracks.csv'))}
sys.exit(0 if len(uids) == len(set(uids)) == len(ids) >= 4 and set(uids) == {'seageo.T' + i for i in ids} else 1)"
check "an event's point is its target's latest track row, ce from its covariance (68 % circle)" py "
import csv, math, re, sys
doc = open('$w/p/tracks.cot.xml').read()
rows = {}
for r in csv.DictReader(open('$w/p/tracks.csv')):
    rows[r['target_id']] = r  # the last row of each target
bad = 0
for e in re.findall(r'<event .*?</event>', doc):
    tid = re.search(r'uid=\"seageo.T(\d+)\"', e).group(1)
    p = dict(re.findall(r'(\w+)=\"([^\"]*)\"', re.search(r'<point [^>]*>', e).group(0)))
    r = rows[tid]
    se, sn = float(r['sigma_east_m']), float(r['sigma_north_m'])
    # The circle of a 2-D error holding 68.27 % lies between the 1-D sigma of the larger
    # axis and 1.52 times the rms of the two (the round case).
    lo, hi = max(se, sn), 1.516 * math.sqrt((se * se + sn * sn) / 2)
    # Tracks end with a row at or after their latest detection: within 50 m of it.
    d = math.hypot((float(p['lat']) - float(r['lat_deg'])) * 111e3, (float(p['lon']) - float(r['lon_deg'])) * 87e3)
    bad += not (lo * 0.8 <= float(p['ce']) <= hi * 1.2 and d < 50 and p['le'] == '0.5')
sys.exit(bad)"

"$seageo" convert --config "$w/sim/config.yaml" "${csv_in[@]}" --cot "$w/flight.cot" 2>"$w/convert.err"; rc=$?
check "convert --cot exits 0 and counts what it wrote" bash -c "test $rc -eq 0 && grep -q 'track events, [0-9]* platform events' '$w/convert.err'"
check "convert --cot: every line one event, all valid by the schema" bash -c "
  (echo '<events>'; cat '$w/flight.cot'; echo '</events>') >'$w/flight.xml' &&
  test \$(grep -c '^<event .*</event>\$' '$w/flight.cot') -eq \$(wc -l <'$w/flight.cot') &&
  xmllint --noout --schema '$xsd' '$w/flight.xml' 2>/dev/null"
check "convert --cot: in time order, at most one event per uid a second, the platform each second with its sensor" py "
import re, sys
from datetime import datetime
lines = open('$w/flight.cot').read().splitlines()
def t(l): return datetime.fromisoformat(re.search(r' time=\"([^\"]+)Z\"', l).group(1)).timestamp()
times = [t(l) for l in lines]
last, ok = {}, times == sorted(times)
for l, s in zip(lines, times):
    uid = re.search(r' uid=\"([^\"]+)\"', l).group(1)
    ok &= s - last.get(uid, -1e9) >= 1.0 - 1e-6
    last[uid] = s
platform = [l for l in lines if l.startswith('<event version=\"2.0\" uid=\"seageo\" ')]
ok &= len(platform) >= 85 and all('<sensor azimuth=' in l and ' range=\"' in l for l in platform)
ok &= len(lines) - len(platform) >= 4 * 60  # the targets, each second once confirmed
sys.exit(0 if ok else 1)"
printf 'cot: {platform_uid: HELO-7, callsign: RESCUE7, platform_type: a-f-A-M-H}\n' >"$w/cot.yaml"
"$seageo" process --config "$w/sim/config.yaml" --config "$w/cot.yaml" "${csv_in[@]}" --out "$w/p2" --no-plots --quiet
check "cot: keys name the platform and its tracks" bash -c "grep -q 'uid=\"HELO-7.T1\"' '$w/p2/tracks.cot.xml' &&
  grep -q 'callsign=\"RESCUE7 T1\"' '$w/p2/tracks.cot.xml' && grep -q 'link uid=\"HELO-7\" type=\"a-f-A-M-H\"' '$w/p2/tracks.cot.xml'"
for bad in 'platform_uid: "two words"' 'callsign: "<b>"' 'target_type: "a-u-S;x\"y"' 'target_type: a--S' 'min_interval_s: 0'; do
  printf 'cot: {%s}\n' "$bad" >"$w/bad.yaml"
  "$seageo" process --config "$w/bad.yaml" "${csv_in[@]}" --out "$w/bad" --no-plots --quiet 2>"$w/bad.err"; rc=$?
  check "cot: {$bad} refused, naming the key" bash -c "test $rc -eq 2 && grep -q 'cot\.' '$w/bad.err' && test ! -e '$w/bad/results.csv'"
done
printf 'tracking: {enabled: false}\n' >"$w/off.yaml"
"$seageo" convert --config "$w/off.yaml" "${csv_in[@]}" --cot "$w/off.cot" 2>"$w/off.err"; rc=$?
check "convert --cot with tracking off: a usage error, nothing written" bash -c "test $rc -eq 2 && test ! -e '$w/off.cot'"
"$seageo" convert "${csv_in[@]}" --cot "$w/sim/ins.csv" 2>"$w/over.err"; rc=$?
check "convert --cot onto an input is refused, the input kept" bash -c "test $rc -eq 2 && head -1 '$w/sim/ins.csv' | grep -q stamp"

# --- OpenDrift hand-off ---------------------------------------------------------------
check "tracks.opendrift.geojson loads in OGR (QGIS's reader) with a point per target" bash -c "
  ogrinfo -ro -al -so '$w/p/tracks.opendrift.geojson' >'$w/ogr.txt' 2>&1 &&
  grep -q 'Geometry: Point' '$w/ogr.txt' && grep -qE 'Feature Count: [4-9]' '$w/ogr.txt'"
check "each Feature is what seed_from_geojson takes: Point, time, and only seed_elements' keywords" py "
import json, sys
from datetime import datetime
doc = json.load(open('$w/p/tracks.opendrift.geojson'))
ok = doc['type'] == 'FeatureCollection' and len(doc['features']) >= 4
for f in doc['features']:
    p = f['properties']
    ok &= f['type'] == 'Feature' and f['geometry']['type'] == 'Point' and len(f['geometry']['coordinates']) == 2
    ok &= set(p) == {'time', 'number', 'radius', 'radius_type'} and p['radius_type'] == 'gaussian'
    datetime.fromisoformat(p['time'].replace('Z', '+00:00'))  # as OpenDrift parses it
    ok &= 0 < p['radius'] < 100 and p['number'] == 1000
    s = f['seageo']
    ok &= {'target_id', 'drift_east_mps', 'drift_north_mps', 'drift_sigma_east_mps', 'cep95_m'} <= set(s)
sys.exit(0 if ok else 1)"
check "the hand-off's drift is the track's (target 5 drifts north at 1 m/s)" py "
import json, sys
doc = json.load(open('$w/p/tracks.opendrift.geojson'))
fast = [f['seageo'] for f in doc['features'] if f['seageo']['drift_north_mps'] > 0.8]
sys.exit(0 if len(fast) == 1 and abs(fast[0]['drift_east_mps']) < 0.15 else 1)"

# --- the area searched --------------------------------------------------------------
check "coverage.geojson loads in OGR as multipolygons, an interval a minute and the flight" bash -c "
  ogrinfo -ro -al -so '$w/p/coverage.geojson' >'$w/ogr_cov.txt' 2>&1 &&
  grep -q 'Geometry: Multi Polygon' '$w/ogr_cov.txt' && grep -q 'Feature Count: 3' '$w/ogr_cov.txt'"
check "coverage rings follow RFC 7946; the intervals' new areas add up to the flight's, which the report gives" py "
import json, sys
doc = json.load(open('$w/p/coverage.geojson'))
rep = json.load(open('$w/p/report.json'))['coverage']
def twice(r): return sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(r, r[1:]))
ok = True
for f in doc['features']:
    for polygon in f['geometry']['coordinates']:
        for k, ring in enumerate(polygon):
            ok &= len(ring) >= 4 and ring[0] == ring[-1] and (twice(ring) > 0) == (k == 0)
flight = [f for f in doc['features'] if f['properties']['kind'] == 'flight'][0]['properties']
parts = sum(f['properties']['area_km2'] for f in doc['features'] if f['properties']['kind'] == 'interval')
ok &= abs(parts - flight['area_km2']) < 0.005 * flight['area_km2'] and flight['area_km2'] > 1.0
ok &= abs(rep['area_km2'] - flight['area_km2']) < 1e-9 and rep['detect_range_m'] == [0.0, 3000.0]
sys.exit(0 if ok else 1)"
check "coverage.kml is XML with a TimeSpan per interval" bash -c "xmllint --noout '$w/p/coverage.kml' &&
  test \$(grep -o '<TimeSpan>' '$w/p/coverage.kml' | wc -l) -eq 2"
check "the report says the area searched" grep -qE '^[0-9.]+ km² of sea seen within 0–3000 m ground range' "$w/p/report.md"
printf 'coverage: {detect_range_m: [0, 1500]}\n' >"$w/near.yaml"
"$seageo" process --config "$w/sim/config.yaml" --config "$w/near.yaml" "${csv_in[@]}" --out "$w/near" --no-plots --quiet
check "a shorter detection range searches less sea" py "
import json, sys
a = json.load(open('$w/p/report.json'))['coverage']['area_km2']
b = json.load(open('$w/near/report.json'))['coverage']['area_km2']
sys.exit(0 if 0 < b < a else 1)"
printf 'coverage: {enabled: false}\n' >"$w/nocov.yaml"
"$seageo" process --config "$w/sim/config.yaml" --config "$w/nocov.yaml" "${csv_in[@]}" --out "$w/nocov" --no-plots --quiet
check "coverage off: no coverage files, report.json says null" bash -c "test ! -e '$w/nocov/coverage.geojson' &&
  grep -q '\"coverage\": null' '$w/nocov/report.json'"
printf 'coverage: {sample_s: 1e-9}\n' >"$w/tiny.yaml"
"$seageo" process --config "$w/tiny.yaml" "${csv_in[@]}" --out "$w/tiny" --no-plots --quiet 2>"$w/tiny.err"; rc=$?
check "a footprint every nanosecond is refused (an hour would never end), naming the key" bash -c "test $rc -eq 2 &&
  grep -q 'coverage.sample_s' '$w/tiny.err'"
printf 'coverage: {detect_range_m: [3000, 100]}\n' >"$w/badband.yaml"
"$seageo" process --config "$w/badband.yaml" "${csv_in[@]}" --out "$w/badband" --no-plots --quiet 2>"$w/badband.err"; rc=$?
check "a band whose near range is beyond its far one is refused, naming the key" bash -c "test $rc -eq 2 &&
  grep -q 'coverage.detect_range_m' '$w/badband.err'"

echo "test_crew_tools: $failures failure(s)"
exit $((failures > 0))
