#!/usr/bin/env bash
# MISB ST 0601 end to end: simulate writes its flight as raw KLV and as
# MPEG-TS; process, convert and locate read them under the standard's conventions;
# the producer's frame centre is reported beside ours; damaged, cut and foreign
# files are counted or refused by name, every detection still accounted for.
# Usage: test_klv.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
rows() { grep -vcE '^\s*(#|$)' "$1" | awk '{print $1 - 1}'; }
status_count() { cut -d, -f6 "$1" | grep -c "^$2$"; }
klv() {  # klv OUT_DIR FILE ARGS...
  local out=$1 file=$2; shift 2
  "$seageo" process --config "$w/sim/config.yaml" --klv "$file" --detections "$w/sim/detections.csv" \
    --truth "$w/sim/truth.csv" --out "$out" --no-plots --quiet "$@"
}

"$seageo" simulate --scenario "$src/test/data/short_flight.yaml" --out "$w/sim" 2>/dev/null
check "simulate writes flight.klv and flight.ts" test -s "$w/sim/flight.klv" -a -s "$w/sim/flight.ts"
check "flight.ts is a transport stream (0x47 sync every 188 bytes)" \
  python3 -c "b=open('$w/sim/flight.ts','rb').read(); import sys; sys.exit(0 if len(b)%188==0 and all(b[i]==0x47 for i in range(0,len(b),188)) else 1)"
detections=$(rows "$w/sim/detections.csv")

"$seageo" process --config "$w/sim/config.yaml" --ins "$w/sim/ins.csv" --pod "$w/sim/pod.csv" \
  --detections "$w/sim/detections.csv" --truth "$w/sim/truth.csv" --out "$w/csv" --no-plots --quiet
klv "$w/klv" "$w/sim/flight.klv"; rc=$?
check "process --klv exits 0" test $rc -eq 0
klv "$w/ts" "$w/sim/flight.ts"
check "the .ts gives the raw KLV's results byte for byte" cmp -s "$w/klv/results.csv" "$w/ts/results.csv"
check "every detection exactly once, all located" test "$(status_count "$w/klv/results.csv" OK)" -eq "$detections"
check "no NaN in the KLV results" bash -c "! grep -qiE 'nan|inf' '$w/klv/results.csv'"
# Against the CSV run: within the quantisation (16-bit platform heading: 2.7 mdeg,
# ~0.15 m at these 3 km ranges; 0.5 m here is that with room, and 100 times below
# the flight's own errors).
check "KLV and CSV results agree within the standard's quantisation" python3 - "$w/csv/results.csv" "$w/klv/results.csv" <<'PY'
import csv, math, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b)
worst = 0.0
for x, y in zip(a, b):
    dn = (float(x['lat_deg']) - float(y['lat_deg'])) * 111132.0
    de = (float(x['lon_deg']) - float(y['lon_deg'])) * 111320.0 * math.cos(math.radians(float(x['lat_deg'])))
    worst = max(worst, math.hypot(dn, de))
print('worst difference %.3f m' % worst)
sys.exit(0 if 0.001 < worst < 0.5 else 1)
PY
check "report has the producer-consistency section" grep -q "MISB ST 0601: the producer's frame centre beside ours" "$w/klv/report.md"
check "klv_consistency.csv: one row per packet, distances under 0.5 m" python3 - "$w/klv/klv_consistency.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
sys.exit(0 if len(rows) > 100 and all(float(r['distance_m']) < 0.5 for r in rows) else 1)
PY
"$seageo" process --config "$w/sim/config.yaml" --klv "$w/sim/flight.ts" --detections "$w/sim/detections.csv" \
  --out "$w/plots" --quiet
check "the plots include the consistency figure" test -s "$w/plots/klv_consistency.png" -a -s "$w/plots/map.png"
klv "$w/fc" "$w/sim/flight.klv" --klv-surface frame-centre
check "--klv-surface frame-centre lands on the packets' frame-centre heights" python3 - "$w/fc/results.csv" "$w/klv/results.csv" <<'PY'
import csv, sys
fc = list(csv.DictReader(open(sys.argv[1]))); sea = list(csv.DictReader(open(sys.argv[2])))
# Tag 78 is 16 bits over 19.9 km (0.3 m): the heights differ from the geoid's by that.
d = [abs(float(a['height_m']) - float(b['height_m'])) for a, b in zip(fc, sea)]
sys.exit(0 if len(fc) == len(sea) and 0.0 < max(d) < 0.31 else 1)
PY

# Packets without a frame-centre height (a producer that omits tags 23–25 and 78):
# their detections are located on the configured surface and counted, not hidden.
python3 - "$w/sim/flight.klv" "$w/no_fc.klv" <<'PY'
import sys
data = open(sys.argv[1], 'rb').read()
def ber(b, i):  # BER length at i -> (value, bytes)
    if b[i] < 0x80: return b[i], 1
    n = b[i] & 0x7f
    return int.from_bytes(b[i + 1:i + 1 + n], 'big'), 1 + n
