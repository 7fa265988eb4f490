#!/usr/bin/python3
"""A replay bag with outages: INS and pod outages of several lengths
(around and past time_matching.max_gap_s = 0.1 s), a detector ahead of the streams
(its messages recorded before the INS and pod samples of their time) in one part of
the flight and behind them (recorded 0.4 s late) in another.

Usage: make_outages.py IN.bag OUT.bag
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from bag_edit import copy_bag, header_stamp  # noqa: E402

import rospy  # noqa: E402

# Outages, seconds after the first message: [from, to) without samples of that stream.
OUTAGES = {
    "/ins": [(2.0, 2.07), (4.0, 4.13), (6.0, 6.45), (9.0, 10.5)],
    "/pod": [(3.0, 3.09), (5.0, 5.16), (12.0, 13.2)],
}
AHEAD = (14.0, 16.0)   # detections recorded 30 ms before their image time
BEHIND = (16.0, 19.0)  # ... and 0.4 s after it


def main(src, dst):
    first = {}

    def change(topic, data, stamp):
        t = header_stamp(data)
        start = first.setdefault("t", t)
        offset = t - start
        for a, b in OUTAGES.get(topic, []):
            if a <= offset < b:
                return None
        if topic == "/detections":
            if AHEAD[0] <= offset < AHEAD[1]:
                stamp = rospy.Time.from_sec(t - 0.03)
            elif BEHIND[0] <= offset < BEHIND[1]:
                stamp = rospy.Time.from_sec(t + 0.4)
        return topic, data, stamp

    copy_bag(src, dst, change)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
