#!/usr/bin/env bash
# End-to-end checks of `seageo view` (through its --script, no window): images named by
# stamps meet their detections; each click prints the observation it used, and `seageo
# locate` on that observation gives the same position; a click on a detection's pixel
# gives `seageo process`'s result for it; the saved view shows the located detections
# boxed in green; files that are not stamped images are said; errors have exit codes.
# The same on a bag of those images (make_image_bag) gives the same clicks.
# Usage: test_view.sh SEAGEO SOURCE_DIR MAKE_IMAGE_BAG
set -u
seageo=$1
src=$2
make_image_bag=$3
source "$(dirname "$0")/common.sh"
work=$w

sed -e 's/duration_s: 120/duration_s: 6/' "$src/config/scenarios/seed_helicopter.yaml" >"$work/scenario.yaml"
"$seageo" simulate --scenario "$work/scenario.yaml" --out "$work/sim" >/dev/null
sim=$work/sim
csvs=(--config "$sim/config.yaml" --ins "$sim/ins.csv" --pod "$sim/pod.csv" --detections "$sim/detections.csv")
"$seageo" process "${csvs[@]}" --out "$work/process" --quiet --no-plots
mkdir -p "$work/images"
# Grey 640×512 images for the first five image stamps, named by them; two other files.
/usr/bin/python3 - "$sim/detections.csv" "$work/images" <<'PY'
import csv, sys
from PIL import Image
stamps = []
for row in csv.DictReader(open(sys.argv[1])):
    if row["stamp"] not in stamps:
        stamps.append(row["stamp"])
for s in stamps[:5]:
    Image.new("RGB", (640, 512), (90, 90, 90)).save(f"{sys.argv[2]}/{s}.png")
open(f"{sys.argv[2]}/notes.txt", "w").write("not an image\n")
Image.new("RGB", (8, 8)).save(f"{sys.argv[2]}/camera_a.png")
PY
stamp2=$(ls "$work/images" | grep -E '^[0-9.]+\.png$' | sort | sed -n 2p | sed 's/\.png$//')
read -r u v <<<"$(awk -F, -v s="$stamp2" '$1 == s { print $4, $5; exit }' "$sim/detections.csv")"
cat >"$work/script" <<EOF2
image 2
click $u $v
click 320 256
save view2.png
next
save
EOF2
"$seageo" view "${csvs[@]}" --images "$work/images" --script "$work/script" --save "$work/saved" \
  >"$work/clicks.csv" 2>"$work/err"; rc=$?
check "view exits 0" test $rc -eq 0
check "files that are not stamped images are said" grep -q '2 files in .* are not images named by a stamp' "$work/err"
check "one CSV row per click" test "$(tail -n +2 "$work/clicks.csv" | wc -l)" -eq 2
check "both clicks located" test "$(tail -n +2 "$work/clicks.csv" | cut -d, -f4 | sort -u)" = OK
# Each click's observation through `seageo locate`: the same position (both print 1e-9°).
n=0
while IFS=, read -r stamp cu cv status lat lon h cep ilat ilon ih hd pt rl pan tilt focal detail; do
  n=$((n + 1))
  out=$("$seageo" locate --config "$sim/config.yaml" --ins-lat-deg "$ilat" --ins-lon-deg "$ilon" --ins-height-m "$ih" \
    --heading-deg "$hd" --pitch-deg "$pt" --roll-deg "$rl" --pan-deg "$pan" --tilt-deg "$tilt" --focal-mm "$focal" \
    --u-px "$cu" --v-px "$cv" --quiet | tail -n 1)
  got_lat=$(echo "$out" | cut -d, -f5); got_lon=$(echo "$out" | cut -d, -f6)
  # (the angles are printed to 1e-6°: 3.5 cm at 2 km; 1e-7° of latitude is 1.1 cm)
  check "click $n: seageo locate on its observation agrees ($lat $lon / $got_lat $got_lon)" \
    python3 -c "import sys; sys.exit(0 if abs($got_lat-$lat) < 1e-7 and abs($got_lon-$lon) < 1e-7 else 1)"
done < <(tail -n +2 "$work/clicks.csv")
# The click on a detection's pixel is that detection's result in process's results.csv.
read -r plat plon <<<"$(/usr/bin/python3 -c "
import csv
for r in csv.DictReader(open('$work/process/results.csv')):
    if r['stamp'] == '$stamp2' and abs(float(r['u_px']) - $u) < 1e-3 and abs(float(r['v_px']) - $v) < 1e-3:
        print(r['lat_deg'], r['lon_deg']); break")"
