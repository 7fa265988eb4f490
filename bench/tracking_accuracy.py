#!/usr/bin/python3
"""Pools the tracks of several `seageo process` runs with truth (their tracks.csv and
results.csv) into the README's tracking figures: track, plain-average and
single-detection p95 from each track age on, drift RMS error of tracks 60 s or older,
coverage of the 95 % ellipse and mean NEES.

Usage: tracking_accuracy.py RUN_DIR...   (each holding tracks.csv and results.csv)"""
import csv
import math
import sys

AGES = (10, 30, 120)
CHI2_2_95 = -2.0 * math.log(0.05)


def p95(values):
    v = sorted(values)
    if not v:
        return float("nan")
    x = 0.95 * (len(v) - 1)
    i = int(x)
    return v[i] + (x - i) * (v[min(i + 1, len(v) - 1)] - v[i])


def main(dirs):
    track = {a: [] for a in AGES}
    average = {a: [] for a in AGES}
    single, vel, nees = [], [], []
    for d in dirs:
        first = {}
        for r in csv.DictReader(open(f"{d}/tracks.csv")):
            if not r.get("error_m"):
                continue
            t, target = float(r["stamp"]), r["target_id"]
            age = t - first.setdefault(target, t)
            for a in AGES:
                if age >= a:
                    track[a].append(float(r["error_m"]))
                    average[a].append(float(r["average_error_m"]))
            if age >= 60:
                vel.append(float(r["vel_error_mps"]))
            nees.append(float(r["nees"]))
        single += [float(r["error_m"]) for r in csv.DictReader(open(f"{d}/results.csv")) if r["status"] == "OK" and r["error_m"]]
    print(f"runs {len(dirs)}, track rows {len(nees)}, detections {len(single)}")
    print("| track age | rows | track p95 m | plain average p95 m | single detection p95 m |")
    print("|---|---:|---:|---:|---:|")
    for a in AGES:
        print(f"| ≥ {a} s | {len(track[a])} | {p95(track[a]):.2f} | {p95(average[a]):.2f} | {p95(single):.2f} |")
    rms = math.sqrt(sum(v * v for v in vel) / len(vel)) if vel else float("nan")
    inside = sum(1 for n in nees if n <= CHI2_2_95) / len(nees) if nees else float("nan")
    print(f"drift RMS error (tracks >= 60 s): {rms:.3f} m/s over {len(vel)} rows")
    print(f"95 % ellipse coverage: {100 * inside:.1f} %, mean NEES {sum(nees) / max(1, len(nees)):.2f}")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
