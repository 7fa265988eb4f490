#!/usr/bin/python3
"""Heat maps of `seageo analyze montecarlo`: median and p95 relative error over slant
range × platform height. Reads montecarlo.csv, writes heatmap_median.png and
heatmap_p95.png beside it (Debian's python3-matplotlib)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


from plot_common import save  # noqa: E402


def main(path):
    rows = list(csv.DictReader(open(path)))
    ranges = sorted({float(r["slant_range_m"]) for r in rows})
    heights = sorted({float(r["height_m"]) for r in rows})
    out_dir = os.path.dirname(os.path.abspath(path))
    for key, title, name in (("median_rel_error", "median", "heatmap_median.png"),
                             ("p95_rel_error", "95th percentile", "heatmap_p95.png")):
        grid = [[float("nan")] * len(ranges) for _ in heights]
        impossible = {}
        for r in rows:
            i, j = heights.index(float(r["height_m"])), ranges.index(float(r["slant_range_m"]))
            if r.get("impossible"):
                impossible[(i, j)] = r["impossible"]
            else:
                grid[i][j] = 100 * float(r[key])
        fig, ax = plt.subplots(figsize=(7, 4))
        image = ax.imshow(grid, origin="lower", cmap="viridis", aspect="auto")
        ax.set_xticks(range(len(ranges)), [f"{r / 1000:g}" for r in ranges])
        ax.set_yticks(range(len(heights)), [f"{h:g}" for h in heights])
        ax.set_xlabel("slant range (km)")
        ax.set_ylabel("platform height (m)")
        for i, row in enumerate(grid):
            for j, value in enumerate(row):
                if value == value:
                    ax.text(j, i, f"{value:.2f}", ha="center", va="center", color="w", fontsize=8)
                elif (i, j) in impossible:
                    ax.text(j, i, impossible[(i, j)].replace(" the ", "\n"), ha="center", va="center",
                            color="0.3", fontsize=6)
        fig.colorbar(image, ax=ax, label="relative error (%)")
        ax.set_title(f"Relative error, {title} (%)")
        fig.tight_layout()
        save(fig, os.path.join(out_dir, name))
    print("heat maps: " + os.path.join(out_dir, "heatmap_median.png") + ", heatmap_p95.png", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
