#!/usr/bin/python3
"""Plots of a `seageo process` run: error histogram, error vs range, map of the
estimates, tracks and truth, filter angles. Reads the plot data seageo gathered while
it ran (JSON on standard input, see plot_data.h) and writes PNGs into DIR; it reads
no results file, so it costs the same whatever the run's length or input format.
Debian's python3-matplotlib and python3-numpy."""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402

from plot_common import arguments, run, save  # noqa: E402

EARTH_RADIUS_M = 6371008.8  # for plotting offsets only; the numbers come from seageo


def hemisphere(value, positive, negative):
    return f"{abs(value):.5f}° {positive if value >= 0 else negative}"


class LocalFrame:
    """East/north metres from an origin, equirectangular: exact enough to draw a few
    tens of kilometres (the positions themselves come from seageo)."""

    def __init__(self, lat0, lon0):
        self.lat0, self.lon0 = lat0, lon0
        self.cos0 = math.cos(math.radians(lat0))

    def xy(self, lat, lon):
        lat, lon = np.asarray(lat, dtype=float), np.asarray(lon, dtype=float)
        dlon = (lon - self.lon0 + 180.0) % 360.0 - 180.0
        return (np.radians(dlon) * EARTH_RADIUS_M * self.cos0, np.radians(lat - self.lat0) * EARTH_RADIUS_M)

    def label(self):
        return f"origin {hemisphere(self.lat0, 'N', 'S')}, {hemisphere(self.lon0, 'E', 'W')}"


def error_histogram(data, out_dir):
    e = data["errors"]
    edges, counts = np.array(e["edges"]), np.array(e["counts"])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.bar(edges[:-1], counts, width=np.diff(edges), align="edge", color="#3070b0", linewidth=0)
    for value, style, name in ((e["p50"], ":", "median"), (e["p95"], "--", "p95")):
        ax.axvline(value, color="k", linestyle=style, label=f"{name} {value:.2f} m (as report.md)")
    ax.set_xlabel("horizontal error vs truth (m)")
    ax.set_ylabel("detections per bin")
    beyond = f"; {e['above']} beyond {edges[-1]:.1f} m" if e["above"] else ""
    ax.set_title(f"Error histogram ({e['count']:,} detections{beyond})")
    ax.legend(loc="upper right")
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(out_dir, "error_histogram.png"))
    plt.close(fig)


def error_vs_range(data, out_dir):
    points = np.array(data["error_vs_range"]["points"], dtype=float).reshape(-1, 2)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    every = data["error_vs_range"]["every"]
    note = "every detection" if every == 1 else f"every {every}th detection"
    ax.scatter(points[:, 0] / 1000, points[:, 1], s=3, alpha=0.3, linewidths=0, color="#3070b0",
               rasterized=True, label=f"detections ({note})")
    # The report's own range bins (its numbers, not the thinned points'), drawn over the
    # part of each bin that holds detections.
    lo, hi = (points[:, 0].min(), points[:, 0].max()) if len(points) else (0.0, 1.0)
    for b in data["range_bins"]:
        if b["count"] == 0:
            continue
        x0, x1 = max(b["from_m"], lo) / 1000, min(b["to_m"], hi) / 1000
        for key, style in (("p50", "-"), ("p95", "--")):
            ax.plot([x0, x1], [b[key], b[key]], style, color="k", lw=1.5)
            ax.annotate(f"{key} {b[key]:.2f} m", (x1, b[key]), xytext=(3, 2), textcoords="offset points", fontsize=7)
    ax.plot([], [], "-", color="k", lw=1.5, label="median of the report's range bin")
    ax.plot([], [], "--", color="k", lw=1.5, label="p95 of the report's range bin")
    ax.set_xlim(lo / 1000 - 0.02 * (hi - lo) / 1000, hi / 1000 + 0.12 * (hi - lo) / 1000 + 1e-3)
    ax.set_xlabel("ground range to target (km)")
    ax.set_ylabel("horizontal error (m)")
    ax.set_title("Error vs range")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    save(fig, os.path.join(out_dir, "error_vs_range.png"))
    plt.close(fig)


