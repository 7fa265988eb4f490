#!/usr/bin/python3
"""Plots of a `seageo process` run: error histogram, map of estimates and tracks,
error vs range. Reads DIR/results.csv (+ truth and INS CSVs when given), writes PNGs
into DIR. Uses only the standard library and Debian's python3-matplotlib."""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


from plot_common import save  # noqa: E402

EARTH_RADIUS_M = 6371008.8  # for plotting offsets only; the numbers come from seageo


def read_rows(path):
    with open(path, newline="") as f:
        lines = (line for line in f if line.strip() and not line.lstrip().startswith("#"))
        return list(csv.DictReader(lines))


def local_xy(lat, lon, lat0, lon0):
    """East/north metres from (lat0, lon0), equirectangular: fine for a plot."""
    x = math.radians(lon - lon0) * EARTH_RADIUS_M * math.cos(math.radians(lat0))
    y = math.radians(lat - lat0) * EARTH_RADIUS_M
    return x, y


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("dir")
    parser.add_argument("--truth")
    parser.add_argument("--ins")
    parser.add_argument("--quiet", action="store_true", help="no message on stderr")
    args = parser.parse_args()
    rows = [r for r in read_rows(os.path.join(args.dir, "results.csv")) if r["status"] == "OK"]
    if not rows:
        print("plot_results: no located detections, no plots", file=sys.stderr)
        return 0
    made = []
    errors = [float(r["error_m"]) for r in rows if r.get("error_m")]
    ranges = [float(r["ground_range_m"]) for r in rows if r.get("error_m")]
    if errors:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        ax.hist(errors, bins=60, color="#3070b0")
        ax.set_xlabel("horizontal error vs truth (m)")
        ax.set_ylabel("detections")
        errors_sorted = sorted(errors)
        p95 = errors_sorted[int(0.95 * (len(errors_sorted) - 1))]
        ax.axvline(p95, color="k", linestyle="--", label=f"p95 {p95:.2f} m")
        ax.set_title(f"Error histogram ({len(errors)} detections)")
        ax.legend()
        fig.tight_layout()
        save(fig, os.path.join(args.dir, "error_histogram.png"))
        made.append("error_histogram.png")

        fig, ax = plt.subplots(figsize=(7, 4.5))
        ax.scatter([r / 1000 for r in ranges], errors, s=3, alpha=0.4)
        ax.set_xlabel("ground range to target (km)")
        ax.set_ylabel("horizontal error (m)")
        ax.set_title("Error vs range")
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        save(fig, os.path.join(args.dir, "error_vs_range.png"))
        made.append("error_vs_range.png")

    lat0, lon0 = float(rows[0]["lat_deg"]), float(rows[0]["lon_deg"])
    fig, ax = plt.subplots(figsize=(7, 7))
    if args.ins and os.path.exists(args.ins):
        track = read_rows(args.ins)[::25]
        xy = [local_xy(float(r["lat_deg"]), float(r["lon_deg"]), lat0, lon0) for r in track]
        ax.plot([p[0] for p in xy], [p[1] for p in xy], color="0.6", lw=1, label="platform track")
    targets = sorted({r["target_id"] for r in rows})
    for target in targets:
        xy = [local_xy(float(r["lat_deg"]), float(r["lon_deg"]), lat0, lon0) for r in rows if r["target_id"] == target]
        ax.scatter([p[0] for p in xy], [p[1] for p in xy], s=2, alpha=0.5, label=f"target {target} estimates")
    tracks_csv = os.path.join(args.dir, "tracks.csv")
    if os.path.exists(tracks_csv):
        tracks = read_rows(tracks_csv)
        for target in sorted({r["target_id"] for r in tracks}):
            xy = [local_xy(float(r["lat_deg"]), float(r["lon_deg"]), lat0, lon0) for r in tracks if r["target_id"] == target]
            ax.plot([p[0] for p in xy], [p[1] for p in xy], color="k", lw=1.2)
            ax.plot([xy[-1][0]], [xy[-1][1]], marker="o", color="k", ms=3)
        ax.plot([], [], color="k", lw=1.2, marker="o", ms=1.5, label="tracks (dot: latest)")
    has_truth = bool(args.truth and os.path.exists(args.truth))
    if has_truth:
        truth = read_rows(args.truth)
        for i, target in enumerate(sorted({r["target_id"] for r in truth})):
            xy = [local_xy(float(r["lat_deg"]), float(r["lon_deg"]), lat0, lon0) for r in truth if r["target_id"] == target]
            label = "truth" if i == 0 else None
            if len(xy) == 1:
                ax.scatter([xy[0][0]], [xy[0][1]], marker="x", color="g", s=25, label=label)
            else:
                ax.plot([p[0] for p in xy], [p[1] for p in xy], color="g", lw=0.8, ls="--", label=label)
    ax.set_aspect("equal")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_title("Estimates and tracks vs truth" if has_truth else "Estimates and tracks")
    ax.legend(fontsize=7, markerscale=4)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(args.dir, "map.png"))
    made.append("map.png")
    filter_csv = os.path.join(args.dir, "filter.csv")
    if os.path.exists(filter_csv):
        f = read_rows(filter_csv)
        t0 = float(f[0]["stamp"])
        t = [float(r["stamp"]) - t0 for r in f]
        fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
        for ax, name in zip(axes, ("heading", "pitch", "roll")):
            raw = [float(r[name + "_deg"]) for r in f]
            filt = [float(r["filtered_" + name + "_deg"]) for r in f]
            if name == "heading":  # unwrap around the first value for display
                ref = raw[0]
                raw = [ref + ((v - ref + 180) % 360 - 180) for v in raw]
                filt = [ref + ((v - ref + 180) % 360 - 180) for v in filt]
            ax.plot(t, raw, lw=0.5, color="0.6", label="measured")
            ax.plot(t, filt, lw=1.0, color="C3", label="filtered")
            ax.set_ylabel(f"LOS {name} (°)")
            ax.grid(True, alpha=0.3)
        axes[0].legend(fontsize=8)
        axes[-1].set_xlabel("time (s)")
        fig.suptitle("Line-of-sight attitude: measured vs adaptive Kalman filter")
        fig.tight_layout()
        save(fig, os.path.join(args.dir, "filter_angles.png"))
        made.append("filter_angles.png")
    if not args.quiet:
        print("plots: " + ", ".join(os.path.join(args.dir, m) for m in made), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
