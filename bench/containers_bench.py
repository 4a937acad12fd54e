#!/usr/bin/python3
"""Containerised vs bare processes: the same lock-step farm run, side by side, in one run.

    bench/containers_bench.py --farmsim build/farmsim/farmsim --image localhost/farmsim:latest \
        [--turbines 3,10] [--duration-s 60] [--repeats 1] [--dds cyclone] [--json out.json]

For each farm size N (a row of N DTU 10 MW at 7 D, 9 m/s, the given duration, 0.05 s steps):

  bare        `farmsim run S --transport dds`: the plant, N agents, the farm controller as child
              processes of the recorder on this host (shared memory allowed, as by default)
  containers  `farmsim deploy compose S` run by podman-compose: one container per process on a
              podman bridge network, DDS by unicast to the peers' names (rootful podman)

and reports, per case: the real-time factor and the mean step time of the stepping phase (the
recorder's manifest: stepping_wall_s / steps), the peak resident memory of an agent (bare: the
manifest's peak_rss_kib; containers: VmHWM of the container's process, its pid 1, read from the
host while it runs), and the start-up time of the whole farm (from the command, `farmsim run` or
`podman-compose up`, to the recorder's "started": every participant joined). Both must give the
same output_hash (checked). Needs root and podman (scripts/setup --containers) and the image
(deploy/build-image). Exit 1 when a run fails.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time


def write_scenario(configs, source_dir, n, duration_s):
    for sub in ("turbines", "controllers"):
        shutil.copytree(os.path.join(source_dir, "configs", sub), os.path.join(configs, sub),
                        dirs_exist_ok=True)
    os.makedirs(os.path.join(configs, "farms"), exist_ok=True)
    os.makedirs(os.path.join(configs, "scenarios"), exist_ok=True)
    spacing_m = 7 * 178.3
    with open(os.path.join(configs, "farms", f"row{n}.yaml"), "w") as f:
        f.write(f"name: row{n}\nturbines:\n")
        for i in range(n):
            f.write(f"  - {{type: dtu10mw, x_m: {i * spacing_m:.1f}, y_m: 0.0}}\n")
        f.write("ambient: {wind_speed_m_s: 9.0, direction_deg: 270.0, "
                "turbulence_intensity: 0.06}\nwake: {velocity_model: gauss, rotor_points: 3}\n")
    scenario = os.path.join(configs, "scenarios", f"bench_row{n}.yaml")
    with open(scenario, "w") as f:
        f.write(f"name: bench_row{n}\nfarm: ../farms/row{n}.yaml\n"
                f"controller: ../controllers/dtu10mw.yaml\nduration_s: {duration_s}\n"
                "control_step_s: 0.05\noutput_every: 2\nseed: 1\n")
    return scenario


def stream_until_done(cmd, cwd, marker, on_line=None, timeout_s=1800):
    """Runs cmd; returns (exit code, seconds until a line holding `marker`, output)."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    seen, lines = None, []
    timer = threading.Timer(timeout_s, p.kill)
    timer.start()
    try:
        for line in p.stdout:
            lines.append(line)
            if seen is None and marker in line and "recorder" in line:
                seen = time.monotonic() - t0
            if on_line:
                on_line(line)
        return p.wait(), seen, "".join(lines)
    finally:
        timer.cancel()


def manifest_of(results):
    with open(os.path.join(results, "manifest.json")) as f:
        return json.load(f)


def run_bare(farmsim, scenario, work, dds):
    out = os.path.join(work, "bare")
    shutil.rmtree(out, ignore_errors=True)
    code, startup, log = stream_until_done(
        [farmsim, "run", scenario, "--transport", "dds", "--dds", dds, "--out", out,
         "--no-plots"], work, "started")
    if code != 0:
        raise RuntimeError(f"bare run failed ({code}):\n{log[-3000:]}")
    m = manifest_of(out)
    agents = [p["peak_rss_kib"] for p in m["processes"] if p["role"] == "agent"]
    return m, startup, max(agents) / 1024.0


