#!/usr/bin/env bash
# Tracks end to end: tracks.csv to its contract, the same tracks from CSV,
# LCM log and bag, the report beginning with where each target is now (with and
# without truth), the tracks better than single detections on drifting targets, the
# maps' tracks with their times, GPX and NMEA a SAR desk can load, tracking off. The
# tracks are by the simulated detector's ids (the targets' own), so that each check can
# name its target; test_association.sh has association by position.
# Usage: test_tracks.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
py() { /usr/bin/python3 -c "$@"; }

# The drifting search, shortened to 150 s.
sed 's/^duration_s: 300/duration_s: 150/' "$src/config/scenarios/drifting_search.yaml" >"$w/drift.yaml"
"$seageo" simulate --scenario "$w/drift.yaml" --out "$w/sim" 2>/dev/null
csv_in=(--ins "$w/sim/ins.csv" --pod "$w/sim/pod.csv" --detections "$w/sim/detections.csv")
printf 'tracking: {association: detector_id}\n' >"$w/by_id.yaml"
run() { "$seageo" process --config "$w/sim/config.yaml" --config "$w/by_id.yaml" --no-plots --quiet "$@"; }

run "${csv_in[@]}" --truth "$w/sim/truth.csv" --out "$w/t"; rc=$?
check "process with tracks exits 0" test $rc -eq 0
header="stamp,target_id,lat_deg,lon_deg,vel_east_mps,vel_north_mps,speed_mps,course_deg,sigma_east_m,sigma_north_m,corr_east_north,cep95_m,detections,rejected"
check "tracks.csv header is the contract (+ truth errors)" \
  test "$(head -1 "$w/t/tracks.csv")" = "$header,error_m,vel_error_mps,nees,average_error_m"
# One row per second per target: five targets seen from the first second to 150 s.
check "a row per second for each of the five targets" py "
import csv, collections, sys
rows = list(csv.DictReader(open('$w/t/tracks.csv')))
per = collections.Counter(r['target_id'] for r in rows)
stamps = sorted({float(r['stamp']) for r in rows})
steps = {round(b - a, 6) for a, b in zip(stamps, stamps[1:])}
sys.exit(0 if sorted(per) == ['1','2','3','4','5'] and min(per.values()) >= 148 and steps == {1.0} else 1)"
check "no NaN or empty field in tracks.csv" bash -c "! grep -qiE 'nan|inf|,,' '$w/t/tracks.csv'"
check "report.md begins with the Targets" bash -c "grep -m1 '^## ' '$w/t/report.md' | grep -qx '## Targets'"
check "Targets show degrees-decimal-minutes and the last fix in UTC" \
  bash -c "grep -qE '^\| 5 \| 38\.[0-9]{6} \| 121\.[0-9]{6} \| 38° 51\.[0-9]{4}. N \| 121° 38\.[0-9]{4}. E \| 2023-05-01T03:02:30\.0Z' '$w/t/report.md'"
# Drift truth: target 5 drifts north at 1 m/s, target 1 is static.
check "drift of target 5 within 0.15 m/s of its 1 m/s north, course within 10°" py "
import json, sys
d = {t['target_id']: t for t in json.load(open('$w/t/report.json'))['tracks']['latest']}
t5 = d[5]
ok = abs(t5['vel_north_mps'] - 1.0) < 0.15 and abs(t5['vel_east_mps']) < 0.15 and min(t5['course_deg'], 360 - t5['course_deg']) < 10
sys.exit(0 if ok and len(d) == 5 else 1)"
check "tracks after 30 s beat single detections (p95) and the plain average" py "
import json, sys
a = json.load(open('$w/t/report.json'))['tracks']['accuracy']
b30 = [b for b in a['by_age'] if b['from_s'] == 30][0]
sys.exit(0 if b30['track_p95_m'] < 0.75 * a['single_detection_p95_m'] and b30['track_p95_m'] < b30['average_p95_m'] else 1)"
check "drift RMS after 60 s under 0.15 m/s" py "
import json, sys
a = json.load(open('$w/t/report.json'))['tracks']['accuracy']
sys.exit(0 if 0 < a['velocity_rms_mps'] < 0.15 else 1)"

