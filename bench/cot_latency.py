#!/usr/bin/python3
"""Listens to a replay with the CotSender on: the CoT datagrams on 127.0.0.1:PORT
(counted, each parsed) and the CotSender's `cot` diagnostic, whose "detection to event"
figures are the delay from a track's latest detection (image time) to the send of the
event that carries it, on the recording's clock (the replay runs at rate 1, so that clock
runs as the wall's). Prints them after SECONDS.
Usage: cot_latency.py PORT SECONDS"""
import re
import socket
import sys
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray

port, seconds = int(sys.argv[1]), float(sys.argv[2])
latest = {}


def on_diagnostics(msg):
    for status in msg.status:
        if status.name.endswith(" cot"):
            latest.clear()
            latest.update({kv.key: kv.value for kv in status.values})


rospy.init_node("cot_latency", anonymous=True, disable_signals=True)
rospy.Subscriber("/diagnostics", DiagnosticArray, on_diagnostics, queue_size=100)
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.bind(("127.0.0.1", port))
sock.settimeout(0.5)
counts = {"track": 0, "platform": 0, "invalid": 0}


def receive():
    end = time.time() + seconds
    while time.time() < end:
        try:
            data = sock.recv(65536).decode()
        except socket.timeout:
            continue
        uid = re.search(r' uid="([^"]+)"', data)
        if not data.startswith("<event ") or not uid:
            counts["invalid"] += 1
        elif ".T" in uid.group(1):
            counts["track"] += 1
        else:
            counts["platform"] += 1


thread = threading.Thread(target=receive)
thread.start()
thread.join()
print(f"  datagrams: {counts['track']} track events, {counts['platform']} platform events, {counts['invalid']} not events")
for key in ("track events", "rate limited", "sent", "failed", "detection to event p50 (s)", "detection to event p99 (s)"):
    print(f"  {key}: {latest.get(key, '(no diagnostic)')}")
