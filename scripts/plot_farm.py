#!/usr/bin/python3
"""Draws the PNG plots of a farm results folder.

Usage: scripts/plot_farm.py RESULTS_DIR

farm.png:   farm power against the sum of references and the available power, and each
            turbine's power and thrust (with its limit when it has one) against time.
layout.png: the turbines, the wind direction and their wakes (from wake_field.csv, the hub-height
            wind of the wake model at the end of the run, when the run wrote it).
"""
import csv
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = csv.reader(f)
        names = next(rows)
        cols = {n: [] for n in names}
        for row in rows:
            for n, v in zip(names, row):
                try:
                    cols[n].append(float(v))
                except ValueError:
                    cols[n].append(v)
    return cols


def main():
    folder = sys.argv[1]
    farm = read(os.path.join(folder, "farm.csv"))
    turbines = sorted(glob.glob(os.path.join(folder, "turbine_*.csv")))
    t = farm["Time_s"]
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    axes[0].plot(t, [p / 1e3 for p in farm["FarmPwr_kW"]], label="farm power")
    axes[0].plot(t, [p / 1e3 for p in farm["FarmPwrRef_kW"]], "--", label="sum of references")
    axes[0].plot(t, [p / 1e3 for p in farm["FarmPwrAvail_kW"]], ":", label="available (estimated)")
    axes[0].set_ylabel("MW")
    axes[0].legend(fontsize=7)
    for path in turbines:
        c = read(path)
        label = os.path.basename(path)[8:10].lstrip("0")
        axes[1].plot(c["Time_s"], [p / 1e3 for p in c["GenPwr_kW"]], lw=1, label="T" + label)
        line, = axes[2].plot(c["Time_s"], c["RotThrust_kN"], lw=1, label="T" + label)
        if "ThrustLim_kN" in c:
            # Off (infinite, or a placeholder far above any thrust): not drawn, so the axis stays
            # readable; on: the limit and its +2 % band.
            cap = 5.0 * max(abs(f) for f in c["RotThrust_kN"])
            lim = [v if math.isfinite(v) and v <= cap else math.nan for v in c["ThrustLim_kN"]]
            if not all(math.isnan(v) for v in lim):
                axes[2].plot(c["Time_s"], lim, "--", lw=0.8, color=line.get_color())
                axes[2].fill_between(c["Time_s"], lim, [1.02 * v for v in lim],
                                     color=line.get_color(), alpha=0.2, lw=0)
    axes[1].set_ylabel("power [MW]")
    axes[2].set_ylabel("thrust [kN]")
    axes[1].legend(fontsize=7, ncol=5)
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "farm.png"), dpi=110)

    layout = read(os.path.join(folder, "layout.csv"))
    fig, ax = plt.subplots(figsize=(8, 5))
    field = os.path.join(folder, "wake_field.csv")
    if os.path.exists(field):
        w = read(field)
        xs = sorted(set(w["x_m"]))
        ys = sorted(set(w["y_m"]))
        grid = {(x, y): u for x, y, u in zip(w["x_m"], w["y_m"], w["wind_m_s"])}
        z = [[grid[(x, y)] for x in xs] for y in ys]
        pc = ax.pcolormesh(xs, ys, z, shading="auto", cmap="viridis")
        fig.colorbar(pc, ax=ax, label="hub-height wind [m/s]", shrink=0.6)
    direction = farm["WindDir_deg"][-1]
    theta = math.radians(270.0 - direction)  # blowing towards
    for x, y, d, i in zip(layout["x_m"], layout["y_m"], layout["rotor_diameter_m"], layout["id"]):
        dx, dy = -math.sin(theta) * d / 2, math.cos(theta) * d / 2
        ax.plot([x - dx, x + dx], [y - dy, y + dy], "w-", lw=2.5)
        ax.annotate(str(int(i)), (x, y), color="white", fontsize=8, xytext=(4, 4), textcoords="offset points")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"layout, wind from {direction:.0f} deg", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "layout.png"), dpi=110)


if __name__ == "__main__":
    main()
