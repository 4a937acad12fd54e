#!/usr/bin/python3
"""`farmsim deploy compose` output checked by Docker Compose itself (`config`: the Compose
schema, interpolation of FARM_CONFIGS/FARM_RESULTS/FARM_UID), for farms of 3 and 30 turbines.
Needs no Docker engine: `docker compose` (v2) or `docker-compose` (Debian 12's 1.29) is enough.

Exit codes: 0 passed, 1 failed, 77 skipped (no Compose here, or this farmsim has no `deploy`).
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

SKIP = 77


def run(cmd, cwd=None):
    return subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=120)


def compose_tool():
    if shutil.which("docker") and run(["docker", "compose", "version"]).returncode == 0:
        return ["docker", "compose"]
    if shutil.which("docker-compose") and run(["docker-compose", "version"]).returncode == 0:
        return ["docker-compose"]
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--farmsim", required=True)
    ap.add_argument("--source-dir", required=True)
    args = ap.parse_args()
    tool = compose_tool()
    if tool is None:
        print("SKIPPED: neither `docker compose` nor `docker-compose` is installed here")
        return SKIP
    if not re.search(r"^\s+deploy\s", run([args.farmsim, "--help"]).stdout, re.M):
        print(f"SKIPPED: {args.farmsim} has no `deploy` command")
        return SKIP
    work = tempfile.mkdtemp(prefix="farm_compose_config_")
    failures = 0
    try:
        configs = os.path.join(work, "configs")
        for sub in ("turbines", "controllers"):
            shutil.copytree(os.path.join(args.source_dir, "configs", sub),
                            os.path.join(configs, sub))
        os.makedirs(os.path.join(configs, "farms"))
        os.makedirs(os.path.join(configs, "scenarios"))
        for n in (3, 30):
            with open(os.path.join(configs, "farms", f"grid{n}.yaml"), "w") as f:
                f.write(f"name: grid{n}\ngrid: {{type: dtu10mw, rows: {max(1, n // 10)}, "
                        f"columns: {min(n, 10)}, spacing_x_d: 5.0, spacing_y_d: 5.0}}\n"
                        "ambient: {wind_speed_m_s: 9.0, direction_deg: 270.0, "
                        "turbulence_intensity: 0.06}\nwake: {velocity_model: gauss}\n")
            scenario = os.path.join(configs, "scenarios", f"farm{n}.yaml")
            with open(scenario, "w") as f:
                f.write(f"name: farm{n}\nfarm: ../farms/grid{n}.yaml\n"
                        "controller: ../controllers/dtu10mw.yaml\nduration_s: 60\n"
                        "control_step_s: 0.05\noutput_every: 2\nseed: 1\n")
            out = os.path.join(work, f"out{n}")
            r = run([args.farmsim, "deploy", "compose", scenario, "--out", out, "--dds-plant",
                     "fast"])
            if r.returncode != 0:
                print(f"FAIL  farmsim deploy compose ({n} turbines): {r.stdout}")
                failures += 1
                continue
            base = tool + ["-p", f"farmcheck{n}", "-f", os.path.join(out, "compose.yaml")]
            r = run(base + ["config", "-q"], cwd=out)
            ok = r.returncode == 0
            print(("ok    " if ok else "FAIL  ") + f"{' '.join(tool)} config accepts the "
                  f"{n}-turbine compose file" + ("" if ok else ":\n" + r.stdout))
            failures += not ok
            r = run(base + ["config", "--services"], cwd=out)
            services = sorted(r.stdout.split())
            want = sorted(["plant", "farm-controller", "recorder"] +
                          [f"agent-{i}" for i in range(1, n + 1)])
            ok = r.returncode == 0 and services == want
            print(("ok    " if ok else "FAIL  ") + f"{n + 3} services: plant, farm-controller, "
                  f"recorder, agent-1..agent-{n}" + ("" if ok else f": {services}"))
            failures += not ok
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"compose config: {failures} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
