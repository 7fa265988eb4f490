#!/usr/bin/python3
"""Under rostest: the simulator's MPEG-TS of KLV sent over UDP to 127.0.0.1 (never
another address), every 25th datagram of 1316 bytes dropped, then sent again whole (an
encoder that restarted). Every InsSolution and PodState the KlvBridge publishes must be
the sample `seageo convert --klv` makes of the same packet (process --klv's mapping: the
same stamp to the microsecond, angles and positions to the CSV's rounding), the packets
lost in the first pass must be what the bridge counts missing, and the second pass must
come through after the restart."""
import csv
import socket
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from klv_bridge_wait import wait_for_the_bridge
from sea_target_geolocation.msg import InsSolution, PodState


def rows(path):
    return {round(float(r["stamp"]), 6): r for r in csv.DictReader(open(path))}


class KlvBridgeMatchesProcess(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_klv_bridge", anonymous=True)
        self.ins, self.pod, self.diag = [], [], {}
        self.lock = threading.Lock()
        rospy.Subscriber("/seageo/ins", InsSolution, lambda m: self.keep(self.ins, m), queue_size=5000)
        rospy.Subscriber("/seageo/pod", PodState, lambda m: self.keep(self.pod, m), queue_size=5000)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=100)

    def keep(self, where, m):
        with self.lock:
            where.append(m)

    def on_diagnostics(self, msg):
        for status in msg.status:
            if status.name.endswith(" klv") and not status.name.startswith("seageo_video/"):
                with self.lock:
                    self.diag = {kv.key: kv.value for kv in status.values}

    def send(self, ts, drop_every):
        port = rospy.get_param("~port")
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for n, at in enumerate(range(0, len(ts), 1316)):
            if drop_every and n % drop_every == drop_every - 1:
                continue
            out.sendto(ts[at:at + 1316], ("127.0.0.1", port))
            time.sleep(0.0003)
        out.close()

    def test_published_samples_are_process_klvs(self):
        ins_rows, pod_rows = rows(rospy.get_param("~ins_csv")), rows(rospy.get_param("~pod_csv"))
        ts = open(rospy.get_param("~ts"), "rb").read()
        wait_for_the_bridge(self)
        self.send(ts, 25)
        time.sleep(3.0)  # the bridge's read times out (1 s) and it opens the stream again
        wait_for_the_bridge(self, openings=2)
        with self.lock:
            first_ins, first_pod = len(self.ins), len(self.pod)
            missing = int(self.diag.get("packets missing (time stamps)", "-1"))
        self.send(ts, 0)
        time.sleep(3.0)
        with self.lock:
            ins, pod, diag = list(self.ins), list(self.pod), dict(self.diag)
        total = len(ins_rows)
        self.assertGreater(first_ins, 0.8 * total, "most of the first pass arrives")
        self.assertLess(first_ins, total, "every 25th datagram was dropped")
        self.assertEqual(first_ins + missing, total, f"read {first_ins} + counted missing {missing} = {total}")
        self.assertEqual(first_pod, first_ins)
        self.assertGreaterEqual(len(ins) - first_ins, total - 2, "the restarted stream comes through")
        self.assertGreaterEqual(int(diag.get("openings (the stream ended or fell silent: opened again)", "0")), 2)
        worst = 0.0
        for m in ins:
            r = ins_rows[round(m.header.stamp.to_sec(), 6)]  # (a KeyError: a stamp process never had)
            worst = max(worst, abs(m.lat_deg - float(r["lat_deg"])), abs(m.lon_deg - float(r["lon_deg"])),
                        abs(m.heading_deg - float(r["heading_deg"])), abs(m.pitch_deg - float(r["pitch_deg"])))
            self.assertAlmostEqual(m.height_m, float(r["height_m"]), delta=1e-4)
        for m in pod:
            r = pod_rows[round(m.header.stamp.to_sec(), 6)]
            worst = max(worst, abs(m.pan_deg - float(r["pan_deg"])), abs(m.tilt_deg - float(r["tilt_deg"])))
            self.assertAlmostEqual(m.focal_mm, float(r["focal_mm"]), delta=1e-4)
        # The CSV keeps 1e-10° of positions and 1e-8° of angles.
        self.assertLess(worst, 1e-7)
        print(f"klv bridge: {total} packets; first pass {first_ins} published, {missing} counted missing; "
              f"after the restart {len(ins) - first_ins}; largest difference from process --klv {worst:.2g} deg")


if __name__ == "__main__":
    rostest.rosrun("sea_target_geolocation", "klv_bridge_matches_process", KlvBridgeMatchesProcess, sys.argv)
