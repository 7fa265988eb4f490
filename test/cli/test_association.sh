#!/usr/bin/env bash
# Association by position end to end: a detector whose ids mean nothing from one image
# to the next, with false alarms and missed detections, gives the targets' tracks with
# our ids; results.csv says which track each detection fed; CSV, LCM log and bag agree;
# ids may be absent; a detector gone wild is capped, every detection still located; the
# report scores the tracks against the truth of each detection.
# Usage: test_association.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
py() { /usr/bin/python3 -c "$@"; }

# The drifting search (five targets 50–100 m apart), 150 s, per-image ids, a false alarm
# every second image, 10 % of the targets' detections missed.
sed -e 's/^duration_s: 300/duration_s: 150/' "$src/config/scenarios/drifting_search.yaml" >"$w/s.yaml"
printf 'detector: {ids: per_image, clutter_per_image: 0.5, p_detect: 0.9}\n' >>"$w/s.yaml"
"$seageo" simulate --scenario "$w/s.yaml" --out "$w/sim" 2>/dev/null
f=$w/sim
csv_in=(--ins "$f/ins.csv" --pod "$f/pod.csv" --detections "$f/detections.csv")
truth=(--truth "$f/truth.csv" --truth-detections "$f/truth_detections.csv")
run() { "$seageo" process --config "$f/config.yaml" --no-plots --quiet "$@"; }

check "the simulator names each detection's object beside detections.csv, not in it" py "
import csv, sys
d = list(csv.DictReader(open('$f/detections.csv')))
t = list(csv.DictReader(open('$f/truth_detections.csv')))
clutter = sum(1 for r in t if not r['object_id'])
ids_per_frame = {}
for r in d: ids_per_frame.setdefault(r['frame'], []).append(int(r['target_id']))
dense = all(sorted(v) == list(range(len(v))) for v in ids_per_frame.values())
sys.exit(0 if len(d) == len(t) and list(d[0]) == ['stamp','frame','target_id','u_px','v_px'] and 1500 < clutter < 3000 and dense else 1)"

run "${csv_in[@]}" "${truth[@]}" --out "$w/p"; rc=$?
check "process exits 0" test $rc -eq 0
check "results.csv has track_id (then the laser range's column), tracks.csv ends with detector_id (the earlier columns where they were)" bash -c "
head -1 '$w/p/results.csv' | grep -q '^stamp,frame,target_id,u_px,v_px,status,.*,error_m,rel_error,track_id,range_sea_height_m$' &&
head -1 '$w/p/tracks.csv' | grep -q '^stamp,target_id,lat_deg,lon_deg,.*,average_error_m,detector_id$'"
check "every detection once, in input order" py "
import csv, sys
d = [(r['stamp'], r['frame'], r['target_id']) for r in csv.DictReader(open('$f/detections.csv'))]
r = [(x['stamp'][:len(x['stamp'])], x['frame'], x['target_id']) for x in csv.DictReader(open('$w/p/results.csv'))]
sys.exit(0 if len(d) == len(r) and [x[1:] for x in d] == [x[1:] for x in r] else 1)"
check "five confirmed tracks, ids 1-5, no clutter track, each target's detections fed one track" py "
import csv, json, sys, collections
obj = {(r['frame'], r['target_id']): r['object_id'] for r in csv.DictReader(open('$f/truth_detections.csv'))}
fed = collections.defaultdict(collections.Counter)
for r in csv.DictReader(open('$w/p/results.csv')):
    if r['track_id']: fed[r['track_id']][obj[(r['frame'], r['target_id'])]] += 1
latest = json.load(open('$w/p/report.json'))['tracks']['latest']
pure = all(max(c.values()) >= 0.99 * sum(c.values()) and c.most_common(1)[0][0] != '' for c in fed.values())
targets = {c.most_common(1)[0][0] for c in fed.values()}
sys.exit(0 if sorted(fed) == ['1','2','3','4','5'] and len(latest) == 5 and pure and targets == {'1','2','3','4','5'} else 1)"
check "the report scores the tracks: GOSPA under 20 m, no id switch, targets tracked within 5 s" py "
import json, sys
s = json.load(open('$w/p/report.json'))['tracks']['score']
sys.exit(0 if s['gospa_mean_m'] < 20 and s['id_switches'] == 0 and s['targets'] == 5 and s['targets_never_tracked'] == 0 and s['time_to_track_max_s'] <= 5 else 1)"
check "the report says what association did" bash -c "grep -q 'Association by position' '$w/p/report.md' && grep -q 'Tracking score' '$w/p/report.md'"
check "tracks with truth per detection: errors of the targets, not of the box numbers" py "
import json, sys
a = json.load(open('$w/p/report.json'))['tracks']['accuracy']
b30 = [b for b in a['by_age'] if b['from_s'] == 30][0]
sys.exit(0 if b30['track_p95_m'] < 0.75 * a['single_detection_p95_m'] else 1)"

