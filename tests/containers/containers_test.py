#!/usr/bin/python3
"""The image and the generated deployments run in real containers (rootful podman).

    containers_test.py base-image  ...   deploy/base-image: Debian 12 from Debian packages
    containers_test.py image [--binaries DIR] ...
                                         deploy/build-image: from the host's executables in DIR
                                         (--binaries; FARM_CONTAINERS_FULL_BUILD=1 ignores it),
                                         else the full Dockerfile; then the image's user,
                                         entrypoint, contents, health check and an in-process run
                                         in it (same output_hash as the host's)
    containers_test.py farm --dds cyclone|fast|mixed ...
                                         `farmsim deploy compose` of a 3-turbine farm run by the
                                         compose tool: 6 containers on the compose network, DDS
                                         peers by name; output_hash equal to the in-process run's
    containers_test.py kill --role agent|farm-controller ...
                                         the real-time deployment; the agent's container killed
                                         (the farm controller's stopped) at 20 s and started
                                         again; safe mode / resume as in tests/faults
    containers_test.py kube ...          `podman kube play` of `farmsim deploy k8s --pods`

The image is built once (the `image` case, a CTest fixture) under the tag --image and kept, so
that the next run's build reuses podman's layer cache; every other case uses it. Everything else
a case makes (containers, pods, networks) is removed at its end, whatever happened.

Exit codes: 0 passed, 1 failed, 77 skipped (no podman here, or podman cannot start a container:
scripts/setup --containers installs and configures it). CTest shows 77 as skipped.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time

SKIP = 77
ENGINE = "podman"


def sh(cmd, timeout=600, env=None, check=True, cwd=None, quiet=False):
    if not quiet:
        print("+ " + " ".join(cmd), flush=True)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=timeout, env=env, cwd=cwd)
    if check and r.returncode != 0:
        raise RuntimeError(f"`{' '.join(cmd)}` failed ({r.returncode}):\n{r.stdout[-4000:]}")
    return r


def skip_reason():
    """Why containers cannot run here, or None."""
    if not shutil.which(ENGINE):
        return "no podman here (scripts/setup --containers installs it)"
    r = sh([ENGINE, "info", "--format", "{{.Host.OCIRuntime.Name}}"], check=False, quiet=True)
    if r.returncode != 0:
        return f"`podman info` fails: {r.stdout.strip().splitlines()[-1:]}"
    if os.geteuid() != 0:
        return "not root: the deployment tests use rootful podman"
    return None


def compose_tool():
    """podman-compose, the compose tool of scripts/setup --containers."""
    exe = shutil.which("podman-compose")
    if exe:
        return [exe]
    return None


def image_present(tag):
    return sh([ENGINE, "image", "exists", tag], check=False, quiet=True).returncode == 0


def output_hash(results_dir):
    with open(os.path.join(results_dir, "manifest.json")) as f:
        m = json.load(f)
    assert m.get("complete"), f"{results_dir}: run not complete"
    return m["output_hash"]


def inproc_hash(farmsim, scenario, work):
    ref = os.path.join(work, "inproc")
    sh([farmsim, "run", scenario, "--transport", "inproc", "--out", ref, "--no-plots", "--quiet"],
       timeout=900)
    return output_hash(ref)


def read_csv(path):
    names, rows = None, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            cells = line.split(",")
            if names is None:
                names = cells
                continue
            rows.append([float(c) for c in cells])
    return {n: [r[i] for r in rows] for i, n in enumerate(names)}


# ---------------------------------------------------------------------------------------------


def case_base_image(args):
    r = sh([os.path.join(args.source_dir, "deploy/base-image"), "--engine", ENGINE, "--tag",
            args.base], timeout=1800)
    assert r.stdout.strip().splitlines()[-1] == args.base, r.stdout
    os_release = sh([ENGINE, "run", "--rm", args.base, "cat", "/etc/os-release"]).stdout
    assert 'VERSION_ID="12"' in os_release and "bookworm" in os_release, os_release
    sources = sh([ENGINE, "run", "--rm", args.base, "cat", "/etc/apt/sources.list"]).stdout
    for suite in ("bookworm main", "bookworm-updates main", "bookworm-security main"):
        assert suite in sources, sources
    # Trimmed like debian:12-slim: merged /usr without the usrmerge package's perl, no docs.
    listing = sh([ENGINE, "run", "--rm", args.base, "dpkg-query", "-W", "-f",
                  "${db:Status-Status} ${Package}\\n"]).stdout
    pkgs = [line.split()[1] for line in listing.splitlines() if line.startswith("installed ")]
    assert "perl" not in pkgs and "usrmerge" not in pkgs and "apt" in pkgs, pkgs
    docs = sh([ENGINE, "run", "--rm", args.base, "sh", "-c",
               "find /usr/share/man /usr/share/locale -type f | wc -l"]).stdout.split()[-1]
    assert docs == "0", f"{docs} man pages or locale files in the base image"
    size = int(sh([ENGINE, "image", "inspect", "--format", "{{.Size}}", args.base]).stdout)
    print(f"base image {args.base}: Debian 12, {size / 1e6:.0f} MB, {len(pkgs)} packages",
          flush=True)
    return 0


def case_image(args):
    base = args.base if image_present(args.base) else None
    cmd = ["nice", "-n", "10", os.path.join(args.source_dir, "deploy/build-image"), "--engine",
           ENGINE, "--tag", args.image]
    if base:
        cmd += ["--base", base]
    full = os.environ.get("FARM_CONTAINERS_FULL_BUILD", "") not in ("", "0")
    if args.binaries and not full:
        cmd += ["--binaries", args.binaries]
    print("image: " + ("the full Dockerfile (build stage compiles)" if full or not args.binaries
                       else f"from the executables in {args.binaries}"), flush=True)
    t0 = time.monotonic()
    r = sh(cmd, timeout=3300)
    print(r.stdout[-1500:], flush=True)
    print(f"image built in {time.monotonic() - t0:.0f} s", flush=True)
    info = json.loads(sh([ENGINE, "image", "inspect", args.image]).stdout)[0]
    cfg = info["Config"]
    assert cfg["User"] == "10001:10001", cfg["User"]
    assert cfg["Entrypoint"] == ["farm-role"], cfg["Entrypoint"]
    # podman shows the HEALTHCHECK beside the OCI config (which has no field for it).
    hc = info.get("Healthcheck") or cfg.get("Healthcheck")
    assert "farm-healthcheck" in json.dumps(hc), \
        f"no HEALTHCHECK in the image (built without --format docker?): {hc}"
    assert "farm-role" in sh([ENGINE, "run", "--rm", args.image, "help"]).stdout
    assert "uid=10001" in sh([ENGINE, "run", "--rm", "--entrypoint", "id", args.image]).stdout
    # The runtime stage holds what the executables load, no toolchain and no Python (perl-base,
    # an essential package of every Debian image, stays).
    r = sh([ENGINE, "run", "--rm", "--entrypoint", "sh", args.image, "-c",
            "for x in gcc g++ cc c++ cmake ninja python3 apt-get; do command -v $x; done; true"])
    found = [line for line in r.stdout.splitlines() if line.startswith("/") and
             not line.endswith("/apt-get")]
    assert not found, f"the runtime image holds build tools: {found}"
    # The in-process run in the image, read-only root, gives the host's output_hash.
    scenario = "configs/scenarios/farm_row3_quick.yaml"
    want = inproc_hash(args.farmsim, os.path.join(args.source_dir, scenario), args.work_dir)
    out = os.path.join(args.work_dir, "in_image")
    os.makedirs(out, exist_ok=True)
    os.chmod(out, 0o777)
    sh([ENGINE, "run", "--rm", "--read-only", "--tmpfs", "/tmp", "-v", f"{out}:/results:Z",
        args.image, "farmsim", "run", f"/opt/farmsim/{scenario}", "--transport", "inproc",
        "--out", "/results/r", "--no-plots", "--quiet"], timeout=900)
    got = output_hash(os.path.join(out, "r"))
    assert got == want, f"in the image {got}, on the host {want}"
    # The health check under podman: a plant waiting for its peers has its DDS participant.
    name = f"farm-hc-{os.getpid()}"
    try:
        sh([ENGINE, "run", "-d", "--name", name, "--read-only", "--tmpfs", "/tmp", args.image,
            "plant", "--scenario", f"/opt/farmsim/{scenario}", "--network", "peers", "--peers",
            "localhost", "--start-timeout-s", "120"])
        before = sh([ENGINE, "healthcheck", "run", name], check=False)
        healthy = False
        for _ in range(60):
            r = sh([ENGINE, "healthcheck", "run", name], check=False, quiet=True)
            if r.returncode == 0:
                healthy = True
                break
            time.sleep(1)
        assert healthy, f"health check never passed: {r.stdout}"
        state = sh([ENGINE, "inspect", "--format", "{{.State.Health.Status}}", name]).stdout
        assert state.strip() == "healthy", state
        print(f"health check: '{before.stdout.strip()}' at start, then healthy", flush=True)
    finally:
        sh([ENGINE, "rm", "-f", "-t", "0", name], check=False)
    size = int(sh([ENGINE, "image", "inspect", "--format", "{{.Size}}", args.image]).stdout)
    print(f"image {args.image}: {size / 1e6:.0f} MB, user 10001, health check works, "
          f"in-process output_hash {want} as on the host", flush=True)
    return 0


class ComposeRun:
    """A generated compose deployment, brought up and always taken down."""

    def __init__(self, args, scenario, name, extra):
        self.args, self.name = args, name
        self.dir = os.path.join(args.work_dir, "compose")
        shutil.rmtree(self.dir, ignore_errors=True)
        sh([args.farmsim, "deploy", "compose", scenario, "--out", self.dir, "--image",
            args.image, "--name", name, "--run-id", name, "--start-timeout-s", "300"] + extra)
        self.tool = compose_tool()
        self.file = os.path.join(self.dir, "compose.yaml")

    def compose(self, *a, timeout=600, check=True):
        return sh(self.tool + ["-p", self.name, "-f", self.file] + list(a), cwd=self.dir,
                  timeout=timeout, check=check)

    def container(self, service):
        return f"{self.name}_{service}_1"

    def results(self):
        return os.path.join(self.dir, "results", self.name)

    def exit_codes(self):
        r = sh([ENGINE, "ps", "-a", "--filter", f"label=io.podman.compose.project={self.name}",
                "--format", "{{.Names}} {{.ExitCode}} {{.State}}"])
        return {line.split()[0]: (int(line.split()[1]), line.split()[2])
                for line in r.stdout.splitlines() if line.strip()}

    def down(self):
        self.compose("down", "-t", "5", timeout=300, check=False)
        left = sh([ENGINE, "ps", "-a", "-q", "--filter",
                   f"label=io.podman.compose.project={self.name}"], check=False).stdout.split()
        if left:
            sh([ENGINE, "rm", "-f", "-t", "0"] + left, check=False)
        sh([ENGINE, "network", "rm", "-f", f"{self.name}_farm"], check=False)


def case_farm(args):
    if not compose_tool():
        print("SKIPPED: no podman-compose (scripts/setup --containers installs it)", flush=True)
        return SKIP
    scenario = os.path.join(args.source_dir, "configs/scenarios/farm_row3_quick.yaml")
    want = inproc_hash(args.farmsim, scenario, args.work_dir)
    vendors = {"cyclone": ["--dds", "cyclone"], "fast": ["--dds", "fast"],
               "mixed": ["--dds", "cyclone", "--dds-plant", "fast", "--dds-farm-controller",
                         "fast"]}[args.dds]
    secure = ["--secure"] if args.secure else []
    tag = f"ct{args.dds}{'sec' if args.secure else ''}{os.getpid()}"
    run = ComposeRun(args, scenario, tag, vendors + secure)
    try:
        if args.secure:
            check_secured_compose(run)
        t0 = time.monotonic()
        run.compose("up", timeout=1200)
        wall = time.monotonic() - t0
        codes = run.exit_codes()
        assert len(codes) == 6, f"expected 6 containers (plant, 3 agents, farm controller, " \
                                f"recorder): {codes}"
        bad = {k: v for k, v in codes.items() if v[0] != 0}
        assert not bad, f"containers that failed: {bad}"
        got = output_hash(run.results())
        with open(os.path.join(run.results(), "manifest.json")) as f:
            manifest = json.load(f)
        # Every participant ran in a container of its own (pid 1 of its PID namespace), with the
        # vendor the case gives its role.
        want_vendor = {"cyclone": {}, "fast": {"plant": "fast", "agent": "fast",
                                               "farm controller": "fast", "recorder": "fast"},
                       "mixed": {"plant": "fast", "farm controller": "fast"}}[args.dds]
        procs = manifest["processes"]
        roles = sorted((q["role"], q.get("turbine", 0)) for q in procs)
        assert roles == [("agent", 1), ("agent", 2), ("agent", 3), ("farm controller", 0),
                         ("plant", 0), ("recorder", 0)], roles
        for q in procs:
            assert q["pid"] == 1, f"{q['role']} is not pid 1 of a container: {q}"
            assert q["vendor"] == want_vendor.get(q["role"], "cyclone"), q
        assert got == want, f"containers {got}, in-process {want}"
        if args.secure:
            # Every container ran its process with --secure, with exactly its own participant's
            # folder, the CA certificates and the governance mounted read-only (podman's view).
            for service in ["plant", "agent-1", "agent-2", "agent-3", "farm-controller",
                            "recorder"]:
                info = json.loads(sh([ENGINE, "inspect", run.container(service)],
                                     quiet=True).stdout)[0]
                assert "--secure" in info["Config"]["Cmd"], (service, info["Config"]["Cmd"])
                mounts = {m["Destination"]: m for m in info["Mounts"]
                          if m["Destination"].startswith("/run/farmsim/security")}
                participant = {"plant": "plant", "recorder": "recorder",
                               "farm-controller": "farm_controller"}.get(
                                   service, service.replace("agent-", "agent_"))
                want_mounts = sorted("/run/farmsim/security/" + t
                                     for t in ["ca", "governance.p7s", participant])
                assert sorted(mounts) == want_mounts, (service, sorted(mounts))
                assert all(not m["RW"] for m in mounts.values()), (service, mounts)
        print(f"compose ({args.dds}{', secured' if args.secure else ''}): 6 containers, "
              f"{wall:.1f} s from up to down, output_hash {got} as in-process", flush=True)
        return 0
    finally:
        run.down()


def check_secured_compose(run):
    """Each service mounts its own participant's folder, the CA certificates and the
    governance, nothing of another participant's; the keys are 0600 in 0700 folders."""
    import yaml  # python3-yaml, as the multihost tests
    with open(run.file) as f:
        doc = yaml.safe_load(f)
    sec = os.path.join(run.dir, "security")
    for service, spec in doc["services"].items():
        participant = {"plant": "plant", "recorder": "recorder",
                       "farm-controller": "farm_controller"}.get(
                           service, service.replace("agent-", "agent_"))
        sources = sorted(e["source"] for e in spec["secrets"])
        assert sources == sorted(["ca", "governance", participant]), (service, sources)
        assert "--secure" in spec["command"], (service, spec["command"])
        mode = os.stat(os.path.join(sec, participant, "key.pem")).st_mode & 0o777
        assert mode == 0o600, (participant, oct(mode))
        mode = os.stat(os.path.join(sec, participant)).st_mode & 0o777
        assert mode == 0o700, (participant, oct(mode))