def zoom_box(frame, targets, margin=0.15, least_half_m=25.0):
    """The square that holds 99 % of every target's estimates and its CEP95 circle."""
    xs, ys = [], []
    for t in targets:
        if t["points"]:
            p = np.array(t["points"], dtype=float)
            x, y = frame.xy(p[:, 1], p[:, 2])
            xs += [np.percentile(x, 0.5), np.percentile(x, 99.5)]
            ys += [np.percentile(y, 0.5), np.percentile(y, 99.5)]
        mx, my = frame.xy(*t["mean"])
        xs += [mx - t["cep95_m"], mx + t["cep95_m"]]
        ys += [my - t["cep95_m"], my + t["cep95_m"]]
    cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
    half = max(max(xs) - min(xs), max(ys) - min(ys), 2 * least_half_m) / 2 * (1 + margin)
    return cx - half, cx + half, cy - half, cy + half


def scaled(extent_m):
    """(divisor, unit) that keeps the axis numbers readable."""
    return (1000.0, "km") if extent_m > 5000 else (1.0, "m")


def map_plot(data, out_dir):
    targets = data["targets"]
    if targets:
        lat0 = float(np.mean([t["mean"][0] for t in targets]))
        lon0 = float(np.degrees(np.arctan2(np.mean([math.sin(math.radians(t["mean"][1])) for t in targets]),
                                           np.mean([math.cos(math.radians(t["mean"][1])) for t in targets]))))
    else:
        lat0, lon0 = data["platform"][0]
    frame = LocalFrame(round(lat0, 5), round(lon0, 5))
    fig, (overview, zoom) = plt.subplots(1, 2, figsize=(14, 6.8), gridspec_kw={"width_ratios": [1, 1.25]})
    box = zoom_box(frame, targets) if targets else None

    # Overview: platform track, where the targets are, and the zoomed square.
    platform = np.array(data["platform"], dtype=float).reshape(-1, 2)
    px, py = frame.xy(platform[:, 0], platform[:, 1]) if len(platform) else (np.array([]), np.array([]))
    extent = max(np.ptp(px) if len(px) else 0, np.ptp(py) if len(py) else 0, (box[1] - box[0]) if box else 1)
    div, unit = scaled(extent)
    # The area searched (coverage.geojson's union): filled, holes outlined.
    for polygon in data.get("coverage", []):
        for k, ring in enumerate(polygon):
            r = np.array(ring, dtype=float).reshape(-1, 2)
            rx, ry = frame.xy(r[:, 0], r[:, 1])
            if k == 0:
                overview.fill(rx / div, ry / div, color="C0", alpha=0.15, lw=0)
            overview.plot(rx / div, ry / div, color="C0", lw=0.5, alpha=0.6)
    overview.plot(px / div, py / div, color="0.55", lw=1, label="platform track")
    if len(px):
        overview.plot(px[0] / div, py[0] / div, "o", color="0.55", ms=5, label="platform start")
    for t in targets:
        mx, my = frame.xy(*t["mean"])
        overview.plot(mx / div, my / div, "o", color="C3", ms=4, zorder=3)
    if box:
        overview.add_patch(Rectangle((box[0] / div, box[2] / div), (box[1] - box[0]) / div, (box[3] - box[2]) / div,
                                     fill=False, color="C3", lw=1.2, zorder=4))
    overview.set_aspect("equal", adjustable="datalim")
    overview.set_xlabel(f"east ({unit}), {frame.label()}")
    overview.set_ylabel(f"north ({unit})")
    overview.set_title("Overview: platform, area searched and targets (red square: right panel)")
    overview.grid(True, alpha=0.3)
    overview.legend(handles=[Line2D([], [], color="0.55", lw=1, label="platform track"),
                             Line2D([], [], color="0.55", marker="o", ls="", ms=5, label="platform start"),
                             Line2D([], [], color="C3", marker="o", ls="", ms=4, label="target (mean estimate)"),
                             Patch(facecolor="C0", alpha=0.15, edgecolor="C0", label="area searched")],
                    loc="upper right", fontsize=8, framealpha=0.9)

    # Zoom: truth under the estimates (coloured by time), means, CEP95 circles, tracks.
    handles = []
    truth = data["truth"]
    for i, t in enumerate(truth):
        p = np.array(t["points"], dtype=float).reshape(-1, 2)
        x, y = frame.xy(p[:, 0], p[:, 1])
        if len(p) == 1:
            # Under the estimates a wide ring; over them a small cross, so the point shows.
            zoom.plot(x, y, "o", mfc="none", mec="#00a000", mew=2.0, ms=13, zorder=1)
            zoom.plot(x, y, "x", color="#006000", mew=1.0, ms=5, zorder=5)
        else:  # a wide band under the estimates, a thin dashed line over them
            zoom.plot(x, y, color="#00a000", lw=3, alpha=0.5, zorder=1, solid_capstyle="round")
            zoom.plot(x, y, color="#006000", lw=0.8, ls="--", zorder=5)
    if any(len(t["points"]) == 1 for t in truth):
        handles.append(Line2D([], [], marker="o", ls="", mfc="none", mec="#00a000", mew=2, ms=9, label="truth (×)"))
    if any(len(t["points"]) > 1 for t in truth):
        handles.append(Line2D([], [], color="#00a000", lw=3, alpha=0.5, label="truth track"))
    t_max = max((p[0] for t in targets for p in t["points"]), default=0.0)
    per_unit, unit_name = (60.0, "minutes") if t_max >= 120 else (1.0, "seconds")  # the colour bar's time unit
    scatter = None
    thinned = any(t["every"] > 1 for t in targets)
    for t in targets:
        if not t["points"]:
            continue
        p = np.array(t["points"], dtype=float)
        x, y = frame.xy(p[:, 1], p[:, 2])
        scatter = zoom.scatter(x, y, c=p[:, 0] / per_unit, cmap="viridis", vmin=0, vmax=max(t_max / per_unit, 1e-3),
                               s=4, linewidths=0, alpha=0.6, zorder=2, rasterized=True)
    handles.append(Line2D([], [], marker="o", ls="", color="#3a8f8a", ms=4,
                          label="estimates" + (" (thinned)" if thinned else "")))
    circle = np.linspace(0, 2 * math.pi, 73)
    moving = {t["id"] for t in truth if len(t["points"]) > 1}
    for t in targets:
        mx, my = frame.xy(*t["mean"])
        if t["id"] in moving:  # a mean of a moving target says nothing: its id only
            zoom.annotate(str(t["id"]), (mx, my), fontsize=9, zorder=6)
            continue
        r = t["cep95_m"]
        zoom.plot(mx + r * np.sin(circle), my + r * np.cos(circle), color="k", lw=0.9, ls="--", zorder=4)
        zoom.plot(mx, my, "+", color="k", ms=9, mew=1.5, zorder=5)
        zoom.annotate(str(t["id"]), (mx + 0.71 * r, my + 0.71 * r), fontsize=9, zorder=6,
                      bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8})
    if targets:
        handles.append(Line2D([], [], marker="+", ls="--", color="k", ms=9, lw=0.9,
                              label="mean estimate and mean CEP95 circle"))
    for t in data["tracks"]:
        p = np.array(t["points"], dtype=float).reshape(-1, 2)
        if len(p):
            x, y = frame.xy(p[:, 0], p[:, 1])
            zoom.plot(x, y, color="C3", lw=1.2, zorder=3)
            zoom.plot(x[-1:], y[-1:], "o", color="C3", ms=4, zorder=3)
    if data["tracks"]:
        handles.append(Line2D([], [], color="C3", lw=1.2, marker="o", ms=4, label="track (dot: latest)"))
    if box:
        zoom.set_xlim(box[0], box[1])
        zoom.set_ylim(box[2], box[3])
    zoom.set_aspect("equal")
    zoom.set_xlabel(f"east (m), {frame.label()}")
    zoom.set_ylabel("north (m)")
    count = sum(t["count"] for t in targets)
    zoom.set_title(f"Targets: {count:,} estimates" + (" vs truth" if truth else ""))
    zoom.grid(True, alpha=0.3)
    zoom.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=2, fontsize=8, frameon=False)
    if scatter is not None:
        start = data.get("start_time", "")
        fig.colorbar(scatter, ax=zoom, shrink=0.85, label=f"{unit_name} since {start.replace('T', ' ').rstrip('Z')} UTC")
    fig.tight_layout()
    save(fig, os.path.join(out_dir, "map.png"), tight=True)  # the legend is below the axes
    plt.close(fig)