run --lcm-log "$f/flight.lcmlog" "${truth[@]}" --out "$w/l"
run --bag "$f/flight.bag" "${truth[@]}" --out "$w/b"
check "CSV, LCM log and bag give the same tracks.csv and results.csv" bash -c "
cmp -s '$w/p/tracks.csv' '$w/l/tracks.csv' && cmp -s '$w/p/tracks.csv' '$w/b/tracks.csv' &&
cmp -s '$w/p/results.csv' '$w/l/results.csv' && cmp -s '$w/p/results.csv' '$w/b/results.csv'"

# No ids at all: the same tracks (association by position never used them).
py "
import csv
rows = list(csv.reader(open('$f/detections.csv')))
with open('$w/noid.csv', 'w') as out:
    out.write('stamp,frame,u_px,v_px\n')
    for r in rows[1:]: out.write(','.join([r[0], r[1], r[3], r[4]]) + '\n')"
run --ins "$f/ins.csv" --pod "$f/pod.csv" --detections "$w/noid.csv" --out "$w/n"; rc=$?
run "${csv_in[@]}" --out "$w/i"
check "without detector ids: exit 0, the same tracks, detector_id and target_id empty" bash -c "
test $rc -eq 0 && cut -d, -f1-14 '$w/n/tracks.csv' | cmp -s - <(cut -d, -f1-14 '$w/i/tracks.csv') &&
! cut -d, -f15 '$w/n/tracks.csv' | tail -n +2 | grep -q . && ! cut -d, -f3 '$w/n/results.csv' | tail -n +2 | grep -q ."
printf 'tracking: {association: detector_id}\n' >"$w/by_id.yaml"
run --config "$w/by_id.yaml" --ins "$f/ins.csv" --pod "$f/pod.csv" --detections "$w/noid.csv" --out "$w/d"
check "by detector id, detections without one are located, not tracked, and said" bash -c "
grep -q 'had no detector id and were not tracked' '$w/d/report.md' && test \$(grep -c ',OK,' '$w/d/results.csv') -gt 10000"

# A detector gone wild: 10,000 detections in one image.
py "
import csv
rows = list(csv.reader(open('$f/detections.csv')))
stamp, frame = rows[3000][0], rows[3000][1]
with open('$w/wild.csv', 'w') as out:
    out.write(','.join(rows[0]) + '\n')
    for i, r in enumerate(rows[1:]):
        out.write(','.join(r) + '\n')
        if i == 2999:
            for k in range(10000): out.write(f'{stamp},{frame},{100 + k},{(k % 640) + 0.5},{(k // 640) * 30 + 10.5}\n')"
run --ins "$f/ins.csv" --pod "$f/pod.csv" --detections "$w/wild.csv" --out "$w/w"; rc=$?
check "a wild image is capped and said; every detection still has its results row" py "
import csv, json, sys
a = json.load(open('$w/w/report.json'))['tracks']['association']
rows = sum(1 for _ in open('$w/w/results.csv')) - 1
det = sum(1 for _ in open('$w/wild.csv')) - 1
sys.exit(0 if $rc == 0 and rows == det and a['capped'] >= 9000 and a['capped_images'] == 1 else 1)"
check "the report names the cap" bash -c "grep -q 'beyond .tracking.max_detections_per_image.' '$w/w/report.md'"

# A detector gone wild for the whole flight: 1000 false alarms in every image, uniform over
# it. Tentative tracks merge; results.csv rows wait for their track's fate in memory, so a
# detection left naming a track merged away would hold every row after it to the end.
py "
import csv, random
random.seed(1)
images = sorted({(r['stamp'], r['frame']) for r in csv.DictReader(open('$f/detections.csv'))}, key=lambda x: int(x[1]))
with open('$w/clutter.csv', 'w') as out:
    out.write('stamp,frame,target_id,u_px,v_px\n')
    for stamp, frame in images[:600]:
        for k in range(1000): out.write(f'{stamp},{frame},,{random.uniform(0, 640):.3f},{random.uniform(0, 512):.3f}\n')"
for c in on off; do
  extra=(); [ $c = off ] && { printf 'tracking: {enabled: false}\n' >"$w/off.yaml"; extra=(--config "$w/off.yaml"); }
  /usr/bin/time -f %M -o "$w/clutter_$c.kb" "$seageo" process --config "$f/config.yaml" "${extra[@]}" --no-plots --quiet \
    --ins "$f/ins.csv" --pod "$f/pod.csv" --detections "$w/clutter.csv" --out "$w/clutter_$c"
