#!/usr/bin/env bash
# rviz under xvfb-run with the shipped config, fed by launch/replay.launch playing a
# simulated bag: the screenshot (saved as a test artifact) must show the scene, not
# an empty window, and what a person reads in it: the camera footprint as an area on the
# sea (its translucent fill), the targets, the platform track. (That the labels of close
# targets do not overlap in this view is test_markers' LabelsOfCloseTargets…: text
# cannot be told apart in pixels.) Usage: screenshot.sh SEAGEO SOURCE_DIR WORK_DIR
set -euo pipefail
seageo=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
sed -e 's/duration_s: 120/duration_s: 40/' "$src/config/scenarios/seed_helicopter.yaml" >"$work/scenario.yaml"
"$seageo" simulate --scenario "$work/scenario.yaml" --out "$work/sim" >/dev/null
export LIBGL_ALWAYS_SOFTWARE=1
export ROS_MASTER_URI=http://localhost:11421
xvfb-run -a -s "-screen 0 1280x800x24" bash -c '
  set -u
  roslaunch -p 11421 "'"$src"'/launch/replay.launch" bag:="'"$work"'/sim/flight.bag" \
    config_files:="'"$work"'/sim/config.yaml" delay:=6 >"'"$work"'/roslaunch.log" 2>&1 &
  launch=$!
  sleep 22
  /usr/bin/python3 -c "from PIL import ImageGrab; ImageGrab.grab().save(\"'"$work"'/rviz_replay.png\")"
  kill -INT $launch; wait $launch || true
'
/usr/bin/python3 - "$work/rviz_replay.png" <<'PY'
import sys
from PIL import Image
img = Image.open(sys.argv[1]).convert("RGB")
w, h = img.size
# The 3D view is right of the displays panel; count the pixels of each marker colour.
px = img.crop((w // 3, 0, w, h)).getdata()
targets = sum(1 for r, g, b in px if r > 170 and g < 90 and b < 90)     # red target spheres
track = sum(1 for r, g, b in px if b > 170 and r < 120 and g > 90)      # blue platform track
# The footprint's fill: yellow at 30 % over the dark sea (the outline alone is a line).
area = sum(1 for r, g, b in px if 60 < r < 160 and 60 < g < 170 and b < 90 and abs(r - g) < 35)
colours = len(set(px))
print(f"screenshot {w}x{h}: {colours} colours, {targets} target pixels, {track} track pixels, "
      f"{area} footprint-area pixels")
ok = colours > 50 and targets > 20 and track > 20 and area > 3000
sys.exit(0 if ok else 1)
PY
