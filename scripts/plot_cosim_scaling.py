#!/usr/bin/python3
"""Draws the PNG of a cosim_scaling run (bench/cosim/cosim_scaling.cpp, its --json file).

Usage: scripts/plot_cosim_scaling.py RUN.json OUT.png

Left: real-time factor against the farm size, per mode (relay solid, ramp dotted, dispatch
dashed), with the targets (1 turbine > 300x, 10 > 50x, 100 > 5x). Right: the step's median and 99th
percentile over DDS, with the ping-pong round trip of each vendor at 1 turbine.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"inproc": "tab:gray", "lockstep": "tab:olive", "cyclone": "tab:blue",
           "fast": "tab:red", "mixed": "tab:purple"}
TARGETS = {1: 300, 10: 50, 100: 5}  # real-time factor targets
RUN_KEYS = ("turbines", "mode", "references", "step_p50_ms", "step_p99_ms")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    try:
        with open(sys.argv[1]) as f:
            run = json.load(f)
    except OSError as e:
        sys.exit(f"{sys.argv[1]}: cannot read it ({e.strerror})")
    except ValueError as e:
        sys.exit(f"{sys.argv[1]}: not a cosim_scaling --json file ({e})")
    try:
        runs = [r for r in run.get("runs", []) if r["ok"] and r["stepping_s"] > 0]
        for r in runs:
            if "simulated_s" not in r:  # written before each run recorded it: one duration
                r["simulated_s"] = run["duration_s"]
            missing = [k for k in RUN_KEYS if k not in r]
            if missing:
                raise KeyError(missing[0])
        pings = [p for p in run.get("ping_pong", [])
                 if p["ok"] and p["echo"] == "receive" and p["rtt_p50_ms"] > 0]
    except (KeyError, TypeError, AttributeError) as e:
        sys.exit(f"{sys.argv[1]}: not a cosim_scaling --json file (no {e} in a run)")
    if not runs:
        sys.exit(f"{sys.argv[1]}: no completed run to plot")

    fig, (rtf_ax, step_ax) = plt.subplots(1, 2, figsize=(13, 5.5))
    for mode in COLOURS:
        for refs, style in (("relay", "-"), ("ramp", ":"), ("dispatch", "--")):
            rows = sorted((r for r in runs if r["mode"] == mode and r["references"] == refs),
                          key=lambda r: r["turbines"])
            if not rows:
                continue
            n = [r["turbines"] for r in rows]
            label = f"{mode}, {refs}"
            rtf_ax.plot(n, [r["simulated_s"] / r["stepping_s"] for r in rows], style, marker="o",
                        color=COLOURS[mode], label=label)
            if mode in ("inproc", "lockstep"):
                continue
            step_ax.plot(n, [r["step_p50_ms"] for r in rows], style, marker="o",
                         color=COLOURS[mode], label=f"{label}: p50")
            step_ax.plot(n, [r["step_p99_ms"] for r in rows], style, marker="^", alpha=0.4,
                         color=COLOURS[mode], label=f"{label}: p99")
    sizes = sorted({r["turbines"] for r in runs})
    shown = [(n, t) for n, t in TARGETS.items() if n in sizes]
    if shown:
        rtf_ax.scatter([n for n, _ in shown], [t for _, t in shown], marker="_", s=900,
                       color="black", linewidths=3, zorder=5, label="target")
    for p in pings if 1 in sizes else []:  # the floor of a 1-turbine step
        step_ax.scatter([1], [p["rtt_p50_ms"]], marker="*", s=150, zorder=5,
                        color=COLOURS.get(p["vendor"], "black"),
                        label=f"{p['vendor']} ping-pong RTT p50")

    for ax in (rtf_ax, step_ax):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(sizes)
        ax.set_xticklabels([str(n) for n in sizes])
        ax.set_xlabel("turbines")
        ax.grid(True, which="both", alpha=0.3)
    rtf_ax.set_ylabel("real-time factor (simulated s / wall s)")
    rtf_ax.set_title("Lock-step co-simulation speed, 0.05 s step (DDS: a process per agent)")
    rtf_ax.legend(fontsize=7, ncol=2)
    step_ax.set_ylabel("step time, ms")
    step_ax.set_title("Per-step latency over DDS")
    step_ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    try:
        fig.savefig(sys.argv[2], dpi=110)
    except OSError as e:
        sys.exit(f"{sys.argv[2]}: cannot write the plot ({e})")


if __name__ == "__main__":
    main()
