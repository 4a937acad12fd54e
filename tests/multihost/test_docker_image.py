#!/usr/bin/python3
"""The container image builds and runs (deploy/docker/Dockerfile), where a Docker engine answers.

1. `docker build -f deploy/docker/Dockerfile` from the source tree (both stages: scripts/setup
   and the build, then the slim runtime with the libraries the executables load);
2. the image: non-root user 10001, entrypoint farm-role, a HEALTHCHECK; `help` runs; an
   in-process farmsim run works with a read-only root file system;
3. with Docker Compose and a farmsim that has `deploy`: a 3-turbine farm from
   `farmsim deploy compose` (six containers, DDS peers by service name) gives the output_hash of
   the in-process run.
Everything it made (containers, networks, the image) is removed at the end, whatever happened.

Exit codes: 0 passed, 1 failed, 77 skipped: no Docker engine answers `docker info` here (a
Docker client alone is not enough), so the image was not built. CTest shows 77 as skipped.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys

SKIP = 77


def sh(cmd, timeout=600, env=None, check=True):
    print("+ " + " ".join(cmd), flush=True)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=timeout, env=env)
    if check and r.returncode != 0:
        raise RuntimeError(f"`{' '.join(cmd)}` failed ({r.returncode}):\n{r.stdout[-4000:]}")
    return r


def write_farm(configs, source_dir):
    """A 3-turbine, 30 s scenario in a configs folder of the test's own."""
    for sub in ("turbines", "controllers"):
        shutil.copytree(os.path.join(source_dir, "configs", sub), os.path.join(configs, sub))
    os.makedirs(os.path.join(configs, "farms"))
    os.makedirs(os.path.join(configs, "scenarios"))
    with open(os.path.join(configs, "farms", "row3.yaml"), "w") as f:
        f.write("name: row3\nturbines:\n"
                "  - {type: dtu10mw, x_m: 0.0, y_m: 0.0}\n"
                "  - {type: dtu10mw, x_m: 1248.8, y_m: 0.0}\n"
                "  - {type: dtu10mw, x_m: 2497.6, y_m: 0.0}\n"
                "ambient: {wind_speed_m_s: 9.0, direction_deg: 270.0, turbulence_intensity: 0.06}\n"
                "wake: {velocity_model: gauss, rotor_points: 3}\n")
    scenario = os.path.join(configs, "scenarios", "docker_row3.yaml")
    with open(scenario, "w") as f:
        f.write("name: docker_row3\nfarm: ../farms/row3.yaml\n"
                "controller: ../controllers/dtu10mw.yaml\nduration_s: 30\n"
                "control_step_s: 0.05\noutput_every: 2\nseed: 1\n")
    return scenario


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--farmsim", required=True, help="this build's farmsim (for deploy compose)")
    ap.add_argument("--work-dir", required=True)
    args = ap.parse_args()

    if not shutil.which("docker"):
        print("SKIPPED: no docker client here; the image was not built", flush=True)
        return SKIP
    try:
        info = subprocess.run(["docker", "info", "--format", "{{.ServerVersion}}"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              timeout=30)
    except subprocess.TimeoutExpired:
        info = None
    if info is None or info.returncode != 0 or not info.stdout.strip():
        why = "timed out" if info is None else (info.stdout.strip().splitlines() or ["?"])[-1]
        print(f"SKIPPED: no Docker engine answers here (`docker info`: {why}); "
              "the image was not built (with podman: ctest -L containers)", flush=True)
        return SKIP
    print(f"Docker engine {info.stdout.strip()}", flush=True)

    tag = f"farmsim-test:{os.getpid()}"
    project = f"farmtest{os.getpid()}"
    shutil.rmtree(args.work_dir, ignore_errors=True)
    os.makedirs(args.work_dir)
    compose_file = None
    try:
        env = dict(os.environ, DOCKER_BUILDKIT="1")
        sh(["docker", "build", "-f", os.path.join(args.source_dir, "deploy/docker/Dockerfile"),
            "-t", tag, args.source_dir], timeout=3300, env=env)
        cfg = json.loads(sh(["docker", "image", "inspect", tag, "--format",
                             "{{json .Config}}"]).stdout)
        assert cfg["User"] == "10001:10001", cfg["User"]
        assert cfg["Entrypoint"] == ["farm-role"], cfg["Entrypoint"]
        assert "farm-healthcheck" in json.dumps(cfg.get("Healthcheck")), cfg.get("Healthcheck")
        r = sh(["docker", "run", "--rm", tag, "help"])
        assert "farm-role" in r.stdout, r.stdout
        r = sh(["docker", "run", "--rm", "--entrypoint", "id", tag])
        assert "uid=10001" in r.stdout, r.stdout
        sh(["docker", "run", "--rm", "--read-only", "--tmpfs", "/tmp", tag, "farmsim", "run",
            "/opt/farmsim/configs/scenarios/dtu10mw_quick.yaml", "--transport", "inproc",
            "--out", "/tmp/r", "--no-plots", "--quiet"], timeout=900)
        print("image: builds, runs as uid 10001, entrypoint and health check present", flush=True)

        has_compose = sh(["docker", "compose", "version"], check=False).returncode == 0
        has_deploy = re.search(r"^\s+deploy\s", sh([args.farmsim, "--help"], check=False).stdout,
                               re.M) is not None
        if not (has_compose and has_deploy):
            print("note: the compose run was not tried (" +
                  ("no Docker Compose" if not has_compose else "farmsim has no deploy command") +
                  ")", flush=True)
            return 0
        configs = os.path.join(args.work_dir, "configs")
        scenario = write_farm(configs, args.source_dir)
        ref = os.path.join(args.work_dir, "inproc")
        sh([args.farmsim, "run", scenario, "--transport", "inproc", "--out", ref, "--no-plots",
            "--quiet"])
        with open(os.path.join(ref, "manifest.json")) as f:
            want = json.load(f)["output_hash"]
        out = os.path.join(args.work_dir, "compose")
        sh([args.farmsim, "deploy", "compose", scenario, "--out", out, "--image", tag, "--name",
            project, "--start-timeout-s", "300"])
        compose_file = os.path.join(out, "compose.yaml")
        os.chmod(os.path.join(out, "results"), 0o777)
        cenv = dict(os.environ, FARM_UID=str(os.getuid()), FARM_GID=str(os.getgid()))
        sh(["docker", "compose", "-f", compose_file, "up", "--no-color"], timeout=1200, env=cenv)
        ps = sh(["docker", "compose", "-f", compose_file, "ps", "-a", "--format", "json"],
                env=cenv).stdout
        rows = [json.loads(line) for line in ps.splitlines() if line.strip().startswith("{")]
        if len(rows) == 1 and isinstance(rows[0], list):
            rows = rows[0]
        bad = [(r.get("Service"), r.get("ExitCode")) for r in rows if r.get("ExitCode") != 0]
        assert len(rows) == 6 and not bad, f"containers: {rows}"
        results = [d for d in os.listdir(os.path.join(out, "results"))
                   if os.path.exists(os.path.join(out, "results", d, "manifest.json"))]
        assert len(results) == 1, results
        with open(os.path.join(out, "results", results[0], "manifest.json")) as f:
            got = json.load(f)
        assert got["complete"] and got["output_hash"] == want, (got.get("output_hash"), want)
        print(f"compose: 6 containers, output_hash {want} as in-process", flush=True)
        return 0
    except (RuntimeError, AssertionError, subprocess.TimeoutExpired) as e:
        print(f"FAILED: {e}", flush=True)
        return 1
    finally:
        if compose_file:
            sh(["docker", "compose", "-f", compose_file, "down", "--volumes", "--remove-orphans",
                "--timeout", "10"], check=False, timeout=300)
        sh(["docker", "image", "rm", "-f", tag], check=False, timeout=300)


if __name__ == "__main__":
    sys.exit(main())
