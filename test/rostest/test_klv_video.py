#!/usr/bin/python3
"""Under rostest: the simulator's MPEG-TS with video (a picture per KLV packet, the image's
detections drawn as warm spots where the detector saw them) sent over UDP to 127.0.0.1
(never another address) to a KlvBridge with video:=true. Every picture must come out as a
bgr8 sensor_msgs/Image of the camera's size, stamped with its image's time (the KLV clock)
and showing each detection of that image at its pixel; then the stream again with every
25th datagram lost (its first 40 %): the bridge goes on, the damaged pictures are counted, none is
published with the wrong size."""
import csv
import socket
import sys
import threading
import time
import unittest
from collections import defaultdict

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from klv_bridge_wait import wait_for_the_bridge
from sea_target_geolocation.msg import InsSolution
from sensor_msgs.msg import Image


class KlvVideo(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_klv_video", anonymous=True)
        self.images, self.ins, self.diag = [], 0, {}
        self.lock = threading.Lock()
        rospy.Subscriber("/seageo_video/image", Image, self.on_image, queue_size=2000)
        rospy.Subscriber("/seageo_video/ins", InsSolution, self.on_ins, queue_size=2000)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=100)

    def on_image(self, m):
        with self.lock:
            self.images.append(m)

    def on_ins(self, _):
        with self.lock:
            self.ins += 1

    def on_diagnostics(self, msg):
        for status in msg.status:
            if status.name.endswith(" klv") and status.name.startswith("seageo_video/"):
                with self.lock:
                    self.diag = {kv.key: kv.value for kv in status.values}
                    self.diag["message"] = status.message

    def send(self, ts, drop_every, seconds, part=1.0):
        """The first @p part of the stream, paced as the pod sends it (its @p seconds over
        its datagrams): a picture a megabyte wide every 33 ms, which the subscriber keeps up
        with; faster, the publisher's queue (a second of pictures) would drop them."""
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        starts = range(0, int(len(ts) * part), 1316)
        pause = seconds / (len(ts) / 1316)
        for n, at in enumerate(starts):
            if drop_every and n % drop_every == drop_every - 1:
                continue
            out.sendto(ts[at:at + 1316], ("127.0.0.1", rospy.get_param("~port")))
            time.sleep(pause)
        out.close()

    def test_pictures_are_the_images_at_their_times(self):
        detections = defaultdict(list)  # image time (µs) → pixels
        for r in csv.DictReader(open(rospy.get_param("~detections"))):
            detections[round(float(r["stamp"]) * 1e6)].append((float(r["u_px"]), float(r["v_px"])))
        ts = open(rospy.get_param("~ts"), "rb").read()
        seconds = (max(detections) - min(detections)) * 1e-6
        wait_for_the_bridge(self)
        self.send(ts, 0, seconds)
        time.sleep(3.0)  # the bridge's read times out (1 s) and it opens the stream again
        wait_for_the_bridge(self, openings=2)
        with self.lock:
            images, ins = list(self.images), self.ins
        self.assertEqual(ins, len(detections), "a KLV packet per image")
        self.assertEqual(len(images), len(detections), "a picture per image, all of them")
        spots = 0
        stamps = sorted(detections)
        for m in images:
            self.assertEqual((m.width, m.height, m.encoding, m.step), (640, 512, "bgr8", 3 * 640))
            self.assertEqual(m.header.frame_id, "pod_camera_optical")
            t = m.header.stamp.to_sec() * 1e6
            # Its image: within the roundings of tag 2 (1 µs) and the 90 kHz clock.
            image = min(stamps, key=lambda s: abs(s - t))
            self.assertLessEqual(abs(image - t), 12, f"picture at {t} µs: no image there")
            for u, v in detections[image]:
                x, y = int(u), int(v)
                if not (1 <= x < m.width - 1 and 1 <= y < m.height - 1):
                    continue
                hottest = max(m.data[((y + dy) * m.width + x + dx) * 3] for dy in (-1, 0, 1) for dx in (-1, 0, 1))
                self.assertGreater(hottest, 200, f"detection ({u}, {v}) of the image at {image} µs")
                spots += 1
            self.assertLess(m.data[(5 * m.width + 5) * 3], 60, "the corner is sea")
        self.assertGreater(spots, len(images))

        self.send(ts, 25, seconds, part=0.4)
        time.sleep(3.0)
        with self.lock:
            later, diag = self.images[len(images):], dict(self.diag)
        self.assertGreater(len(later), 0.5 * 0.4 * len(detections), "the stream with losses is decoded")
        for m in later:
            self.assertEqual(len(m.data), 640 * 512 * 3)
        damaged = int(diag.get("video frames damaged (data lost, concealed)", "-1"))
        self.assertGreater(damaged, 0, f"lost datagrams damage pictures, and they are counted: {diag}")
        self.assertEqual(int(diag.get("video frames published", "-1")), len(images) + len(later))
        print(f"klv video: {len(images)} pictures of {len(detections)} images, {spots} detections seen at their "
              f"pixels; with every 25th datagram lost {len(later)} pictures, {damaged} counted damaged")


if __name__ == "__main__":
    rostest.rosrun("sea_target_geolocation", "klv_bridge_video", KlvVideo, sys.argv)
