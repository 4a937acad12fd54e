#!/usr/bin/env python3
"""bench_security: DDS Security's cost, plain and secured side by side in one run.

For each farm size (near-square grids of DTU 10 MW at 5 D, 9 m/s, the scenario cosim_scaling
uses), each vendor configuration (cyclone, fast, mixed) and each protection (plain, sign: a
GMAC, encrypt: AES-GCM; discovery and liveliness encrypted in both), one
`farmsim run --transport dds` in lock-step: the step time (the plant's stepping wall time over
the steps), the real-time factor (simulated time over stepping time), the join time (processes
started to Start) and whether the output hash equals the plain run's. With --repeats N the three
protections run N times, interleaved (plain, sign, encrypt, plain, ...), and the table gives the
median of each figure, so that a load change on the machine hits all three alike. One vendor:
each RTPS message protected; mixed: each submessage (`farmsim security init --mixed-vendors`).

  bench/bench_security.py --farmsim build/farmsim/farmsim [--turbines 1,10] [--duration-s 30]
      [--vendors cyclone,fast,mixed] [--repeats 3]
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent


def write_scenario(folder: pathlib.Path, n: int, duration_s: float) -> pathlib.Path:
    rows = max(r for r in range(1, n + 1) if r * r <= n and n % r == 0)
    columns = n // rows
    farm = folder / f"farm_{n}.yaml"
    farm.write_text(
        f"name: bench_grid_{n}\n"
        f"description: {rows} x {columns} DTU 10 MW at 5 D (bench_security)\n"
        f"turbine_library: {ROOT / 'configs/turbines'}\n"
        f"grid:\n  type: dtu10mw\n  rows: {rows}\n  columns: {columns}\n"
        "  spacing_x_d: 5.0\n  spacing_y_d: 5.0\n  origin_x_m: 0.0\n  origin_y_m: 0.0\n"
        "ambient:\n  wind_speed_m_s: 9.0\n  direction_deg: 270.0\n  turbulence_intensity: 0.06\n"
        "  shear_exponent: 0.0\n  reference_height_m: -1\n  air_density_kg_m3: 1.225\n"
        "wake:\n  velocity_model: gauss\n  rotor_points: 3\n")
    scenario = folder / f"scenario_{n}.yaml"
    scenario.write_text(
        f"name: bench_security_{n}\n"
        f"description: bench_security, {n} turbines\n"
        f"farm: {farm}\n"
        f"controller: {ROOT / 'configs/controllers/dtu10mw.yaml'}\n"
        f"duration_s: {duration_s}\ncontrol_step_s: 0.05\noutput_every: 2\nseed: 1\n"
        "wake_dynamics:\n  wake_step_s: 1.0\n  ct_filter_time_constant_s: 5.0\n"
        "  advection_factor: 1.0\n"
        "wind:\n  speed_m_s: 9.0\n  direction_deg: 270.0\n")
    return scenario


def run(farmsim: str, scenario: pathlib.Path, out: pathlib.Path, vendor: str, security) -> dict:
    cmd = [farmsim, "run", str(scenario), "--out", str(out), "--no-plots", "--quiet",
           "--dds", vendor]
    if security:
        cmd += ["--secure", "--security", str(security)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        return {"ok": False, "error": (p.stdout + p.stderr)[-400:]}
    m = json.loads((out / "manifest.json").read_text())
    facts = m["run"]
    steps = m.get("steps") or json.loads((out / "summary.json").read_text()).get("steps")
    return {"ok": True, "hash": m["output_hash"], "join_s": facts["join_wall_s"],
            "stepping_s": facts["stepping_wall_s"], "rtf": facts["real_time_factor"],
            "steps": steps}


def main() -> int:
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--farmsim", required=True)
    a.add_argument("--turbines", default="1,10")
    a.add_argument("--vendors", default="cyclone,fast,mixed")
    a.add_argument("--repeats", type=int, default=1)
    a.add_argument("--duration-s", type=float, default=30.0)
    a.add_argument("--json", help="write every figure to this file")
    o = a.parse_args()
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench_security_") as tmp:
        tmp = pathlib.Path(tmp)
        for n in [int(x) for x in o.turbines.split(",")]:
            scenario = write_scenario(tmp, n, o.duration_s)
            steps = round(o.duration_s / 0.05)
            sec = {}  # (protection, both vendors) -> folder
            for protection in ("sign", "encrypt"):
                for both in (False, True):
                    d = tmp / f"sec_{n}_{protection}{'_mixed' if both else ''}"
                    subprocess.run([o.farmsim, "security", "init", str(d), str(scenario),
                                    "--protection", protection] +
                                   (["--mixed-vendors"] if both else []),
                                   check=True, capture_output=True)
                    sec[(protection, both)] = d
            for vendor in o.vendors.split(","):
                runs = {p: [] for p in ("plain", "sign", "encrypt")}
                for k in range(o.repeats):
                    for protection in ("plain", "sign", "encrypt"):
                        out = tmp / f"out_{n}_{vendor}_{protection}_{k}"
                        r = run(o.farmsim, scenario, out, vendor,
                                sec.get((protection, vendor == "mixed")))
                        if r["ok"]:
                            r["step_ms"] = 1e3 * r["stepping_s"] / steps
                        print(json.dumps({"turbines": n, "vendor": vendor,
                                          "protection": protection, "repeat": k, **r}),
                              file=sys.stderr, flush=True)
                        runs[protection].append(r)
                plain_hashes = {r["hash"] for r in runs["plain"] if r["ok"]}
                for protection, rs in runs.items():
                    row = {"turbines": n, "vendor": vendor, "protection": protection,
                           "runs": len(rs)}
                    failed = [r for r in rs if not r["ok"]]
                    if failed:
                        row.update({"ok": False, "error": failed[0]["error"]})
                    else:
                        row.update({"ok": True,
                                    "step_ms": statistics.median(r["step_ms"] for r in rs),
                                    "rtf": statistics.median(r["rtf"] for r in rs),
                                    "join_s": statistics.median(r["join_s"] for r in rs),
                                    "same_hash": len(plain_hashes) == 1 and
                                    all(r["hash"] in plain_hashes for r in rs)})
                    rows.append(row)
    plain_ms = {(r["turbines"], r["vendor"]): r["step_ms"] for r in rows
                if r["ok"] and r["protection"] == "plain"}
    print("| turbines | vendor | protection | step ms | x plain | real-time factor | join s | "
          "hash = plain |")
    print("|---:|---|---|---:|---:|---:|---:|---|")
    for r in rows:
        if not r["ok"]:
            print(f"| {r['turbines']} | {r['vendor']} | {r['protection']} | failed: "
                  f"{r['error'].splitlines()[-1] if r['error'] else ''} | | | | |")
            continue
        base = plain_ms.get((r["turbines"], r["vendor"]))
        ratio = f"{r['step_ms'] / base:.2f}" if base else ""
        print(f"| {r['turbines']} | {r['vendor']} | {r['protection']} | {r['step_ms']:.2f} | "
              f"{ratio} | {r['rtf']:.1f} | {r['join_s']:.2f} | "
              f"{'yes' if r['same_hash'] else 'NO'} |")
    if o.json:
        pathlib.Path(o.json).write_text(json.dumps(rows, indent=1))
    return 0 if all(r["ok"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