done
check "600 images of 1000 false alarms: every row written, memory within twice tracking off's (rows are not held to the end)" py "
import csv, sys
on, off = (int(open('$w/clutter_%s.kb' % c).read().split()[-1]) for c in ('on', 'off'))
rows = sum(1 for _ in open('$w/clutter_on/results.csv')) - 1
print('peak RSS with tracking %d MB, without %d MB' % (on / 1024, off / 1024))
sys.exit(0 if rows == 600000 and on < 2 * off else 1)"
check "1000 false alarms an image where 0.5 are configured: no track confirmed, the report warns of what was seen" py "
import json, sys
t = json.load(open('$w/clutter_on/report.json'))['tracks']
a = t['association']
rows = sum(1 for _ in open('$w/clutter_on/tracks.csv')) - 1
words = '- **the detections showed more false alarms than tracking.clutter_per_image (0.50)' in open('$w/clutter_on/report.md').read().split('## Targets')[0]
print('confirmed %d, tracks.csv rows %d, images raised %d of %d, up to %.1f an image' % (len(t['latest']), rows, a['clutter_raised_images'], a['images'], a['clutter_assumed_max']))
sys.exit(0 if len(t['latest']) == 0 and rows == 0 and a['clutter_raised_images'] >= 570 and a['clutter_assumed_max'] > 500 and words else 1)"

# A rough sea: 20 whitecaps an image, the configuration left at its 0.5. Taken at its
# word, clutter falling together three times in five images looks like a target.
sed -e 's/^duration_s: 300/duration_s: 60/' "$src/config/scenarios/drifting_search.yaml" >"$w/rough.yaml"
printf 'detector: {ids: per_image, clutter_per_image: 20, p_detect: 0.9}\n' >>"$w/rough.yaml"
"$seageo" simulate --scenario "$w/rough.yaml" --out "$w/rough" 2>/dev/null
"$seageo" process --config "$w/rough/config.yaml" --no-plots --quiet --ins "$w/rough/ins.csv" --pod "$w/rough/pod.csv" \
  --detections "$w/rough/detections.csv" --truth "$w/rough/truth.csv" --truth-detections "$w/rough/truth_detections.csv" --out "$w/rp20"
check "20 false alarms an image where 0.5 are configured: every track a target's, every target tracked" py "
import csv, json, sys, collections
obj = {(r['frame'], r['target_id']): r['object_id'] for r in csv.DictReader(open('$w/rough/truth_detections.csv'))}
fed = collections.defaultdict(collections.Counter)
for r in csv.DictReader(open('$w/rp20/results.csv')):
    if r['track_id']: fed[r['track_id']][obj[(r['frame'], r['target_id'])]] += 1
clutter_tracks = sum(1 for c in fed.values() if c.most_common(1)[0][0] == '')
s = json.load(open('$w/rp20/report.json'))['tracks']['score']
print('tracks %d, of clutter %d, targets never tracked %d' % (len(fed), clutter_tracks, s['targets_never_tracked']))
sys.exit(0 if len(fed) == 5 and clutter_tracks == 0 and s['targets_never_tracked'] == 0 else 1)"

# A scanning pod: targets come into view and leave it; an image tracker's ids come back
# for other targets (recycled).
cat "$src/config/scenarios/uav_line_scan.yaml" - <<<'detector: {ids: recycled, clutter_per_image: 0.2, p_detect: 0.95}' >"$w/r.yaml"
"$seageo" simulate --scenario "$w/r.yaml" --out "$w/rs" 2>/dev/null
"$seageo" process --config "$w/rs/config.yaml" --ins "$w/rs/ins.csv" --pod "$w/rs/pod.csv" --detections "$w/rs/detections.csv" \
  --truth "$w/rs/truth.csv" --truth-detections "$w/rs/truth_detections.csv" --out "$w/rp" --no-plots --quiet
check "recycled ids (one id for several targets in turn): one target per track, every target tracked" py "
import csv, json, sys, collections
obj = {(r['frame'], r['target_id']): r['object_id'] for r in csv.DictReader(open('$w/rs/truth_detections.csv'))}
reused = collections.defaultdict(set)
for (frame, id), o in obj.items():
    if o: reused[id].add(o)
fed = collections.defaultdict(collections.Counter)
for r in csv.DictReader(open('$w/rp/results.csv')):
    if r['track_id']: fed[r['track_id']][obj[(r['frame'], r['target_id'])]] += 1
pure = all(max(c.values()) >= 0.98 * sum(c.values()) for c in fed.values())
s = json.load(open('$w/rp/report.json'))['tracks']['score']
sys.exit(0 if max(len(v) for v in reused.values()) >= 2 and pure and s['targets_never_tracked'] == 0 and s['id_switches'] == 0 else 1)"

echo "cli_association: $failures failed"
test $failures -eq 0
