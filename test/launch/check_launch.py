#!/usr/bin/python3
"""Every shipped launch file parses and names nodes that exist (roslaunch's own
check): every combination of the switches that change how the jobs run (standalone,
use_filter), and each other switch that changes which nodes start at each of its values.
Usage: check_launch.py LAUNCH_DIR"""
import itertools
import os
import sys

import roslaunch.rlutil

launch_dir = sys.argv[1]
crossed = {"standalone": ["false", "true"], "use_filter": ["config", "true", "false"]}
others = {"rviz": ["true", "false"], "image_topic": ["none", "/camera/image"], "datum": ["first_fix", "38.86 121.64 0"],
          "tracking": ["true", "false"], "standard_inputs": ["false", "true"], "standard_gimbal": ["true", "false"],
          "klv_video": ["false", "true"]}
# (switches that mean something only with another set)
needs = {"standard_gimbal": {"standard_inputs": "true"}, "klv_video": {"klv_url": "udp://127.0.0.1:5600"}}
configurations = [dict(zip(crossed, values)) for values in itertools.product(*crossed.values())]
for key, values in others.items():
    for value in values:
        configurations.append({**configurations[0], key: value, **needs.get(key, {})})
failures = 0
checked = 0
for name in sorted(os.listdir(launch_dir)):
    if not name.endswith(".launch"):
        continue
    path = os.path.join(launch_dir, name)
    for configuration in configurations:
        args = [f"{k}:={v}" for k, v in configuration.items()]
        args += ["bag:=/nonexistent/flight.bag"]
        # roslaunch reads name:=value arguments from sys.argv.
        sys.argv = ["check_launch"] + args
        error = roslaunch.rlutil.check_roslaunch(path, ignore_unset_args=False)
        checked += 1
        if error:
            failures += 1
            print(f"FAIL {name} {' '.join(args)}:\n  {error}")
print(f"check_launch: {checked} configurations of the launch files, {failures} failed")
sys.exit(1 if failures else 0)