def case_kill(args):
    if not compose_tool():
        print("SKIPPED: no podman-compose (scripts/setup --containers installs it)", flush=True)
        return SKIP
    scenario = os.path.join(args.source_dir, "configs/scenarios/farm_row3_faults.yaml")
    service = "agent-1" if args.role == "agent" else "farm-controller"
    run = ComposeRun(args, scenario, f"ctkill{args.role.replace('-', '')}{os.getpid()}",
                     ["--real-time", "--step-timeout-s", "60"])
    try:
        run.compose("up", "-d", timeout=600)
        rec = run.container("recorder")
        t_start = None
        for _ in range(3000):
            if "started" in sh([ENGINE, "logs", rec], check=False, quiet=True).stdout:
                t_start = time.time()
                break
            state = sh([ENGINE, "inspect", "--format", "{{.State.Status}}", rec], check=False,
                       quiet=True).stdout.strip()
            if state == "exited":
                break
            time.sleep(0.1)
        assert t_start, sh([ENGINE, "logs", rec], check=False).stdout
        kill_at, restart_at = (20.0, 35.0) if args.role == "agent" else (20.0, 30.0)
        time.sleep(max(0.0, t_start + 2.0 + kill_at - time.time()))
        victim = run.container(service)
        # The agent's container is killed (SIGKILL), the farm controller's stopped (SIGTERM: in
        # real time it announces that it leaves and stops nobody).
        killed_wall = time.time()  # the signal is sent after this (podman stop returns later)
        if args.role == "agent":
            sh([ENGINE, "kill", victim])
        else:
            sh([ENGINE, "stop", "-t", "10", victim])
        time.sleep(max(0.0, t_start + 2.0 + restart_at - time.time()))
        restarted_wall = time.time()
        sh([ENGINE, "start", victim])
        code = int(sh([ENGINE, "wait", rec], timeout=600).stdout.strip().splitlines()[-1])
        log = sh([ENGINE, "logs", rec], check=False).stdout
        assert code == 0, f"the recorder exited with {code}:\n{log[-3000:]}"
        for svc in ("plant", "farm-controller", "agent-1", "agent-2", "agent-3"):
            sh([ENGINE, "wait", run.container(svc)], timeout=120, check=False)
        victim_log = sh([ENGINE, "logs", victim], check=False).stdout
        codes = run.exit_codes()
        bad = {k: v for k, v in codes.items() if v[0] != 0}
        assert not bad, f"containers that failed: {bad}"

        with open(os.path.join(run.results(), "manifest.json")) as f:
            manifest = json.load(f)
        assert manifest["complete"], manifest
        t0 = manifest["run"]["start_wall_ns"] * 1e-9
        t_kill, t_restart = killed_wall - t0, restarted_wall - t0
        with open(os.path.join(run.results(), "summary.json")) as f:
            rt = json.load(f)["real_time"]
        # The recorder kept every sample: 60 s / 0.05 s / output_every 2 = 600 rows + t = 0.
        for tid in (1, 2, 3):
            rows = len(read_csv(os.path.join(run.results(), f"turbine_{tid:02d}.csv"))["Time_s"])
            assert rows == 601, f"turbine {tid}: {rows} rows recorded, expected 601"
        farm = read_csv(os.path.join(run.results(), "farm.csv"))
        assert len(farm["Time_s"]) == 601, len(farm["Time_s"])
        err = max(abs(p - d) / d for t, p, d in zip(farm["Time_s"], farm["FarmPwr_kW"],
                                                     farm["FarmDemand_kW"]) if t >= 10.0)
        assert err <= 0.05, f"farm power off its demand by {100 * err:.1f} %"
        if args.role == "agent":
            spells = [s for s in rt["local_control"] if s["turbine"] == 1]
            assert len(spells) == 1, rt
            frm, to = spells[0]["from_s"], spells[0]["to_s"]
            assert t_kill < frm and to > t_restart and to < 59.0, (t_kill, t_restart, spells)
            assert rt["safe_mode_entries"] >= 1 and rt["retakes"] >= 1, rt
            assert "taking the turbine back" in victim_log, victim_log[-3000:]
            t1 = read_csv(os.path.join(run.results(), "turbine_01.csv"))
            away = [th for t, th in zip(t1["Time_s"], t1["RotThrust_kN"]) if t_kill <= t <= to]
            assert max(away) <= 1.03 * 450.0, f"T1 thrust {max(away):.1f} kN while away"
            print(f"[figures] agent container killed at {t_kill:.2f} s, local safe mode from "
                  f"{frm:.2f} s, started again at {t_restart:.2f} s, taken back at {to:.2f} s; "
                  f"T1 max thrust {max(away):.1f} kN while away; farm error max "
                  f"{100 * err:.2f} %; 601 rows per turbine", flush=True)
        else:
            assert "resuming" in victim_log, victim_log[-3000:]
            assert "interrupted (signal 15), leaving" in victim_log, victim_log[-3000:]
            gaps = [g for g in rt["gaps"] if g["topic"] == "FarmStatus"]
            assert gaps, rt
            for g in gaps:
                assert g["from_s"] >= t_kill - 1.0 and g["to_s"] <= t_restart + 5.0, (g, t_kill)
            assert rt["safe_mode_entries"] == 0, rt
            print(f"[figures] farm controller container stopped at {t_kill:.2f} s, started "
                  f"again at {t_restart:.2f} s; {len(gaps)} FarmStatus gaps from "
                  f"{min(g['from_s'] for g in gaps):.2f} s to {max(g['to_s'] for g in gaps):.2f} "
                  f"s; no safe mode; farm error max {100 * err:.2f} %; 601 rows per turbine",
                  flush=True)
        return 0
    finally:
        run.down()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["base-image", "image", "farm", "kill", "kube"])
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--farmsim", required=True)
    ap.add_argument("--work-dir", required=True)
    ap.add_argument("--image", default="localhost/farmsim:ctest")
    ap.add_argument("--base", default="localhost/farm-debian:bookworm")
    ap.add_argument("--binaries", default=None,
                    help="image: build it from the executables in this folder (deploy/build-image "
                         "--binaries) unless FARM_CONTAINERS_FULL_BUILD=1")
    ap.add_argument("--dds", default="cyclone", choices=["cyclone", "fast", "mixed"])
    ap.add_argument("--role", default="agent", choices=["agent", "farm-controller"])
    ap.add_argument("--secure", action="store_true",
                    help="farm: `deploy compose --secure` (DDS Security, one secret per "
                         "participant)")
    args = ap.parse_args()
    args.farmsim = os.path.abspath(args.farmsim)
    why = skip_reason()
    if why:
        print(f"SKIPPED: {why}", flush=True)
        return SKIP
    if args.case not in ("base-image", "image") and not image_present(args.image):
        print(f"FAILED: the image {args.image} is not here (the containers.image test builds "
              "it: run it first, or `deploy/build-image --tag ...`)", flush=True)
        return 1
    shutil.rmtree(args.work_dir, ignore_errors=True)
    os.makedirs(args.work_dir)
    cases = {"base-image": case_base_image, "image": case_image, "farm": case_farm,
             "kill": case_kill, "kube": case_kube}
    try:
        return cases[args.case](args)
    except (RuntimeError, AssertionError, subprocess.TimeoutExpired, OSError, KeyError) as e:
        print(f"FAILED: {type(e).__name__}: {e}", flush=True)
        return 1


