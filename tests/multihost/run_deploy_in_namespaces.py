#!/usr/bin/python3
"""The generated deployment runs: `farmsim deploy compose|k8s` output, executed without Docker or
a cluster, one network namespace per container.

Each container of the generated file (compose: a service; Kubernetes: each pod of the
StatefulSets, one per ordinal, and the recorder Job's pod) runs in a namespace of its own,
wired as in run_multihost_test.py (veth pairs, a bridge in a namespace of its own), through the
image's entrypoint (deploy/docker/farm-role.sh) with exactly the generated command, environment
and host name; what the container runtime would give it is made with a private mount namespace:
the executables and the entrypoint at /opt/farmsim/bin, the configs folder read-only at
/opt/farmsim/configs, (Kubernetes) the ConfigMap's scenario over its subPath, a private /tmp and
/dev/shm, and the deployment's host names (compose service names, the pods' DNS names under the
headless Service) in the namespace's /etc/hosts (ip netns exec mounts /etc/netns/NS/hosts).
One deviation: the recorder's --out /results/RUN is written to a folder of the test.

Checks: every process ends its run (exit 0; under Kubernetes' FARM_AFTER_RUN=idle the services
stay, and their health check says "run completed"); the run took every process with the vendor
the file gives it (the plant and the farm controller on Fast DDS, agents and recorder on Cyclone
DDS); the output_hash equals the in-process run's. In the Kubernetes case agent pods take their
turbine id from their ordinal (--turbine-id-from-ordinal).

Exit codes: 0 passed, 1 failed, 77 skipped (not root, no namespaces, no python3-yaml, or this
farmsim has no `deploy` command). Cleanup as in run_multihost_test.py, plus the /etc/netns
folders it wrote.
"""

import argparse
import importlib.util
import os
import re
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_multihost_test as mh  # noqa: E402

SETUP = (
    'mount -t tmpfs -o size=64m tmpfs /dev/shm && mount -t tmpfs -o size=16m tmpfs /opt && '
    'mkdir -p /opt/farmsim/bin /opt/farmsim/configs /opt/results && '
    'mount --bind "$1" /opt/farmsim/bin && mount --bind "$2" /opt/farmsim/configs && '
    'mount -o remount,bind,ro /opt/farmsim/configs && mount --bind "$3" /opt/results && '
    '{ [ -z "$4" ] || mount --bind -o ro "$4" "$5"; } && '
    'mount -t tmpfs -o size=16m tmpfs /tmp && shift 5 && exec "$@"')


def write_configs(root, source_dir):
    for sub in ("turbines", "controllers"):
        shutil.copytree(os.path.join(source_dir, "configs", sub), os.path.join(root, sub))
    os.makedirs(os.path.join(root, "farms"))
    os.makedirs(os.path.join(root, "scenarios"))
    with open(os.path.join(root, "farms", "row3.yaml"), "w") as f:
        f.write("name: row3\nturbines:\n"
                "  - {type: dtu10mw, x_m: 0.0, y_m: 0.0}\n"
                "  - {type: dtu10mw, x_m: 1248.8, y_m: 0.0}\n"
                "  - {type: dtu10mw, x_m: 2497.6, y_m: 0.0}\n"
                "ambient: {wind_speed_m_s: 9.0, direction_deg: 270.0, turbulence_intensity: 0.06}\n"
                "wake: {velocity_model: gauss, rotor_points: 3}\n")
    scenario = os.path.join(root, "scenarios", "deployed_row3.yaml")
    with open(scenario, "w") as f:
        f.write("# tests/multihost/run_deploy_in_namespaces.py\nname: deployed_row3\n"
                "farm: ../farms/row3.yaml\ncontroller: ../controllers/dtu10mw.yaml\n"
                "duration_s: 60\ncontrol_step_s: 0.05\noutput_every: 2\nseed: 1\n"
                "references:\n  turbines:\n    - id: 1\n"
                "      power_w: {type: steps, initial: 10.0e6, times_s: [20], values: [4.0e6]}\n"
                "      thrust_limit_n: 450.0e3\n      thrust_limit_from_s: 40\n")
    return scenario