run --lcm-log "$w/sim/flight.lcmlog" --truth "$w/sim/truth.csv" --out "$w/l"
run --bag "$w/sim/flight.bag" --truth "$w/sim/truth.csv" --out "$w/b"
check "LCM log and bag give the same tracks.csv" bash -c "cmp -s '$w/t/tracks.csv' '$w/l/tracks.csv' && cmp -s '$w/t/tracks.csv' '$w/b/tracks.csv'"

# Without truth: positions still, the errors' columns gone.
run "${csv_in[@]}" --out "$w/n"
check "without truth the header is the contract" test "$(head -1 "$w/n/tracks.csv")" = "$header"
check "without truth every target has a position" bash -c "test \$(grep -cE '^\| [1-5] \| 38\.[0-9]{6} \|' '$w/n/report.md') -eq 5"
check "without truth the tracks are the same" bash -c "cut -d, -f1-14 '$w/t/tracks.csv' | cmp -s - '$w/n/tracks.csv'"

check "tracks' GeoJSON and KML keep the GIS conventions (ellipse rings, times)" \
  python3 "$src/test/tools/check_gis.py" "$w/t/results.geojson" "$w/t/results.kml"
check "GeoJSON: a track with a time per point, the latest with its ellipse and drift arrow" py "
import json, sys
f = json.load(open('$w/n/results.geojson'))['features']
kinds = [x['properties']['kind'] for x in f]
tracks = [x for x in f if x['properties']['kind'] == 'track']
times_ok = all(len(t['properties']['coordTimes']) == len(t['geometry']['coordinates']) for t in tracks)
sys.exit(0 if len(tracks) == 5 and kinds.count('track_latest_ellipse95') == 5 and kinds.count('drift_arrow') == 5 and times_ok else 1)"
check "KML: gx:Track per target and TimeStamps (Google Earth's time slider)" py "
import sys, xml.etree.ElementTree as E
r = E.parse('$w/n/results.kml').getroot()
gx = '{http://www.google.com/kml/ext/2.2}'
k = '{http://www.opengis.net/kml/2.2}'
tracks = r.findall('.//' + gx + 'Track')
ok = len(tracks) == 5 and all(len(t.findall(k + 'when')) == len(t.findall(gx + 'coord')) > 100 for t in tracks)
sys.exit(0 if ok and len(r.findall('.//' + k + 'TimeStamp')) == 15 else 1)"
check "GPX 1.1: a waypoint and a timed track per target" py "
import sys, xml.etree.ElementTree as E
g = '{http://www.topografix.com/GPX/1/1}'
r = E.parse('$w/n/tracks.gpx').getroot()
pts = r.findall('.//' + g + 'trkpt')
ok = len(r.findall(g + 'wpt')) == 5 and len(r.findall(g + 'trk')) == 5 and all(p.find(g + 'time').text.endswith('Z') for p in pts)
sys.exit(0 if ok and len(pts) == sum(1 for _ in open('$w/n/tracks.csv')) - 1 else 1)"
check "NMEA: a TLL and a TTM per row, every checksum right" py "
import sys, functools
lines = open('$w/n/tracks.nmea', newline='').read().split('\r\n')[:-1]
def good(s):
    body, _, cs = s[1:].partition('*')
    return s[0] == '\$' and int(cs, 16) == functools.reduce(lambda a, c: a ^ ord(c), body, 0)
