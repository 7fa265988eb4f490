#!/usr/bin/python3
"""The core's headers include only headers of their own layer or the layers above
(README "Layout"): the include graph is the architecture. Fails naming an include that
goes down a layer, a header of no layer, or a ROS header in the core.

Usage: include_layers.py INCLUDE_DIR"""
import os
import re
import sys

LAYERS = [
    ("values", "numbers text memory maybe status pose geodesy rotations distribution frame_sequence thinning stream_clock"),
    ("model", "config camera surface validation uncertainty gimbal"),
    ("geometry", "geolocator frame_chain map_shapes pointing"),
    ("time", "line_of_sight time_matching attitude_filter pose_timeline target_tracker"),
    ("inputs", "csv streams stream_csv lcm_codec lcm_log lcm_receiver observations truth klv klv_streams unit_checks image_times"),
    ("outputs", "pipeline track_log track_exports report results_writer map_writer plot_data output_file image_annotation"),
    ("tools", "simulator calibration analysis"),
]
RANK = {name + ".h": rank for rank, (_, names) in enumerate(LAYERS) for name in names.split()}
INCLUDE = re.compile(r'^#include [<"]([^>"]+)[>"]', re.M)


def main(root):
    core = os.path.join(root, "sea_target_geolocation")
    problems = []
    headers = sorted(n for n in os.listdir(core) if n.endswith(".h"))
    for name in headers:
        if name not in RANK:
            problems.append(f"{name}: in no layer (add it to test/tools/include_layers.py and the README)")
            continue
        text = open(os.path.join(core, name), encoding="utf-8").read()
        for target in INCLUDE.findall(text):
            if target.startswith(("ros/", "tf2", "sensor_msgs", "geometry_msgs", "visualization_msgs")):
                problems.append(f"{name}: includes {target} (the core is ROS-free)")
            if not target.startswith("sea_target_geolocation/") or target.count("/") != 1:
                continue
            other = target.split("/", 1)[1]
            if other in RANK and RANK[other] > RANK[name]:
                problems.append(f"{name} ({LAYERS[RANK[name]][0]}) includes {other} ({LAYERS[RANK[other]][0]}): a layer below")
    for p in problems:
        print(p)
    print(f"include_layers: {len(headers)} core headers in {len(LAYERS)} layers, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
