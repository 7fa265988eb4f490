#!/usr/bin/python3
"""Every shipped launch file parses and names nodes that exist (roslaunch's own
check), for each combination of the arguments that change which nodes start.
Usage: check_launch.py LAUNCH_DIR"""
import itertools
import os
import sys

import roslaunch.rlutil

launch_dir = sys.argv[1]
switches = {"standalone": ["true", "false"], "use_filter": ["true", "false"], "rviz": ["true", "false"],
            "image_topic": ["none", "/camera/image"], "datum": ["first_fix", "38.86 121.64 0"], "tracking": ["true", "false"]}
failures = 0
checked = 0
for name in sorted(os.listdir(launch_dir)):
    if not name.endswith(".launch"):
        continue
    path = os.path.join(launch_dir, name)
    for values in itertools.product(*switches.values()):
        args = [f"{k}:={v}" for k, v in zip(switches, values)]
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
