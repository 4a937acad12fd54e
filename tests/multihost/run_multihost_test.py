#!/usr/bin/python3
"""Multi-host co-simulation test without Docker: every process of a run on its own "host".

The plant, the farm controller, each turbine agent and the recorder (farmsim run --external) each
run in a network namespace of their own, with a private /dev/shm (so no shared-memory shortcut
exists between them, as between containers). The namespaces are wired like a container network:
one veth pair per namespace, whose other end is a port of one bridge. The bridge lives in a
namespace of its own as well, so the test adds nothing to the host's network (no link, no
address, no route, no firewall rule) and its traffic never meets the host's iptables. DDS
discovery is unicast to the peers list (--network peers), with every process's address in it,
so it crosses the veth interfaces exactly as between containers.

The run must give the same output_hash as the same scenario run in one process
(--transport inproc): the lock-step protocol makes the outputs independent of where the
processes run.

Cases:
  cyclone                    every process on Cyclone DDS
  plant_fast_agents_cyclone  the plant and the farm controller on Fast DDS, the agents and the
                             recorder on Cyclone DDS (both vendors on both sides of every topic)
  realtime_link_cut          real-time mode on configs/scenarios/farm_row3_faults.yaml:
                             agent 1's link is cut for 20 s and restored; its turbine runs the
                             plant's local safe mode meanwhile (thrust within 3 % of its limit, the
                             farm within 5 % of its demand) and the agent takes it back after
  fast                       every process on Fast DDS

Cleanup: every process and namespace this test made is removed on every exit path (pass, failure,
exception, SIGINT/SIGTERM/SIGHUP). If the test is killed outright (SIGKILL), its processes die
with it (PR_SET_PDEATHSIG) and a guardian process (its own session, waiting on a pipe only the
test holds) removes its namespaces; namespaces of an earlier run whose test and guardian are both
gone (their names hold the test's pid) are removed at the start. The test fails if anything of
its own is left at the end.

Exit codes: 0 passed, 1 failed, 77 skipped (namespaces cannot be made here: not root, no `ip`,
or the kernel refuses network namespaces, veth pairs or bridges). CTest reads 77 as "skipped"
(SKIP_RETURN_CODE), never as a pass.
"""

import argparse
import ctypes
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

SKIP = 77
NS_PREFIX = "fmh"  # namespaces: fmh<pid>-<host>
PR_SET_PDEATHSIG = 1
PARTICIPANTS_PER_HOST = 4  # each process is alone on its host: index 0, a few spare
DOMAIN = 7  # any: the namespaces are a network of their own

CASES = {
    "cyclone": {"recorder": "cyclone", "plant": "cyclone", "farm_controller": "cyclone",
                "agents": "cyclone"},
    "plant_fast_agents_cyclone": {"recorder": "cyclone", "plant": "fast",
                                  "farm_controller": "fast", "agents": "cyclone"},
    "fast": {"recorder": "fast", "plant": "fast", "farm_controller": "fast", "agents": "fast"},
    # Real time: agent 1's link is cut for 20 s and restored; see test_link_cut.
    "realtime_link_cut": {"recorder": "cyclone", "plant": "cyclone", "farm_controller": "cyclone",
                          "agents": "cyclone", "real_time": True},
}
CUT_FROM_S, CUT_FOR_S = 15.0, 20.0  # realtime_link_cut: simulated time of the cut, its length
THRUST_LIMIT_N = 450e3


class Skip(Exception):
    pass


class Failure(Exception):
    pass


def log(msg):
    print(f"[multihost] {msg}", flush=True)


def run(cmd, check=True):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if check and r.returncode != 0:
        raise Failure(f"`{' '.join(cmd)}` failed ({r.returncode}): {r.stdout.strip()}")
    return r


def pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def list_namespaces():
    r = run(["ip", "netns", "list"], check=False)
    return [line.split()[0] for line in r.stdout.splitlines() if line.strip()]


