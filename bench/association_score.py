#!/usr/bin/python3
"""Scores `seageo process` runs of flights whose detector has no stable ids: for each run
folder (results.csv, tracks.csv, report.json, and the flight's truth_detections.csv),
the confirmed tracks against the truth — GOSPA and its parts from the report, id
switches, confirmed clutter tracks (most of whose detections were false alarms), the
time from a target's first detection to its first detection with a track id, the
track p95 from 10 s of track age, the share of images where a detection was plausible for
two tracks (its common displacement taken out), and the share of detections whose second
likeliest hypothesis would weigh 1 % or more in a soft assignment (JPDA). Prints one markdown row for the runs given.

Usage: association_score.py LABEL FLIGHT_DIR:RUN_DIR..."""
import collections
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tracking_accuracy import p95  # noqa: E402  (the bench's one percentile)


def score(flight, run):
    objects = {}
    for r in csv.DictReader(open(f"{flight}/truth_detections.csv")):
        objects[(r["frame"], r["target_id"])] = r["object_id"] or None
    first_seen, first_tracked = {}, {}
    by_track = collections.defaultdict(collections.Counter)
    for r in csv.DictReader(open(f"{run}/results.csv")):
        if r["status"] != "OK":
            continue
        obj = objects.get((r["frame"], r["target_id"]))
        t = float(r["stamp"])
        if obj is not None:
            first_seen.setdefault(obj, t)
        if r["track_id"]:
            by_track[r["track_id"]][obj] += 1
            if obj is not None:
                first_tracked.setdefault(obj, t)
    clutter_tracks = sum(1 for c in by_track.values() if c[None] * 2 > sum(c.values()))
    never = sum(1 for o in first_seen if o not in first_tracked)
    errors, first = [], {}
    for r in csv.DictReader(open(f"{run}/tracks.csv")):
        t = float(r["stamp"])
        if t - first.setdefault(r["target_id"], t) >= 10 and r.get("error_m"):
            errors.append(float(r["error_m"]))
    tracks = json.load(open(f"{run}/report.json"))["tracks"]
    # (results.csv gives a tentative track's detections its id once it is confirmed: the
    # time to the first detection that fed a confirmed track is the report's)
    score = tracks.get("score", {})
    to_track = [score["time_to_track_max_s"]] if score.get("time_to_track_max_s") is not None else []
    return score, tracks.get("association", {}), clutter_tracks, to_track, never, errors, len(first_seen)


def main(label, pairs):
    gospa, loc, missed, false, switches, targets = [], [], [], [], 0, 0
    clutter, never, to_track, errors, ambiguous, images, false_s = 0, 0, [], [], 0, 0, 0.0
    close, assigned = 0, 0
    for pair in pairs:
        flight, run = pair.split(":")
        s, a, c, t, n, e, seen = score(flight, run)
        if s:
            gospa.append(s["gospa_mean_m"])
            loc.append(s["localisation_m2"])
            missed.append(s["missed_m2"])
            false.append(s["false_m2"])
            switches += s["id_switches"]
            false_s += s["false_track_s"]
        targets += seen
        clutter += c
        never += n
        to_track += t
        errors += e
        ambiguous += a.get("ambiguous_images", 0)
        images += a.get("images", 0)
        close += a.get("close_calls", 0)
        assigned += a.get("assigned", 0) + a.get("seeded", 0)
    mean = lambda v: sum(v) / len(v) if v else float("nan")
    print(f"| {label} | {len(pairs)} | {mean(gospa):.2f} | {mean(loc):.1f} / {mean(missed):.1f} / {mean(false):.1f} | "
          f"{switches / max(1, targets):.3f} | {clutter} | {false_s:.0f} | {never} | "
          f"{max(to_track) if to_track else float('nan'):.2f} | {p95(errors):.2f} | "
          f"{100.0 * ambiguous / max(1, images):.2f} | {100.0 * close / max(1, assigned):.3f} |")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2:]))