def ber_bytes(n):
    if n < 0x80: return bytes([n])
    body = n.to_bytes((n.bit_length() + 7) // 8, 'big')
    return bytes([0x80 | len(body)]) + body
def checksum(b):
    s = 0
    for i, x in enumerate(b): s = (s + (x << (8 * ((i + 1) % 2)))) & 0xffff
    return s
out, i, k, stripped = bytearray(), 0, 0, 0
while i < len(data):
    key = data[i:i + 16]
    length, n = ber(data, i + 16)
    value = data[i + 16 + n:i + 16 + n + length]
    i += 16 + n + length
    items, j = bytearray(), 0
    while j < len(value) - 4:  # every item but the checksum (tags < 128 here)
        tag = value[j]; ln, m = ber(value, j + 1)
        if not (k % 3 == 0 and tag in (23, 24, 25, 78)): items += value[j:j + 1 + m + ln]
        j += 1 + m + ln
    stripped += k % 3 == 0
    packet = bytearray(key) + ber_bytes(len(items) + 4) + items + bytes([1, 2])
    packet += checksum(packet).to_bytes(2, 'big')
    out += packet; k += 1
open(sys.argv[2], 'wb').write(out)
print(stripped, 'of', k, 'packets without a frame centre')
PY
klv "$w/no_fc" "$w/no_fc.klv" --klv-surface frame-centre 2>/dev/null
check "packets without a frame centre: every detection still there, all located" \
  test "$(status_count "$w/no_fc/results.csv" OK)" -eq "$detections"
check "packets without a frame centre: the report counts the detections that fell back" \
  grep -qE "egm96 for the [1-9][0-9]* detections whose packet has none" "$w/no_fc/report.md"
"$seageo" process --config "$w/sim/config.yaml" --klv "$w/no_fc.klv" --detections "$w/sim/detections.csv" \
  --out "$w/no_fc2" --no-plots --klv-surface frame-centre 2>"$w/no_fc.err"
check "packets without a frame centre: a warning on stderr" grep -q "KLV packets have no frame-centre height" "$w/no_fc.err"
"$seageo" locate --config "$w/sim/config.yaml" --klv "$w/no_fc.klv" --klv-surface frame-centre --out "$w/no_fc_locate.csv" 2>"$w/no_fc_locate.err"
check "locate --klv: packets without a frame centre are counted" grep -qE "^seageo locate: [1-9][0-9]* of [0-9]+ packets have no frame-centre height" "$w/no_fc_locate.err"

# Damage: one flipped byte inside a packet, a file cut short, a file of zeros.
python3 -c "
b=bytearray(open('$w/sim/flight.klv','rb').read()); b[len(b)//2]^=0xFF
open('$w/flipped.klv','wb').write(b)
open('$w/cut.klv','wb').write(b[:len(b)*6//10])
open('$w/zeros.klv','wb').write(bytes(5000))"
klv "$w/flipped" "$w/flipped.klv"; rc=$?
check "a flipped byte: exit 0" test $rc -eq 0
check "a flipped byte: one packet fails its checksum, in the report" grep -q "1 failed their checksum" "$w/flipped/report.md"
check "a flipped byte: every detection still there" test "$(rows "$w/flipped/results.csv")" -eq "$detections"
klv "$w/cut" "$w/cut.klv"
check "a cut file: every detection accounted for, the rest NO_POSE" \
  test "$(rows "$w/cut/results.csv")" -eq "$detections" -a "$(status_count "$w/cut/results.csv" NO_POSE)" -gt 0
"$seageo" process --config "$w/sim/config.yaml" --klv "$w/zeros.klv" --detections "$w/sim/detections.csv" \
  --out "$w/zeros" --no-plots --quiet 2>"$w/zeros.err"; rc=$?
check "no ST 0601 packet at all: exit 1 naming the file" bash -c "test $rc -eq 1 && grep -q 'zeros.klv: no MISB ST 0601 packet' '$w/zeros.err'"
"$seageo" process --klv "$w/sim/flight.klv" --ins "$w/sim/ins.csv" --detections "$w/sim/detections.csv" \
  --out "$w/both" 2>/dev/null; rc=$?
check "--klv with --ins is a usage error" test $rc -eq 2

"$seageo" convert --config "$w/sim/config.yaml" --klv "$w/sim/flight.ts" --detections "$w/sim/detections.csv" \
  --to-csv "$w/conv" 2>/dev/null
check "convert --klv --to-csv writes the CSVs and ST 0601's config" \
  bash -c "test -s '$w/conv/pod.csv' -a -s '$w/conv/config.yaml' && grep -q 'pan_positive: cw' '$w/conv/config.yaml' && grep -q 'ins_offset_s: 0' '$w/conv/config.yaml'"
"$seageo" process --config "$w/conv/config.yaml" --ins "$w/conv/ins.csv" --pod "$w/conv/pod.csv" \
  --detections "$w/conv/detections.csv" --truth "$w/sim/truth.csv" --out "$w/conv_run" --no-plots --quiet
check "the converted CSVs locate like the KLV (CSV's 1e-6 deg angles aside)" python3 - "$w/klv/results.csv" "$w/conv_run/results.csv" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
worst = max(abs(float(x['lat_deg']) - float(y['lat_deg'])) + abs(float(x['lon_deg']) - float(y['lon_deg'])) for x, y in zip(a, b))
sys.exit(0 if len(a) == len(b) and worst < 2e-6 else 1)
PY

"$seageo" locate --config "$w/sim/config.yaml" --klv "$w/sim/flight.klv" --out "$w/centres.csv" --quiet
packets=$(python3 -c "import csv; print(len(list(csv.DictReader(open('$w/klv/klv_consistency.csv')))))")
check "locate --klv: one row per packet, ids from 0" \
  bash -c "test $(rows "$w/centres.csv") -eq $packets && sed -n 2p '$w/centres.csv' | grep -q '^0,320.000,256.000,OK,'"

echo "$failures failure(s)"
exit $((failures > 0))
