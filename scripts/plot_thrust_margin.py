#!/usr/bin/python3
"""Draws thrust_margin.png from a thrust-margin study's thrust_margin.csv.

Usage: scripts/plot_thrust_margin.py STUDY_DIR

Four panels against the margin tracked below the limit: the peak thrust over the limit, the
share of the run above 1.02 F_ref, the tower-base DEL and the energy lost against margin 0.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    with open(os.path.join(folder, "thrust_margin.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    m = [100 * float(r["margin"]) for r in rows]
    panels = [
        ("peak thrust / limit", [float(r["peak_thrust_over_limit"]) for r in rows], "-"),
        ("time above 1.02 F_ref", [100 * float(r["fraction_above_2pct"]) for r in rows], "% of run"),
        ("tower-base DEL", [float(r["tower_base_DEL_kNm"]) / 1e3 for r in rows], "MN m"),
        ("energy lost against margin 0", [1e3 * float(r["energy_lost_MWh"]) for r in rows], "kWh"),
    ]
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    for ax, (title, y, unit) in zip(axes.flat, panels):
        ax.plot(m, y, "o-")
        ax.set_title(title, fontsize=9, loc="left")
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
    axes[0][0].axhline(1.10, ls="--", color="k", lw=0.8)
    axes[0][1].axhline(5.0, ls="--", color="k", lw=0.8)
    for ax in axes[1]:
        ax.set_xlabel("thrust margin [% of the limit]")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "thrust_margin.png"), dpi=110)


if __name__ == "__main__":
    main()