class HwmPoller(threading.Thread):
    """VmHWM of each agent container's pid 1, read from the host while the containers run."""

    def __init__(self, names):
        super().__init__(daemon=True)
        self.names, self.hwm_kib, self.stop = names, {}, False

    def run(self):
        pids = {}
        while not self.stop:
            for n in self.names:
                if n not in pids:
                    r = subprocess.run(["podman", "inspect", "--format", "{{.State.Pid}}", n],
                                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                       text=True)
                    if r.returncode == 0 and r.stdout.strip() not in ("", "0"):
                        pids[n] = r.stdout.strip()
                pid = pids.get(n)
                if pid:
                    try:
                        with open(f"/proc/{pid}/status") as f:
                            for line in f:
                                if line.startswith("VmHWM:"):
                                    self.hwm_kib[n] = max(self.hwm_kib.get(n, 0),
                                                          int(line.split()[1]))
                    except OSError:
                        pass
            time.sleep(0.2)


def run_containers(farmsim, scenario, work, dds, image, n):
    name = f"bench{n}x{os.getpid()}"
    out = os.path.join(work, "compose")
    shutil.rmtree(out, ignore_errors=True)
    subprocess.run([farmsim, "deploy", "compose", scenario, "--out", out, "--image", image,
                    "--name", name, "--run-id", name, "--dds", dds, "--start-timeout-s", "300"],
                   check=True, stdout=subprocess.DEVNULL)
    compose = ["podman-compose", "-p", name, "-f", os.path.join(out, "compose.yaml")]
    poller = HwmPoller([f"{name}_agent-{i}_1" for i in range(1, n + 1)])
    poller.start()
    try:
        code, startup, log = stream_until_done(compose + ["up"], out, "started")
        poller.stop = True
        poller.join()
        results = os.path.join(out, "results", name)
        if not os.path.exists(os.path.join(results, "manifest.json")):
            raise RuntimeError(f"containers: no results ({code}):\n{log[-3000:]}")
        m = manifest_of(results)
        hwm = max(poller.hwm_kib.values()) / 1024.0 if poller.hwm_kib else float("nan")
        return m, startup, hwm
    finally:
        poller.stop = True
        subprocess.run(compose + ["down", "-t", "5"], cwd=out, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        subprocess.run(["podman", "network", "rm", "-f", f"{name}_farm"],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--farmsim", required=True)
    ap.add_argument("--image", default="localhost/farmsim:latest")
    ap.add_argument("--source-dir", default=os.path.dirname(os.path.dirname(
        os.path.abspath(__file__))))
    ap.add_argument("--turbines", default="3,10")
    ap.add_argument("--duration-s", type=float, default=60.0)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--dds", default="cyclone", choices=["cyclone", "fast"])
    ap.add_argument("--json")
    args = ap.parse_args()
    farmsim = os.path.abspath(args.farmsim)
    rows = []
    with tempfile.TemporaryDirectory(prefix="farm-containers-bench-") as work:
        configs = os.path.join(work, "configs")
        for n in [int(x) for x in args.turbines.split(",")]:
            scenario = write_scenario(configs, args.source_dir, n, args.duration_s)
            for rep in range(args.repeats):
                for case in ("bare", "containers"):
                    if case == "bare":
                        m, startup, mem = run_bare(farmsim, scenario, work, args.dds)
                    else:
                        m, startup, mem = run_containers(farmsim, scenario, work, args.dds,
                                                         args.image, n)
                    run = m["run"]
                    rows.append({"turbines": n, "case": case, "repeat": rep,
                                 "real_time_factor": run["real_time_factor"],
                                 "step_ms": 1e3 * run["stepping_wall_s"] / m["steps"],
                                 "agent_peak_mib": mem, "startup_s": startup,
                                 "join_wall_s": run.get("join_wall_s"),
                                 "output_hash": m["output_hash"]})
                    print(json.dumps(rows[-1]), flush=True)
    ok = True
    for n in sorted({r["turbines"] for r in rows}):
        hashes = {r["output_hash"] for r in rows if r["turbines"] == n}
        if len(hashes) != 1:
            print(f"output_hash differs at {n} turbines: {hashes}", flush=True)
            ok = False
    print(f"\n{args.duration_s:g} s simulated, 0.05 s steps, DDS {args.dds}\n")
    print("| turbines | processes | real-time factor | step time (ms) | agent peak RSS (MiB) "
          "| farm start-up (s) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['turbines']} | {r['case']} | {r['real_time_factor']:.1f} | "
              f"{r['step_ms']:.2f} | {r['agent_peak_mib']:.1f} | {r['startup_s']:.1f} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
