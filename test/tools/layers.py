#!/usr/bin/python3
"""The include graph is the architecture (docs/architecture.md): every header and
source of a layer includes only its own layer and the layers below it, the libraries
each kind of code may use stay where they belong, and every file lives in a layer.
(The linker checks the calls: each layer's library is built with --no-undefined.)

Usage: layers.py SOURCE_DIR"""
import os
import re
import sys

ORDER = ["core", "geometry", "estimation", "io", "reporting", "app", "bag", "ros", "nodelets", "nodes", "cli"]
# Third-party headers: the layers (and within a layer, the files) allowed to include them.
ALLOWED = [
    (re.compile(r"^GeographicLib/"), {"geometry/geodesy", "geometry/surface", "io/geoid_files"}),
    (re.compile(r"^yaml-cpp/"), {"io/*"}),
    (re.compile(r"^(lcm/|seageo_lcm/)"), {"io/lcm_codec", "io/lcm_log", "io/lcm_receiver", "ros/lcm_bridge"}),
    (re.compile(r"^(libav|libsw)"), {"io/klv", "io/libav"}),
    (re.compile(r"^dlib/"), {"estimation/assignment"}),
    (re.compile(r"^openssl/"), {"io/cot_transport"}),
    (re.compile(r"^opencv2/"), {"geometry/camera", "reporting/image_annotation", "cli/*", "ros/*", "bag/*", "nodes/*"}),
    (re.compile(r"^(ros/|tf2|rosbag|nodelet/|pluginlib/|diagnostic_|sensor_msgs/|geometry_msgs/|visualization_msgs/|"
                r"image_transport/|cv_bridge/|xmlrpcpp/|std_msgs/)"), {"bag/*", "ros/*", "nodelets/*", "nodes/*", "cli/*"}),
    (re.compile(r"^sea_target_geolocation/[A-Z]"), {"bag/*", "ros/*", "nodelets/*", "nodes/*", "cli/*"}),
]
INCLUDE = re.compile(r'^\s*#include [<"]([^>"]+)[>"]', re.M)


def files(root):
    """(layer, unit, path) of every header and source of the layers."""
    for layer in ORDER:
        for base in (os.path.join(root, "include", "sea_target_geolocation", layer), os.path.join(root, "src", layer)):
            if not os.path.isdir(base):
                continue
            for name in sorted(os.listdir(base)):
                if name.endswith((".h", ".cpp")):
                    yield layer, name.rsplit(".", 1)[0], os.path.join(base, name)


def allowed(rule, layer, unit):
    return any(a == f"{layer}/*" or a == f"{layer}/{unit}" for a in rule)


def check(root):
    problems, count = [], 0
    for layer, unit, path in files(root):
        count += 1
        rel = os.path.relpath(path, root)
        for target in INCLUDE.findall(open(path, encoding="utf-8").read()):
            parts = target.split("/")
            if parts[0] == "sea_target_geolocation" and len(parts) == 3 and parts[1] in ORDER:
                if ORDER.index(parts[1]) > ORDER.index(layer):
                    problems.append(f"{rel} ({layer}) includes {target}: a layer above")
                continue
            for pattern, rule in ALLOWED:
                if pattern.search(target) and not allowed(rule, layer, unit):
                    problems.append(f"{rel} includes {target}: not in {layer}")
    for folder in ("include/sea_target_geolocation", "src"):
        for name in os.listdir(os.path.join(root, folder)):
            full = os.path.join(root, folder, name)
            if os.path.isfile(full) or name not in ORDER:
                problems.append(f"{folder}/{name}: in no layer")
    for p in problems:
        print("FAIL", p)
    print(f"layers: {count} files in {len(ORDER)} layers, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(check(sys.argv[1] if len(sys.argv) > 1 else "."))
