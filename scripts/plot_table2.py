#!/usr/bin/python3
"""Draws table2.png (max power loss against thrust reduction, ours beside the paper's Table II)
from DIR/table2.csv.   Usage: scripts/plot_table2.py DIR"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER = [(500, 2.35, 0.0750), (475, 7.23, 0.2175), (450, 12.12, 0.3826), (425, 16.99, 0.5382)]


def main():
    folder = sys.argv[1]
    with open(os.path.join(folder, "table2.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["thrust_ref_kN"] != "none"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([float(r["thrust_reduction_pct"]) for r in rows],
            [float(r["max_power_loss_MW"]) for r in rows], "o-", label="this plant")
    for r in rows:
        ax.annotate(r["thrust_ref_kN"] + " kN", (float(r["thrust_reduction_pct"]), float(r["max_power_loss_MW"])),
                    fontsize=7, textcoords="offset points", xytext=(4, -10))
    ax.plot([p[1] for p in PAPER], [p[2] for p in PAPER], "s--", label="paper, Table II (SOWFA)")
    ax.set_xlabel("thrust reduction [%]")
    ax.set_ylabel("max power loss [MW]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "table2.png"), dpi=110)


if __name__ == "__main__":
    main()
