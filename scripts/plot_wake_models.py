#!/usr/bin/python3
"""Draws wake_models.png (row power against row, one line per wake model and rotor grid) from
DIR/wake_models.csv, written by `farmsim study wake-models`.   Usage: scripts/plot_wake_models.py DIR"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

STYLE = {"gauss": "tab:blue", "jensen": "tab:orange", "empirical_gauss": "tab:green"}


def main():
    folder = sys.argv[1]
    with open(os.path.join(folder, "wake_models.csv")) as f:
        rows = list(csv.DictReader(f))
    series = {}
    for r in rows:
        key = (r["model"], r["grid"], int(r["rotor_points"]))
        series.setdefault(key, []).append((int(r["row"]), float(r["power_ratio"])))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for (model, grid, n), pts in sorted(series.items()):
        cubature = grid == "turbine_cubature_grid"
        label = f"{model}, {'cubature ' + str(n) if cubature else str(n) + 'x' + str(n)}"
        ax.plot([p[0] for p in pts], [p[1] for p in pts], ("--" if cubature else "-"),
                marker="o" if cubature else "s", markersize=3, color=STYLE.get(model, "k"),
                alpha=min(1.0, 0.4 + 0.1 * n), label=label)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("row (along the main direction)")
    ax.set_ylabel("row power / first row's")
    ax.set_title("Row power by wake model and rotor grid (direction-averaged)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=3)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "wake_models.png"), dpi=120)


if __name__ == "__main__":
    main()