def containers_of(kind, text):
    """[(name, host names, args, env, scenario overlay (text, mountPath) or None)]"""
    import yaml
    out = []
    if kind == "compose":
        for name, s in yaml.safe_load(text)["services"].items():
            out.append((name, [s["hostname"]], list(s["command"]),
                        {k: str(v) for k, v in s["environment"].items()}, None))
        return out
    docs = list(yaml.safe_load_all(text))
    configmaps = {d["metadata"]["name"]: d for d in docs if d["kind"] == "ConfigMap"}
    service = [d for d in docs if d["kind"] == "Service"][0]
    ns = service["metadata"]["namespace"]

    def pod(name, subdomain, spec):
        c = spec["containers"][0]
        mount = [m for m in c["volumeMounts"] if m["name"] == "scenario"][0]
        vol = [v for v in spec["volumes"] if v["name"] == "scenario"][0]
        text = configmaps[vol["configMap"]["name"]]["data"][mount["subPath"]]
        # The cluster domain is what the peers end in.
        peers = c["args"][c["args"].index("--peers") + 1].split(",")
        fqdn = [p for p in peers if p.startswith(f"{name}.{subdomain}.{ns}.svc.")]
        out.append((name, [name] + fqdn, list(c["args"]),
                    {e["name"]: e["value"] for e in c["env"]}, (text, mount["mountPath"])))

    for d in docs:
        if d["kind"] == "StatefulSet":
            for k in range(d["spec"]["replicas"]):
                pod(f"{d['metadata']['name']}-{k}", d["spec"]["serviceName"],
                    d["spec"]["template"]["spec"])
        elif d["kind"] == "Job":
            spec = d["spec"]["template"]["spec"]
            pod(spec["hostname"], spec["subdomain"], spec)
    return out


