#!/usr/bin/python3
"""Draws the PNG plots of a results folder from its timeseries.csv.

Usage: scripts/plot_results.py RESULTS_DIR

Writes overview.png (wind, rotor speed, pitch, power, thrust, tower-base moment against time).
Channels that a run does not have are skipped, so the same script serves every kind of run.
Uses Debian's matplotlib with the Agg backend (no display needed).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_columns(path):
    with open(path, newline="") as f:
        rows = csv.reader(f)
        names = next(rows)
        cols = {n: [] for n in names}
        for row in rows:
            for n, v in zip(names, row):
                cols[n].append(float(v))
    return cols


def shown_limit(limit, thrust):
    """The limit where it is one: NaN where it is off (infinite, or a placeholder such as 1e9 kN
    far above any thrust), so the thrust axis stays readable."""
    cap = 5.0 * max(abs(f) for f in thrust) if thrust else math.inf
    return [v if math.isfinite(v) and v <= cap else math.nan for v in limit]


PANELS = [
    ("Wind", [("Wind_m_s", "wind"), ("WindEst_m_s", "estimated")], "m/s"),
    ("Rotor speed", [("RotSpeed_rpm", "rotor")], "rpm"),
    ("Blade pitch", [("BldPitch_deg", "pitch"), ("BldPitchC_deg", "command")], "deg"),
    ("Power", [("GenPwr_kW", "generated"), ("PwrRef_kW", "reference"), ("PwrDem_kW", "demanded")], "kW"),
    ("Thrust", [("RotThrust_kN", "true"), ("ThrustEst_kN", "estimated"), ("ThrustLim_kN", "limit")], "kN"),
    ("Controller mode (1 = thrust tracking)", [("Mode", "mode")], "-"),
    ("Tower-base fore-aft moment", [("TwrBsMyt_kNm", "moment")], "kN m"),
]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    cols = read_columns(os.path.join(folder, "timeseries.csv"))
    t = cols["Time_s"]
    panels = [p for p in PANELS if any(c in cols for c, _ in p[1])]
    fig, axes = plt.subplots(len(panels), 1, figsize=(10, 2.1 * len(panels)), sharex=True)
    for ax, (title, channels, unit) in zip(axes, panels):
        for name, label in channels:
            if name not in cols:
                continue
            if name == "ThrustLim_kN":
                lim = shown_limit(cols[name], cols.get("RotThrust_kN", []))
                if all(math.isnan(v) for v in lim):
                    continue
                ax.plot(t, lim, "--", lw=1.0, color="k", label=label)
                ax.fill_between(t, lim, [1.02 * v for v in lim], color="r", alpha=0.2, lw=0,
                                label="+2 %")
                continue
            style = "--" if label in ("limit", "reference") else "-"
            ax.plot(t, cols[name], style, lw=1.0, label=label)
        ax.set_ylabel(unit)
        ax.set_title(title, fontsize=9, loc="left")
        ax.grid(alpha=0.3)
        if sum(1 for c, _ in channels if c in cols) > 1:
            ax.legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "overview.png"), dpi=110)


if __name__ == "__main__":
    main()