def filter_angles(data, out_dir):
    f = data["filter"]
    t, measured, filtered = np.array(f["t"]), np.array(f["measured"]), np.array(f["filtered"])
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for k, (ax, name) in enumerate(zip(axes, ("heading", "pitch", "roll"))):
        raw, filt = measured[:, k], filtered[:, k]
        if name == "heading":  # unwrap around the first value for display
            ref = raw[0]
            raw = ref + (raw - ref + 180) % 360 - 180
            filt = ref + (filt - ref + 180) % 360 - 180
        ax.plot(t, raw, lw=0.5, color="0.6", label="measured")
        ax.plot(t, filt, lw=1.0, color="C3", label="filtered")
        ax.set_ylabel(f"LOS {name} (°)")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper right")
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("Line-of-sight attitude: measured vs adaptive Kalman filter")
    fig.tight_layout()
    save(fig, os.path.join(out_dir, "filter_angles.png"))
    plt.close(fig)


def klv_consistency(data, out_dir):
    rows = np.array([[np.nan if v is None else v for v in r] for r in data["klv"]], dtype=float)
    t, distance, slant = rows[:, 0], rows[:, 1], rows[:, 2]
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    axes[0].plot(t, distance, lw=0.8, color="C0")
    axes[0].set_ylabel("frame centre:\nours → producer's (m)")
    axes[1].plot(t, slant, lw=0.8, color="C1")
    axes[1].axhline(0.0, color="0.5", lw=0.5)
    axes[1].set_ylabel("slant range:\nours − producer's (m)")
    axes[1].set_xlabel("time since the first packet (s)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.suptitle("MISB ST 0601: the producer's frame centre and slant range beside ours")
    fig.tight_layout()
    save(fig, os.path.join(out_dir, "klv_consistency.png"))
    plt.close(fig)


def main():
    args = arguments(__doc__, "dir", "the output directory of seageo process")
    raw = sys.stdin.read()
    if not raw:  # seageo started this script, then the run failed: nothing to draw
        return 0
    data = json.loads(raw)
    made = []
    if not data["targets"]:
        if not args.quiet:
            print("plot_results: no located detections, no plots", file=sys.stderr)
        return 0
    if data["errors"]["count"]:
        error_histogram(data, args.dir)
        error_vs_range(data, args.dir)
        made += ["error_histogram.png", "error_vs_range.png"]
    map_plot(data, args.dir)
    made.append("map.png")
    if "filter" in data:
        filter_angles(data, args.dir)
        made.append("filter_angles.png")
    if data.get("klv"):
        klv_consistency(data, args.dir)
        made.append("klv_consistency.png")
    if not args.quiet:
        print("plots: " + ", ".join(os.path.join(args.dir, m) for m in made), file=sys.stderr)
    return 0


if __name__ == "__main__":
    run(main)
