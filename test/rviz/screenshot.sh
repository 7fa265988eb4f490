#!/usr/bin/env bash
# rviz under xvfb-run with the shipped config on a 1600 × 900 screen, fed by
# launch/replay.launch playing the seed-like flight and a camera (CAMERA_NODE: the
# simulator's picture of each image) for the overlay: the screenshot (kept as
# rviz_replay.png) must show the operator's view, measured in pixels: the track labels'
# glyphs at least 12 px high, each track's 95 % ellipse distinct from its sphere (at
# least twice as wide), the north arrow and scale bar, the targets, the camera
# footprint's fill; and beside it the camera overlay docked at its 640 × 512 px (at
# least 600 × 480 on screen), its boxes drawn, the track numbers' glyphs at least 12 px
# high and the positions' at least 9. (That labels do not overlap is test_markers'
# LabelsOfCloseTargets… and test_image_annotation's.)
# Usage: screenshot.sh SEAGEO SOURCE_DIR WORK_DIR CAMERA_NODE
set -euo pipefail
seageo=$1 src=$2 work=$3 camera=$4
rm -rf "$work" && mkdir -p "$work"
sed -e 's/duration_s: 120/duration_s: 40/' "$src/config/scenarios/seed_helicopter.yaml" >"$work/scenario.yaml"
"$seageo" simulate --scenario "$work/scenario.yaml" --out "$work/sim" >/dev/null
export LIBGL_ALWAYS_SOFTWARE=1
export ROS_MASTER_URI=http://localhost:11421
xvfb-run -a -s "-screen 0 1600x900x24" bash -c '
  set -u
  roslaunch -p 11421 "'"$src"'/launch/replay.launch" bag:="'"$work"'/sim/flight.bag" \
    config_files:="'"$work"'/sim/config.yaml" delay:=6 image_topic:=image >"'"$work"'/roslaunch.log" 2>&1 &
  launch=$!
  sleep 4
  "'"$camera"'" __ns:=seageo _detections:="'"$work"'/sim/detections.csv" \
    _config_files:="['"$work"'/sim/config.yaml]" >"'"$work"'/camera.log" 2>&1 &
  sleep 18
  /usr/bin/python3 -c "from PIL import ImageGrab; ImageGrab.grab().save(\"'"$work"'/rviz_replay.png\")"
  kill -INT $launch; wait $launch || true
'
/usr/bin/python3 - "$work/rviz_replay.png" <<'PY'
import sys
import numpy as np
from PIL import Image
img = np.asarray(Image.open(sys.argv[1]).convert("RGB")).astype(int)
h, w, _ = img.shape
# rviz/window_state.py: the 3-D view from the left dock's edge to the overlay's dock at
# 1600 − 648 px (the splitter between them apart); the overlay below its title bar.
view = img[60:880, 16:930]
overlay = img[80:880, 955:]
r, g, b = view[..., 0], view[..., 1], view[..., 2]

def blobs(mask):
    """Bounding boxes (width, height) of the 8-connected regions of a mask."""
    seen = np.zeros(mask.shape, bool)
    out = []
    for y0, x0 in zip(*np.nonzero(mask)):
        if seen[y0, x0]:
            continue
        stack, xs, ys = [(y0, x0)], [], []
        seen[y0, x0] = True
        while stack:
            y, x = stack.pop()
            xs.append(x)
            ys.append(y)
            for dy in (-1, 0, 1):
                for dx in (-1, 0, 1):
                    v, u = y + dy, x + dx
                    if 0 <= v < mask.shape[0] and 0 <= u < mask.shape[1] and mask[v, u] and not seen[v, u]:
                        seen[v, u] = True
                        stack.append((v, u))
        out.append((max(xs) - min(xs) + 1, max(ys) - min(ys) + 1))
    return out

# Track labels (0.6, 1, 0.6): the glyphs of their text.
glyphs = [bb for bb in blobs((g > 200) & (r > 100) & (r < 210) & (b > 100) & (b < 210)) if 4 <= bb[1] <= 60 and bb[0] <= 40]
heights = sorted(bb[1] for bb in glyphs)
glyph_px = heights[int(0.9 * (len(heights) - 1))] if heights else 0
# Track spheres (0.1, 1, 0.3) and their ellipses (1, 0.85, 0.2).
spheres = [max(bb) for bb in blobs((g > 200) & (r < 90) & (b < 130)) if max(bb) >= 4]
ellipses = [max(bb) for bb in blobs((r > 200) & (g > 170) & (g < 235) & (b < 110)) if max(bb) >= 8]
sphere_px = sorted(spheres)[len(spheres) // 2] if spheres else 0
ellipse_px = sorted(ellipses)[len(ellipses) // 2] if ellipses else 0
# The north arrow and the scale bar: white, in the view's left third.
aids = int(((r > 230) & (g > 230) & (b > 230))[:, : view.shape[1] // 3].sum())
targets = int(((r > 170) & (g < 90) & (b < 90)).sum())  # red: the detections' spheres
area = int(((r > 60) & (r < 160) & (g > 60) & (g < 170) & (b < 90) & (abs(r - g) < 35)).sum())  # the footprint's fill
colours = len(np.unique(view.reshape(-1, 3), axis=0))
# The overlay: the picture (the simulator's sea, grey 40) and its green boxes and labels.
o_r, o_g, o_b = overlay[..., 0], overlay[..., 1], overlay[..., 2]
sea = (abs(o_r - 40) <= 6) & (o_r == o_g) & (o_g == o_b)
picture_w, picture_h = int((sea.sum(axis=0) > 300).sum()), int((sea.sum(axis=1) > 300).sum())
marks = blobs((o_g > 150) & (o_r < 120) & (o_b < 120))
boxes = [bb for bb in marks if min(bb) >= 20]  # (a box, with the leader lines and boxes touching it)
texts = sorted(bb[1] for bb in marks if 6 <= bb[1] <= 20 and bb[0] <= 14)
number_px = texts[-1] if texts else 0  # the tallest: a track number (the title line)
position_px = texts[int(0.5 * (len(texts) - 1))] if texts else 0  # most glyphs: the positions
print(f"overlay: picture {picture_w}x{picture_h} px, {len(boxes)} boxes, {len(texts)} glyphs, "
      f"numbers {number_px} px, positions {position_px} px")
print(f"screenshot {w}x{h}: {colours} colours; track label glyphs {len(glyphs)}, 90th percentile height {glyph_px} px; "
      f"{len(spheres)} track spheres {sphere_px} px across, {len(ellipses)} ellipses {ellipse_px} px across; "
      f"{aids} north-arrow/scale pixels, {targets} target pixels, {area} footprint-area pixels")
ok = (colours > 50 and glyph_px >= 12 and len(spheres) >= 3 and len(ellipses) >= 3 and ellipse_px >= 2 * sphere_px
      and aids > 100 and targets > 20 and area > 1000)
ok = ok and picture_w >= 600 and picture_h >= 480 and len(boxes) >= 3 and number_px >= 12 and position_px >= 9
sys.exit(0 if ok else 1)
PY