def case_kube(args):
    """`farmsim deploy k8s --pods` played by podman: ConfigMap, claim, one Pod per process."""
    scenario = os.path.join(args.source_dir, "configs/scenarios/farm_row3_quick.yaml")
    want = inproc_hash(args.farmsim, scenario, args.work_dir)
    name = f"ctk{os.getpid()}"
    out = os.path.join(args.work_dir, "k8s")
    sh([args.farmsim, "deploy", "k8s", scenario, "--out", out, "--pods", "--image", args.image,
        "--name", name, "--run-id", name, "--image-pull-policy", "Never", "--start-timeout-s",
        "300", "--dds", "cyclone", "--dds-plant", "fast"])
    manifest = os.path.join(out, "farm.yaml")
    net = f"{name}-net"
    try:
        sh([ENGINE, "network", "create", net])
        sh([ENGINE, "kube", "play", "--network", net, manifest], timeout=600)
        pods = sh([ENGINE, "pod", "ps", "--filter", f"name={name}-", "--format",
                   "{{.Name}}"]).stdout.split()
        assert len(pods) == 6, f"expected 6 pods: {pods}"
        code = int(sh([ENGINE, "wait", f"{name}-recorder-recorder"], timeout=900).stdout.split()[-1])
        log = sh([ENGINE, "logs", f"{name}-recorder-recorder"], check=False).stdout
        assert code == 0, f"the recorder exited with {code}:\n{log[-3000:]}"
        for pod in pods:
            role = pod[len(name) + 1:]
            ctr = f"{pod}-{re.sub(r'-[0-9]+$', '', role)}"
            c = sh([ENGINE, "wait", ctr], timeout=120).stdout.split()[-1]
            assert c == "0", f"{ctr} exited with {c}"
        vol = sh([ENGINE, "volume", "inspect", "--format", "{{.Mountpoint}}",
                  f"{name}-results"]).stdout.strip()
        got = output_hash(os.path.join(vol, name))
        assert got == want, f"kube play {got}, in-process {want}"
        print(f"kube play: 6 pods, peers by pod name, output_hash {got} as in-process",
              flush=True)
        return 0
    finally:
        sh([ENGINE, "kube", "down", manifest], check=False, timeout=300)
        # kube down leaves the volumes of the claim and of the ConfigMap.
        sh([ENGINE, "volume", "rm", "-f", f"{name}-results", f"{name}-scenario"], check=False)
        sh([ENGINE, "network", "rm", "-f", net], check=False)


if __name__ == "__main__":
    sys.exit(main())