clat=$(sed -n 2p "$work/clicks.csv" | cut -d, -f5); clon=$(sed -n 2p "$work/clicks.csv" | cut -d, -f6)
# (results.csv prints the pixel to 1e-3 px: the same pixel, so the same position to 1e-9°)
check "the click on a detection = process's result for it ($clat $clon / $plat $plon)" \
  python3 -c "import sys; sys.exit(0 if abs($clat-${plat:-0}) < 1e-9 and abs($clon-${plon:-0}) < 1e-9 else 1)"
check "views saved" test -s "$work/saved/view2.png"
check "next image saved under its own name" bash -c "ls '$work/saved' | grep -qE '^[0-9]+\.[0-9]+\.png$'"
check "the saved view boxes the detection in green" /usr/bin/python3 -c "
from PIL import Image; import sys
img = Image.open('$work/saved/view2.png').convert('RGB')
r, g, b = img.getpixel((int(round($u)), int(round($v)) - 12))
sys.exit(0 if g > 200 and r < 60 and b < 60 else 1)"

# The images from a bag, as a camera driver records them: the same clicks.
"$make_image_bag" "$work/images" "$work/images.bag" /camera/image_raw >/dev/null
"$seageo" view "${csvs[@]}" --image-bag "$work/images.bag" --script "$work/script" --save "$work/saved_bag" \
  >"$work/clicks_bag.csv" 2>/dev/null
check "from a bag's image topic: exit 0" test $? -eq 0
check "... the same clicks, to the digit" cmp -s "$work/clicks.csv" "$work/clicks_bag.csv"
check "... the view saved" test -s "$work/saved_bag/view2.png"
"$seageo" view "${csvs[@]}" --image-bag "$sim/flight.bag" --script "$work/script" >/dev/null 2>"$work/err4"
check "a bag without images: exit 1, said" bash -c "test $? -eq 1 && grep -q 'no sensor_msgs/Image topic' '$work/err4'"
"$seageo" view "${csvs[@]}" --images "$work/images" --image-bag "$work/images.bag" --script "$work/script" >/dev/null 2>&1
check "images twice (folder and bag): usage, exit 2" test $? -eq 2

mkdir -p "$work/empty"
"$seageo" view "${csvs[@]}" --images "$work/empty" --script "$work/script" >/dev/null 2>"$work/err2"
check "no stamped image: exit 1, said" bash -c "test $? -eq 1 && grep -q 'no image named by its stamp' '$work/err2'"
printf 'image 1\nzoom 3\n' >"$work/bad_script"
"$seageo" view "${csvs[@]}" --images "$work/images" --script "$work/bad_script" >/dev/null 2>"$work/err3"
check "a script action that is none: exit 2, with its line" bash -c "test $? -eq 2 && grep -q 'bad_script:2: not an action' '$work/err3'"
"$seageo" view --images "$work/images" >/dev/null 2>&1
check "no input streams: usage, exit 2" test $? -eq 2
printf 'image 0\n' >"$work/zero_script"
"$seageo" view "${csvs[@]}" --images "$work/images" --script "$work/zero_script" >/dev/null 2>"$work/err5"
check "image 0: exit 2, images are numbered from 1" bash -c "test $? -eq 2 && grep -q 'images are numbered from 1 to 5, not 0' '$work/err5'"
printf 'image 1\nsave plain\nsave ../outside.png\n' >"$work/names_script"
"$seageo" view "${csvs[@]}" --images "$work/images" --save "$work/named" --script "$work/names_script" >/dev/null 2>"$work/err6"
check "save NAME without an extension writes NAME.png; a path is refused, nothing outside written" bash -c \
  "test $? -eq 1 && test -s '$work/named/plain.png' && grep -q 'names_script:3: .* is a path' '$work/err6' && test ! -e '$work/outside.png'"
cp -r "$work/images" "$work/images_copy"
before=$(sha256sum "$work/images_copy"/*.png | sha256sum)
"$seageo" view "${csvs[@]}" --images "$work/images_copy" --save "$work/images_copy" --script "$work/names_script" >/dev/null 2>"$work/err7"
check "--save into the --images folder: exit 2, no image replaced" bash -c \
  "test $? -eq 2 && grep -q 'is the --images folder' '$work/err7' && test \"\$(sha256sum '$work/images_copy'/*.png | sha256sum)\" = '$before'"

echo "view: $failures failures"
[ "$failures" -eq 0 ]