def test(args, state):
    if os.geteuid() != 0:
        raise mh.Skip("network namespaces need root; this test runs as uid %d" % os.geteuid())
    for tool in ("ip", "unshare", "nsenter"):
        if not shutil.which(tool):
            raise mh.Skip(f"`{tool}` is not installed")
    if importlib.util.find_spec("yaml") is None:
        raise mh.Skip("python3-yaml is not installed (the test reads the generated YAML)")
    farmsim = os.path.join(args.bin_dir, "farmsim")
    help_text = mh.run([farmsim, "--help"], check=False).stdout
    if not re.search(r"^\s+deploy\s", help_text, re.M):
        raise mh.Skip(f"{farmsim} has no `deploy` command")

    shutil.rmtree(args.work_dir, ignore_errors=True)
    os.makedirs(args.work_dir)
    configs = os.path.join(args.work_dir, "configs")
    scenario = write_configs(configs, args.source_dir)
    ref = os.path.join(args.work_dir, "inproc")
    mh.run([farmsim, "run", scenario, "--transport", "inproc", "--out", ref, "--no-plots",
            "--quiet"])
    want = mh.read_manifest(ref)["output_hash"]

    out = os.path.join(args.work_dir, "deploy")
    mh.run([farmsim, "deploy", args.kind, scenario, "--out", out, "--dds-plant", "fast",
            "--dds-farm-controller", "fast", "--start-timeout-s", "120", "--step-timeout-s",
            "60"])
    fname = "compose.yaml" if args.kind == "compose" else "farm.yaml"
    with open(os.path.join(out, fname)) as f:
        containers = containers_of(args.kind, f.read())
    mh.log(f"{args.kind}: {len(containers)} containers: " + ", ".join(c[0] for c in containers))

    img = os.path.join(args.work_dir, "image-bin")
    os.makedirs(img)
    for exe in ("farmsim", "farm_plant", "turbine_agent", "farm_controller"):
        shutil.copy(os.path.join(args.bin_dir, exe), img)
    docker = os.path.join(args.source_dir, "deploy", "docker")
    shutil.copy(os.path.join(docker, "farm-role.sh"), os.path.join(img, "farm-role"))
    shutil.copy(os.path.join(docker, "farm-healthcheck.sh"), os.path.join(img, "farm-healthcheck"))
    results = os.path.join(args.work_dir, "results")
    os.makedirs(results)

    mh.reap_stale_namespaces()
    net = mh.Network([c[0] for c in containers])
    state["net"] = net
    net.create()
    hosts = "127.0.0.1 localhost\n" + "".join(
        f"{net.address(c[0])} {' '.join(c[1])}\n" for c in containers)
    logs = os.path.join(args.work_dir, "logs")
    os.makedirs(logs)
    procs = {}
    for name, _, cmd, env, overlay in containers:
        ns = net.namespace(name)
        etc = f"/etc/netns/{ns}"
        os.makedirs(etc, exist_ok=True)
        state["etc"].append(etc)
        with open(os.path.join(etc, "hosts"), "w") as f:
            f.write(hosts)
        cmd = list(cmd)
        if cmd[0] == "recorder":
            run_id = os.path.basename(cmd[cmd.index("--out") + 1])
            cmd[cmd.index("--out") + 1] = f"/opt/results/{run_id}"
        src, target = "", ""
        if overlay:
            src = os.path.join(args.work_dir, f"configmap-{name}.yaml")
            with open(src, "w") as f:
                f.write(overlay[0])
            target = overlay[1]
        environ = dict(env, PATH="/opt/farmsim/bin:/usr/bin:/bin", HOSTNAME=name,
                       FARM_PEER_WAIT_S="30")
        argv = ["ip", "netns", "exec", ns, "unshare", "--mount", "--propagation", "private",
                "/bin/sh", "-c", SETUP, name, img, configs, results, src, target, "env", "-i"] + \
            [f"{k}={v}" for k, v in environ.items()] + ["farm-role"] + cmd
        log_file = open(os.path.join(logs, f"{name}.log"), "w")
        state["files"].append(log_file)
        p = subprocess.Popen(argv, stdout=log_file, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, preexec_fn=mh.die_with_parent,
                             start_new_session=True)
        procs[name] = (p, cmd[0], env)
        state["popens"].append(p)

    recorder = [p for p, role, _ in procs.values() if role == "recorder"][0]
    deadline = time.monotonic() + args.timeout_s
    t0 = time.monotonic()
    while recorder.poll() is None:
        if time.monotonic() > deadline:
            raise mh.Failure(f"the run did not end within {args.timeout_s} s")
        time.sleep(0.5)
    wall = time.monotonic() - t0
    end = time.monotonic() + 60
    idle = {n for n, (_, role, env) in procs.items() if env.get("FARM_AFTER_RUN") == "idle"}
    while time.monotonic() < end and any(p.poll() is None for n, (p, _, _) in procs.items()
                                         if n not in idle):
        time.sleep(0.2)
    # Idle services: their health check (in their own mount namespace, for their /tmp) must say
    # the run completed.
    for n in sorted(idle):
        p = procs[n][0]
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            h = mh.run(["nsenter", "-t", str(p.pid), "-m", "-n",
                        "/opt/farmsim/bin/farm-healthcheck"], check=False)
            if "run completed" in h.stdout or p.poll() is not None:
                break
            time.sleep(0.5)
        if p.poll() is not None or h.returncode != 0 or "run completed" not in h.stdout:
            raise mh.Failure(f"{n}: not idle and healthy after the run ({h.stdout.strip()}); "
                             f"log: {open(os.path.join(logs, n + '.log')).read()[-2000:]}")
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=20)
    codes = {n: p.poll() for n, (p, _, _) in procs.items()}
    bad = {n: c for n, c in codes.items() if c != 0}
    if bad:
        tails = "\n".join(f"--- {n}:\n" + open(os.path.join(logs, n + ".log")).read()[-1500:]
                          for n in bad)
        raise mh.Failure(f"containers did not complete: {bad}\n{tails}")

    folders = os.listdir(results)
    if len(folders) != 1:
        raise mh.Failure(f"results: {folders}")
    m = mh.read_manifest(os.path.join(results, folders[0]))
    vendors = sorted((p["role"], p.get("turbine") or 0, p["vendor"]) for p in m["processes"])
    expect = sorted([("recorder", 0, "cyclone"), ("plant", 0, "fast"),
                     ("farm controller", 0, "fast")] +
                    [("agent", i, "cyclone") for i in (1, 2, 3)])
    if vendors != expect:
        raise mh.Failure(f"processes of the run: {vendors}, expected {expect}")
    if not m["complete"] or m["output_hash"] != want:
        raise mh.Failure(f"output_hash {m['output_hash']} != in-process {want} "
                         f"(complete: {m['complete']})")
    mh.log(f"{args.kind}: the generated deployment ran in {len(containers)} namespaces in "
           f"{wall:.1f} s; output_hash {want} as in-process; vendors {vendors}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kind", choices=["compose", "k8s"], required=True)
    ap.add_argument("--bin-dir", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work-dir", required=True)
    ap.add_argument("--timeout-s", type=float, default=600.0)
    args = ap.parse_args()

    def on_signal(sig, _frame):
        raise mh.Failure(f"interrupted by signal {sig}")

    for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
        signal.signal(sig, on_signal)
    state = {"net": None, "etc": [], "popens": [], "files": []}
    rc = 1
    guard, guardian = mh.start_guardian(os.getpid())
    try:
        test(args, state)
        rc = 0
    except mh.Skip as e:
        print(f"SKIPPED: {e}", flush=True)
        rc = mh.SKIP
    except mh.Failure as e:
        print(f"FAILED: {e}", flush=True)
    finally:
        for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
            signal.signal(sig, signal.SIG_IGN)
        for p in state["popens"]:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        for f in state["files"]:
            f.close()
        left = state["net"].destroy() if state["net"] else []
        for etc in state["etc"]:
            shutil.rmtree(etc, ignore_errors=True)
        os.close(guard)
        os.waitpid(guardian, 0)
        if left or any(p.poll() is None for p in state["popens"]):
            print(f"FAILED: left behind: namespaces {left}", flush=True)
            rc = 1
    return rc


if __name__ == "__main__":
    sys.exit(main())