def kill_namespace_processes(ns):
    """SIGTERM, then SIGKILL, every process still inside namespace `ns`."""
    for sig, grace in ((signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        pids = [int(p) for p in run(["ip", "netns", "pids", ns], check=False).stdout.split()]
        if not pids:
            return
        for p in pids:
            try:
                os.kill(p, sig)
            except ProcessLookupError:
                pass
        end = time.monotonic() + grace
        while time.monotonic() < end and any(pid_alive(p) for p in pids):
            time.sleep(0.1)


def delete_namespace(ns):
    kill_namespace_processes(ns)
    run(["ip", "netns", "delete", ns], check=False)
    # Files `ip netns exec` mounts over /etc in the namespace (run_deploy_in_namespaces.py).
    shutil.rmtree(f"/etc/netns/{ns}", ignore_errors=True)


def reap_stale_namespaces():
    """Namespaces of earlier runs of this test whose process is gone (killed, e.g. by a timeout)."""
    for ns in list_namespaces():
        m = re.match(rf"^{NS_PREFIX}(\d+)-", ns)
        if m and int(m.group(1)) != os.getpid() and not pid_alive(int(m.group(1))):
            log(f"removing namespace {ns} left by a test process that no longer exists")
            delete_namespace(ns)


def start_guardian(pid):
    """A process of its own session that removes this test's namespaces (and whatever runs in
    them) if the test dies without doing it, e.g. killed by SIGKILL: it waits for the end of a
    pipe that only the test holds. Returns (write end, guardian pid)."""
    r, w = os.pipe()
    child = os.fork()
    if child == 0:
        try:
            os.close(w)
            os.setsid()
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            signal.signal(signal.SIGTERM, signal.SIG_IGN)
            signal.signal(signal.SIGHUP, signal.SIG_IGN)
            while os.read(r, 1):
                pass
            for ns in list_namespaces():
                if ns.startswith(f"{NS_PREFIX}{pid}-"):
                    delete_namespace(ns)
        finally:
            os._exit(0)
    os.close(r)
    return w, child


def die_with_parent():
    # In the child between fork and exec: SIGKILL when the test process dies, whatever kills it.
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)


class Network:
    """A bridge in a namespace of its own and one namespace per host, each with a veth pair."""

    def __init__(self, hosts):
        pid = os.getpid()
        self.pid = pid
        # Addresses of this test's own: 10.(64 + pid / 256 % 64).(pid % 256).0/24. Nothing of it
        # is routed on the host, so it cannot clash with the host's networks or another test's.
        self.subnet = f"10.{64 + (pid // 256) % 64}.{pid % 256}"
        self.switch = f"{NS_PREFIX}{pid}-sw"
        self.hosts = {}  # name -> (namespace, address)
        for i, name in enumerate(hosts):
            self.hosts[name] = (f"{NS_PREFIX}{pid}-{name}", f"{self.subnet}.{10 + i}")
        self.made = []

    def namespace(self, host):
        return self.hosts[host][0]

    def address(self, host):
        return self.hosts[host][1]

    def _add_namespace(self, ns):
        run(["ip", "netns", "add", ns])
        self.made.append(ns)
        run(["ip", "-n", ns, "link", "set", "lo", "up"])

    def create(self):
        # The probe: if the kernel or our privileges do not allow namespaces, veth pairs or
        # bridges, the test cannot run here and says so (skip); after it, any error is a failure.
        try:
            self._add_namespace(self.switch)
            run(["ip", "-n", self.switch, "link", "add", "br0", "type", "bridge"])
            run(["ip", "-n", self.switch, "link", "add", "probe0", "type", "veth", "peer", "name",
                 "probe1"])
            run(["ip", "-n", self.switch, "link", "delete", "probe0"])
        except Failure as e:
            raise Skip(f"cannot make network namespaces, veth pairs and a bridge here: {e}")
        run(["ip", "-n", self.switch, "link", "set", "br0", "type", "bridge", "forward_delay",
             "0"])
        run(["ip", "-n", self.switch, "link", "set", "br0", "up"])
        for i, (host, (ns, addr)) in enumerate(self.hosts.items()):
            self._add_namespace(ns)
            port = f"p{i}"
            # The pair is made in the switch namespace with its peer end straight in the host's
            # namespace (as eth0): no end of it ever exists in the host's own namespace.
            run(["ip", "-n", self.switch, "link", "add", port, "type", "veth", "peer", "name",
                 "eth0", "netns", ns])
            run(["ip", "-n", self.switch, "link", "set", port, "master", "br0", "up"])
            run(["ip", "-n", ns, "addr", "add", f"{addr}/24", "dev", "eth0"])
            run(["ip", "-n", ns, "link", "set", "eth0", "up"])
        log(f"network: bridge in {self.switch}, {len(self.hosts)} hosts in {self.subnet}.0/24: " +
            ", ".join(f"{h}={a}" for h, (_, a) in self.hosts.items()))

    def check_reachable(self):
        if not shutil.which("ping"):
            return
        first = next(iter(self.hosts))
        for host in self.hosts:
            r = run(["ip", "netns", "exec", self.namespace(first), "ping", "-c", "1", "-W", "2",
                     self.address(host)], check=False)
            if r.returncode != 0:
                raise Failure(f"{first} cannot reach {host} ({self.address(host)}): {r.stdout}")

    def traffic(self, host):
        """(received, sent) bytes of the host's eth0 so far."""
        r = run(["ip", "-j", "-s", "-n", self.namespace(host), "link", "show", "dev", "eth0"])
        stats = json.loads(r.stdout)[0]["stats64"]
        return stats["rx"]["bytes"], stats["tx"]["bytes"]

    def destroy(self):
        for ns in reversed(self.made):
            delete_namespace(ns)
        self.made = []
        left = [ns for ns in list_namespaces() if ns.startswith(f"{NS_PREFIX}{self.pid}-")]
        return left


class Process:
    def __init__(self, name, host, argv, log_path, net):
        self.name = name
        self.log_path = log_path
        ns = net.namespace(host)
        # ip netns exec -> unshare -> sh -> the program, each exec'ing the next: one pid. The
        # mount namespace of its own gives the process a private /dev/shm, as a container has.
        wrapper = ["ip", "netns", "exec", ns, "unshare", "--mount", "--propagation", "private",
                   "/bin/sh", "-c", 'mount -t tmpfs -o size=64m tmpfs /dev/shm && exec "$@"',
                   name] + argv
        self.log = open(log_path, "w")
        self.popen = subprocess.Popen(wrapper, stdout=self.log, stderr=subprocess.STDOUT,
                                      stdin=subprocess.DEVNULL, preexec_fn=die_with_parent,
                                      start_new_session=True)
        self.peak_rss_kib = 0

    def sample(self):
        try:
            with open(f"/proc/{self.popen.pid}/status") as f:
                for line in f:
                    if line.startswith("VmHWM:"):
                        self.peak_rss_kib = max(self.peak_rss_kib, int(line.split()[1]))
        except OSError:
            pass

    def poll(self):
        return self.popen.poll()

    def stop(self):
        if self.popen.poll() is None:
            self.popen.send_signal(signal.SIGTERM)
            try:
                self.popen.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.popen.kill()
                self.popen.wait()
        self.log.close()

    def tail(self, lines=15):
        try:
            with open(self.log_path) as f:
                return "".join(f.readlines()[-lines:])
        except OSError:
            return ""


def write_scenario(path, source_dir, duration_s):
    """farm_row5_derate_upstream on the first three turbines of its row (row3_7d.yaml beside
    it), shortened to `duration_s`: turbine 1 derated to 4 MW at a third of the run,
    thrust-limited to 450 kN from two thirds on (its weaker wake lifts the power behind it)."""
    configs = os.path.join(source_dir, "configs")
    farm = os.path.join(os.path.dirname(path), "row3_7d.yaml")
    with open(os.path.join(configs, "farms", "row5_7d.yaml")) as f:
        row5 = f.read()
    # row5_7d.yaml less its last two turbines, with its turbine library made absolute.
    row3 = row5.replace("name: row5_7d", "name: row3_7d").replace(
        "turbine_library: ../turbines", f"turbine_library: {configs}/turbines")
    row3 = "".join(line for line in row3.splitlines(keepends=True)
                   if "x_m: 3746.4" not in line and "x_m: 4995.2" not in line)
    if row3.count("{type: dtu10mw") != 3 or f"{configs}/turbines" not in row3:
        raise Failure("configs/farms/row5_7d.yaml changed: cannot derive a 3-turbine row")
    with open(farm, "w") as f:
        f.write(row3)
    t1, t2 = duration_s / 3, 2 * duration_s / 3
    text = f"""# Written by tests/multihost/run_multihost_test.py
name: multihost_row3
description: 3 x DTU 10 MW row at 7 D, 9 m/s; T1 derated at {t1:g} s, limited to 450 kN at {t2:g} s
farm: {farm}
controller: {configs}/controllers/dtu10mw.yaml
duration_s: {duration_s:g}
control_step_s: 0.05
output_every: 2
seed: 1
wake_dynamics:
  wake_step_s: 1.0
  ct_filter_time_constant_s: 5.0
  advection_factor: 1.0
wind:
  speed_m_s: 9.0
  direction_deg: 270.0
references:
  turbines:
    - id: 1
      power_w: {{type: steps, initial: 10.0e6, times_s: [{t1:g}], values: [4.0e6]}}
      thrust_limit_n: 450.0e3
      thrust_limit_from_s: {t2:g}
"""
    with open(path, "w") as f:
        f.write(text)


def read_manifest(folder):
    with open(os.path.join(folder, "manifest.json")) as f:
        return json.load(f)


def read_csv(path):
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    names = rows[0].strip().split(",")
    return [dict(zip(names, map(float, r.strip().split(",")))) for r in rows[1:]]


def check_link_cut(dds_dir, cut_at_s, restored_at_s):
    """What the run recorded while agent 1 was cut off: its turbine under the plant's local
    safe mode (thrust within 3 % of its limit), the farm within 5 % of its demand, and the agent
    back in control after the link came back."""
    with open(os.path.join(dds_dir, "summary.json")) as f:
        rt = json.load(f)["real_time"]
    spells = [s for s in rt["local_control"] if s["turbine"] == 1]
    if len(spells) != 1:
        raise Failure(f"expected one local-control spell of turbine 1, got {spells}")
    spell = spells[0]
    if not (cut_at_s < spell["from_s"] < restored_at_s < spell["to_s"] < 59.0):
        raise Failure(f"turbine 1 local from {spell['from_s']} s to {spell['to_s']} s; link cut "
                      f"from {cut_at_s:.2f} s to {restored_at_s:.2f} s")
    if rt["retakes"] < 1:
        raise Failure(f"no hand-back: {rt}")
    t1 = read_csv(os.path.join(dds_dir, "turbine_01.csv"))
    # While it is away (cut to hand-back); after it, its agent and the dispatch are in charge.
    thrust = max(r["RotThrust_kN"] * 1e3 for r in t1 if cut_at_s <= r["Time_s"] <= spell["to_s"])
    after = max(r["RotThrust_kN"] * 1e3 for r in t1 if r["Time_s"] > spell["to_s"])
    if thrust > 1.03 * THRUST_LIMIT_N:
        raise Failure(f"turbine 1 thrust {thrust / 1e3:.1f} kN while cut off (limit 450 kN)")
    farm = read_csv(os.path.join(dds_dir, "farm.csv"))
    error = max(abs(r["FarmPwr_kW"] - r["FarmDemand_kW"]) / r["FarmDemand_kW"] for r in farm
                if r["Time_s"] >= 10)
    if error > 0.05:
        raise Failure(f"farm power {100 * error:.2f} % off its demand")
    log(f"link cut {cut_at_s:.2f} s .. {restored_at_s:.2f} s: turbine 1 local from "
        f"{spell['from_s']:.2f} s (detected after {spell['from_s'] - cut_at_s:.2f} s), back at "
        f"{spell['to_s']:.2f} s ({spell['to_s'] - restored_at_s:.2f} s after the link); max thrust "
        f"{thrust / 1e3:.1f} kN while away, {after / 1e3:.1f} kN after; farm power error max {100 * error:.2f} % of demand from 10 s")


def test(args, state):
    case = CASES[args.case]
    real_time = case.get("real_time", False)
    farmsim = os.path.join(args.bin_dir, "farmsim")
    for exe in ("farmsim", "farm_plant", "turbine_agent", "farm_controller"):
        if not os.access(os.path.join(args.bin_dir, exe), os.X_OK):
            raise Failure(f"{exe} not found in {args.bin_dir} (build the farmsim target)")
    if os.geteuid() != 0:
        raise Skip("network namespaces need root (CAP_SYS_ADMIN, CAP_NET_ADMIN); "
                   "this test runs as uid %d" % os.geteuid())
    for tool in ("ip", "unshare"):
        if not shutil.which(tool):
            raise Skip(f"`{tool}` is not installed (iproute2, util-linux)")

    shutil.rmtree(args.work_dir, ignore_errors=True)
    os.makedirs(args.work_dir)
    if real_time:
        scenario = os.path.join(args.source_dir, "configs", "scenarios", "farm_row3_faults.yaml")
    else:
        scenario = os.path.join(args.work_dir, "multihost_row3.yaml")
        write_scenario(scenario, args.source_dir, args.duration_s)
    turbines = [1, 2, 3]
    rt_flag = ["--real-time"] if real_time else []

    # The reference: the same scenario in one process.
    t0 = time.monotonic()
    ref_dir = os.path.join(args.work_dir, "inproc")
    r = run([farmsim, "run", scenario, "--transport", "inproc", "--out", ref_dir, "--no-plots",
             "--quiet"], check=False)
    if r.returncode != 0:
        raise Failure(f"the in-process run failed ({r.returncode}): {r.stdout}")
    inproc_s = time.monotonic() - t0
    ref = read_manifest(ref_dir)
    log(f"in-process run: output_hash {ref['output_hash']} in {inproc_s:.1f} s")

    reap_stale_namespaces()
    hosts = ["recorder", "plant", "farm-controller"] + [f"agent-{i}" for i in turbines]
    net = Network(hosts)
    state["net"] = net
    net.create()
    net.check_reachable()
    peers = ",".join(net.address(h) for h in hosts)
    run_id = f"multihost-{os.getpid()}"
    common = ["--scenario", scenario, "--domain", str(DOMAIN), "--network", "peers", "--peers",
              peers, "--participants-per-host", str(PARTICIPANTS_PER_HOST), "--run-id", run_id,
              "--start-timeout-s", str(args.start_timeout_s), "--step-timeout-s",
              str(args.step_timeout_s)] + rt_flag
    logs = os.path.join(args.work_dir, "logs")
    os.makedirs(logs)
    procs = state["procs"]

    def service(name, host, exe, vendor, extra=()):
        argv = [os.path.join(args.bin_dir, exe)] + common + ["--dds", vendor] + list(extra)
        procs.append(Process(name, host, argv, os.path.join(logs, f"{name}.log"), net))

    t0 = time.monotonic()
    service("plant", "plant", "farm_plant", case["plant"])
    service("farm_controller", "farm-controller", "farm_controller", case["farm_controller"])
    for i in turbines:
        service(f"agent_{i}", f"agent-{i}", "turbine_agent", case["agents"],
                ["--turbine-id", str(i)])
    dds_dir = os.path.join(args.work_dir, "dds")
    recorder = Process(
        "recorder", "recorder",
        [farmsim, "run", scenario, "--transport", "dds", "--external",
         "plant,farm_controller,agents", "--dds", case["recorder"], "--domain", str(DOMAIN),
         "--network", "peers", "--peers", peers, "--run-id", run_id, "--out", dds_dir,
         "--no-plots", "--start-timeout-s", str(args.start_timeout_s), "--step-timeout-s",
         str(args.step_timeout_s)] + rt_flag,
        os.path.join(logs, "recorder.log"), net)
    procs.append(recorder)

    # realtime_link_cut: agent 1's veth port on the bridge goes down at CUT_FROM_S of simulated
    # time and up again CUT_FOR_S later (step 0 begins start_lead_s = 2 s after the Start).
    cut = {"port": f"p{hosts.index('agent-1')}", "started": None, "down": None, "up": None}
    deadline = time.monotonic() + args.timeout_s
    while recorder.poll() is None:
        for p in procs:
            p.sample()
        if real_time:
            now = time.time()
            if cut["started"] is None:
                with open(recorder.log_path) as f:
                    if "started:" in f.read():
                        cut["started"] = now
            elif cut["down"] is None and now >= cut["started"] + 2 + CUT_FROM_S:
                run(["ip", "-n", net.switch, "link", "set", cut["port"], "down"])
                cut["down"] = time.time()
                log(f"agent-1's link cut ({cut['port']} down)")
            elif (cut["down"] is not None and cut["up"] is None and
                  now >= cut["down"] + CUT_FOR_S):
                run(["ip", "-n", net.switch, "link", "set", cut["port"], "up"])
                cut["up"] = time.time()
                log(f"agent-1's link restored ({cut['port']} up)")
        if time.monotonic() > deadline:
            raise Failure(f"the run did not end within {args.timeout_s} s; recorder log:\n"
                          f"{recorder.tail()}")
        time.sleep(0.5)
    recorder_s = time.monotonic() - t0
    # The services leave by themselves after the Stop.
    end = time.monotonic() + 60
    while time.monotonic() < end and any(p.poll() is None for p in procs):
        time.sleep(0.2)
    codes = {p.name: p.poll() for p in procs}
    bad = {n: c for n, c in codes.items() if c != 0}
    if bad:
        details = "\n".join(f"--- {p.name} (exit {codes[p.name]}):\n{p.tail()}" for p in procs
                            if p.name in bad)
        raise Failure(f"processes did not complete: {bad}\n{details}")

    # The run's data went over the veth interfaces: every host sent and received on its eth0.
    traffic = {h: net.traffic(h) for h in hosts}
    quiet = {h: t for h, t in traffic.items() if min(t) < 10000}
    if quiet:
        raise Failure(f"hosts with (almost) no traffic on eth0, (rx, tx) bytes: {quiet}")

    m = read_manifest(dds_dir)
    if not m.get("complete"):
        raise Failure(f"the DDS run is incomplete: {m.get('failure')}")
    # Every process took part from its own host, on the vendor the case gives it.
    seen = {}
    for p in m["processes"]:
        role = p["role"].replace(" ", "_")  # "farm controller" in the manifest
        key = role if role != "agent" else f"agent:{p['turbine']}"
        seen[key] = p["vendor"]
    want = {"recorder": case["recorder"], "plant": case["plant"],
            "farm_controller": case["farm_controller"]}
    want.update({f"agent:{i}": case["agents"] for i in turbines})
    if seen != want:
        raise Failure(f"processes and vendors of the run: {seen}, expected {want}")
    if real_time:
        if cut["up"] is None:
            raise Failure("the run ended before the link was restored")
        t0_wall = m["run"]["start_wall_ns"] * 1e-9
        check_link_cut(dds_dir, cut["down"] - t0_wall, cut["up"] - t0_wall)
        return
    if m["output_hash"] != ref["output_hash"]:
        raise Failure(f"output_hash over {len(hosts)} hosts {m['output_hash']} != in-process "
                      f"{ref['output_hash']}")
    run_info = m.get("run", {})
    report = {
        "case": args.case,
        "hosts": {h: net.address(h) for h in hosts},
        "output_hash": m["output_hash"],
        "inproc_wall_s": round(inproc_s, 2),
        "dds_wall_s": round(recorder_s, 2),
        "join_wall_s": run_info.get("join_wall_s"),
        "stepping_wall_s": run_info.get("stepping_wall_s"),
        "steps": m.get("steps"),
        "peak_rss_kib": {p.name: p.peak_rss_kib for p in procs},
        "eth0_rx_tx_bytes": traffic,
    }
    with open(os.path.join(args.work_dir, "report.json"), "w") as f:
        json.dump(report, f, indent=2)
    log(f"{args.case}: output_hash {m['output_hash']} over {len(hosts)} namespaces, equal to the "
        f"in-process run; wall {recorder_s:.1f} s (join {run_info.get('join_wall_s', 0):.1f} s, "
        f"stepping {run_info.get('stepping_wall_s', 0):.1f} s for {m.get('steps')} steps), "
        f"in-process {inproc_s:.1f} s")
    log("peak RSS (KiB): " + ", ".join(f"{p.name} {p.peak_rss_kib}" for p in procs))
    log("eth0 traffic (rx/tx kB): " + ", ".join(
        f"{h} {t[0] // 1000}/{t[1] // 1000}" for h, t in traffic.items()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", choices=sorted(CASES), required=True)
    ap.add_argument("--bin-dir", required=True, help="folder of farmsim and the services")
    ap.add_argument("--source-dir", required=True, help="the project's source tree (configs/)")
    ap.add_argument("--work-dir", required=True)
    ap.add_argument("--duration-s", type=float, default=60.0)
    ap.add_argument("--timeout-s", type=float, default=600.0,
                    help="the longest the DDS run may take (keep below CTest's TIMEOUT)")
    ap.add_argument("--start-timeout-s", type=float, default=120.0)
    ap.add_argument("--step-timeout-s", type=float, default=60.0)
    args = ap.parse_args()

    def on_signal(sig, _frame):
        raise Failure(f"interrupted by signal {sig}")

    for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
        signal.signal(sig, on_signal)

    state, rc = {"net": None, "procs": []}, 1
    guard, guardian = start_guardian(os.getpid())
    try:
        test(args, state)
        rc = 0
    except Skip as e:
        print(f"SKIPPED: {e}", flush=True)
        rc = SKIP
    except Failure as e:
        print(f"FAILED: {e}", flush=True)
    finally:
        # Cleanup on every path; a second signal must not interrupt it.
        for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
            signal.signal(sig, signal.SIG_IGN)
        for p in state["procs"]:
            p.stop()
        left_ns = state["net"].destroy() if state["net"] else []
        os.close(guard)  # the guardian finds nothing left to remove and ends
        os.waitpid(guardian, 0)
        left_procs = [p.name for p in state["procs"] if p.popen.poll() is None]
        if left_ns or left_procs:
            print(f"FAILED: left behind: namespaces {left_ns}, processes {left_procs}",
                  flush=True)
            rc = 1
    return rc


if __name__ == "__main__":
    sys.exit(main())