rows = sum(1 for _ in open('$w/n/tracks.csv')) - 1
tll = [l for l in lines if l.startswith('\$IITLL,')]
ttm = [l for l in lines if l.startswith('\$IITTM,')]
sys.exit(0 if all(map(good, lines)) and len(tll) == len(ttm) == rows else 1)"
check "NMEA TLL latitude is the track's (ddmm.mmmm, to 0.0001')" py "
import csv, sys
row = next(csv.DictReader(open('$w/n/tracks.csv')))
f = open('$w/n/tracks.nmea').readline().split(',')
lat = int(f[2][:2]) + float(f[2][2:]) / 60
sys.exit(0 if abs(lat - float(row['lat_deg'])) < 0.0001 / 60 + 1e-9 and f[3] == 'N' else 1)"

# Detections far out of time order: a second of them written 20 s after the rest. Older
# than the newest by more than max(1 s, reorder_s) is a clock going back (the rule live
# and offline): those are NO_POSE naming where, every other detection is located.
/usr/bin/python3 -c "
import csv
rows = list(csv.DictReader(open('$w/sim/detections.csv')))
late = [r for r in rows if 100.0 <= float(r['stamp']) - float(rows[0]['stamp']) < 101.0]
rest = [r for r in rows if r not in late]
w = csv.DictWriter(open('$w/late.csv', 'w', newline=''), fieldnames=list(rows[0].keys()), lineterminator='\n')
w.writeheader(); w.writerows(rest + late)  # one second of detections written 50 s after their time
"
"$seageo" process --config "$w/sim/config.yaml" --ins "$w/sim/ins.csv" --pod "$w/sim/pod.csv" --detections "$w/late.csv" \
  --out "$w/late" --no-plots --quiet
check "detections 20 s out of order: NO_POSE for the clock going back, named, the rest located" py "
import csv, json, sys
d = json.load(open('$w/late/report.json'))
rows = list(csv.DictReader(open('$w/late/results.csv')))
t0 = float(rows[0]['stamp'])
late = [r for r in rows[-200:] if 100.0 <= float(r['stamp']) - t0 < 101.0]
md = open('$w/late/report.md').read()
sys.exit(0 if len(late) > 100 and all(r['status'] == 'NO_POSE' for r in late) and 'the detection stamps went back' in md
         and 'late.csv:' in md and d['overall']['counts']['OK'] > 20000 else 1)"

# A row per detection used.
printf 'tracking: {output_interval_s: 0}\n' >"$w/every.yaml"
"$seageo" process --config "$w/sim/config.yaml" --config "$w/every.yaml" "${csv_in[@]}" --out "$w/e" --no-plots --quiet
check "output_interval_s 0: a row per detection used once the track is confirmed" py "
import csv, json, sys
rows = sum(1 for _ in open('$w/e/tracks.csv')) - 1
d = json.load(open('$w/e/report.json'))['tracks']['latest']
# (a track's first confirm_hits - 1 = 2 detections come before it is confirmed: no row)
sys.exit(0 if rows == sum(t['detections'] - 2 for t in d) > 1000 else 1)"

# Tracking off: no track files, none left from the earlier run in the same directory.
printf 'tracking: {enabled: false}\n' >"$w/off.yaml"
"$seageo" process --config "$w/sim/config.yaml" --config "$w/off.yaml" "${csv_in[@]}" --out "$w/n" --no-plots --quiet
check "tracking off: no tracks files, the report says so" \
  bash -c "test ! -e '$w/n/tracks.csv' -a ! -e '$w/n/tracks.gpx' -a ! -e '$w/n/tracks.nmea' && grep -q 'Tracking is off' '$w/n/report.md'"
printf 'tracking: {gate_probability: 1.5}\n' >"$w/bad.yaml"
"$seageo" process --config "$w/sim/config.yaml" --config "$w/bad.yaml" "${csv_in[@]}" --out "$w/x" --no-plots --quiet 2>"$w/err"; rc=$?
check "a gate probability out of range is refused, naming the key" bash -c "test $rc -eq 2 && grep -q 'gate_probability' '$w/err'"

echo "cli_tracks: $failures failed"
test $failures -eq 0
