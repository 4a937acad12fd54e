#!/usr/bin/python3
"""scripts/plot_cosim_scaling.py on a small cosim_scaling --json file: it draws a PNG of the
expected size with the Cyclone lines on it (also from a file of the older format, with one
duration for every run), and a file it cannot read, one that is not such a JSON, one without any
completed run, or an output it cannot write, ends with an error naming the file (exit 1).
"""
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

CYCLONE_RGB = (0x1F / 255, 0x77 / 255, 0xB4 / 255)  # tab:blue, the script's Cyclone colour


def run_record(turbines, mode, references, step_ms, ok=True):
    steps = 600
    return {"turbines": turbines, "mode": mode, "references": references, "ok": ok,
            "steps": steps, "simulated_s": 30.0, "stepping_s": steps * step_ms * 1e-3,
            "step_p50_ms": step_ms, "step_p99_ms": 2 * step_ms}


def plot(script, json_path, png_path):
    return subprocess.run([sys.executable, script, json_path, png_path],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=120)


def main():
    script = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory(prefix="farm_plot_cosim_") as work:
        good = os.path.join(work, "run.json")
        with open(good, "w") as f:
            json.dump({"runs": [run_record(n, m, r, ms * n)
                                for n in (1, 10, 100)
                                for m, ms in (("inproc", 0.005), ("cyclone", 0.1))
                                for r in ("relay", "dispatch")],
                       "ping_pong": [{"vendor": "cyclone", "echo": "receive", "ok": True,
                                      "rtt_p50_ms": 0.035}]}, f)
        older = os.path.join(work, "older.json")  # no simulated_s per run, one duration_s
        with open(good) as f:
            record = json.load(f)
        for r in record["runs"]:
            del r["simulated_s"]
        record["duration_s"] = 30.0
        with open(older, "w") as f:
            json.dump(record, f)
        for source in (good, older):
            png = source[:-len(".json")] + ".png"
            r = plot(script, source, png)
            if r.returncode != 0 or not os.path.exists(png):
                failures.append(f"{source} gave exit {r.returncode}: {r.stdout}")
                continue
            image = mpimg.imread(png)
            if image.shape[:2] != (605, 1430):
                failures.append(f"the PNG is {image.shape[1]}x{image.shape[0]}, not 1430x605")
            # The Cyclone lines and markers: thousands of pixels of their colour.
            blue = np.all(np.abs(image[:, :, :3] - CYCLONE_RGB) < 0.03, axis=2).sum()
            if blue < 2000:
                failures.append(f"{png}: {blue} pixels of the Cyclone colour, the lines are missing")

        not_json = os.path.join(work, "table.md")
        with open(not_json, "w") as f:
            f.write("| turbines | mode |\n")
        failed = os.path.join(work, "failed.json")
        with open(failed, "w") as f:
            json.dump({"runs": [run_record(1, "cyclone", "relay", 0.1, ok=False)]}, f)
        for path, says in ((not_json, "not a cosim_scaling --json file"),
                           (failed, "no completed run to plot"),
                           (os.path.join(work, "missing.json"), "cannot read it")):
            r = plot(script, path, os.path.join(work, "x.png"))
            if r.returncode != 1 or path not in r.stdout or says not in r.stdout:
                failures.append(f"{path}: exit {r.returncode}, said {r.stdout!r}")
        out = os.path.join(work, "no_such_folder", "x.png")
        r = plot(script, good, out)
        if r.returncode != 1 or out not in r.stdout or "cannot write the plot" not in r.stdout:
            failures.append(f"{out}: exit {r.returncode}, said {r.stdout!r}")

    for f in failures:
        print("FAILED:", f)
    print("passed" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
