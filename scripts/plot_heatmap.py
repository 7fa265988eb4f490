#!/usr/bin/python3
"""Heat maps of `seageo analyze montecarlo`: median and p95 relative error over slant
range × platform height, on a logarithmic colour scale (the errors span decades).
Impossible geometries are labelled with the reason; a cell whose draws sometimes
missed the sea says how many. Reads montecarlo.csv, writes heatmap_median.png and
heatmap_p95.png beside it (Debian's python3-matplotlib)."""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

from plot_common import arguments, run, save  # noqa: E402


def main():
    args = arguments(__doc__, "csv", "montecarlo.csv of seageo analyze montecarlo")
    with open(args.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    ranges = sorted({float(r["slant_range_m"]) for r in rows})
    heights = sorted({float(r["height_m"]) for r in rows})
    out_dir = os.path.dirname(os.path.abspath(args.csv))
    cell = {(heights.index(float(r["height_m"])), ranges.index(float(r["slant_range_m"]))): r for r in rows}
    for key, title, name in (("median_rel_error", "median", "heatmap_median.png"),
                             ("p95_rel_error", "95th percentile", "heatmap_p95.png")):
        grid = [[math.nan] * len(ranges) for _ in heights]
        for (i, j), r in cell.items():
            if not r["impossible"] and int(r["samples"]) > 0:
                grid[i][j] = 100 * float(r[key])
        values = [v for row in grid for v in row if v == v and v > 0]
        fig, ax = plt.subplots(figsize=(1.6 + 1.1 * len(ranges), 1.6 + 0.75 * len(heights)))
        norm = LogNorm(vmin=min(values), vmax=max(values) * (1.0001 if len(set(values)) == 1 else 1)) if values else None
        masked = [[v if v == v and v > 0 else math.nan for v in row] for row in grid]
        image = ax.imshow(masked, origin="lower", cmap="viridis", norm=norm, aspect="auto")
        ax.set_facecolor("0.92")  # impossible cells
        ax.set_xticks(range(len(ranges)), [f"{r / 1000:g}" for r in ranges])
        ax.set_yticks(range(len(heights)), [f"{h:g}" for h in heights])
        ax.set_xlabel("slant range (km)")
        ax.set_ylabel("platform height (m)")
        for (i, j), r in cell.items():
            if r["impossible"]:
                ax.text(j, i, r["impossible"].replace(" the ", "\nthe "), ha="center", va="center", color="0.3",
                        fontsize=6)
                continue
            missed, samples = int(r["missed"]), int(r["samples"])
            value = grid[i][j]
            label = f"{value:.3g} %" if value == value else "no draw\nmet the sea"
            if missed:
                label += f"\n{missed} of {missed + samples}\nmissed the sea"
            dark = value == value and norm is not None and norm(value) < 0.6
            ax.text(j, i, label, ha="center", va="center", color="w" if dark else "k", fontsize=7)
        if norm is not None:
            bar = fig.colorbar(image, ax=ax, label="relative error (%, log scale)")
            ticks = [m * 10.0 ** e for e in range(-3, 4) for m in (1, 2, 5) if norm.vmin <= m * 10.0 ** e <= norm.vmax]
            bar.set_ticks(ticks, labels=[f"{t:g}" for t in ticks])
            bar.minorticks_off()
        ax.set_title(f"Relative error, {title}")
        fig.tight_layout()
        save(fig, os.path.join(out_dir, name), tight=True)
        plt.close(fig)
    if not args.quiet:
        print("heat maps: " + os.path.join(out_dir, "heatmap_median.png") + ", heatmap_p95.png", file=sys.stderr)
    return 0


if __name__ == "__main__":
    run(main)
