#!/usr/bin/python3
"""The image's entrypoint (deploy/docker/farm-role.sh) and health check
(deploy/docker/farm-healthcheck.sh), without Docker: the scripts run here with stand-ins for the
four executables that print the arguments they were given.

Checks: each role runs its executable with the arguments as given; --turbine-id-from-ordinal
becomes --turbine-id <ordinal + 1> from the host name (a StatefulSet pod's name); a host name
without an ordinal and an unknown role are errors (exit 2); the wait for the peers' names gives
up after FARM_PEER_WAIT_S and starts the service anyway; FARM_AFTER_RUN=idle keeps the container
after the service ended, healthy if it exited 0, and ends on SIGTERM; the health check sees a
DDS participant's UDP port of the domain, and no other.

Exit codes: 0 passed, 1 failed.
"""

import argparse
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

FAILURES = []


def free_domains(count):
    """DDS domain ids none of whose RTPS ports (7400 + 250 d, 250 ports) has a UDP socket here."""
    used = set()
    with open("/proc/net/udp") as f:
        for line in f.readlines()[1:]:
            port = int(line.split()[1].split(":")[1], 16)
            if 7400 <= port < 7400 + 250 * 233:
                used.add((port - 7400) // 250)
    free = [d for d in range(232, -1, -1) if d not in used]
    return free[:count]


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what, flush=True)
    if not cond:
        FAILURES.append(what)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--docker-dir", required=True, help="deploy/docker")
    args = ap.parse_args()
    role = os.path.join(args.docker_dir, "farm-role.sh")
    health = os.path.join(args.docker_dir, "farm-healthcheck.sh")
    work = tempfile.mkdtemp(prefix="farm_entrypoint_")
    procs = []
    try:
        bindir = os.path.join(work, "bin")
        os.makedirs(bindir)
        for exe in ("farm_plant", "turbine_agent", "farm_controller", "farmsim"):
            with open(os.path.join(bindir, exe), "w") as f:
                f.write('#!/bin/sh\necho "%s $*"\nexit "${STUB_EXIT:-0}"\n' % exe)
            os.chmod(os.path.join(bindir, exe), 0o755)
        env = dict(os.environ, PATH=bindir + ":" + os.environ.get("PATH", "/usr/bin:/bin"),
                   FARM_STATE_DIR=work, HOSTNAME="farm-agent-4")

        def run(argv, extra=None, timeout=30):
            e = dict(env, **(extra or {}))
            return subprocess.run(["/bin/sh", role] + argv, env=e, stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True, timeout=timeout)

        r = run(["plant", "--scenario", "/s.yaml", "--network", "peers"])
        check(r.returncode == 0 and r.stdout.strip() ==
              "farm_plant --scenario /s.yaml --network peers", "plant runs farm_plant: " +
              r.stdout.strip())
        r = run(["farm-controller", "--scenario", "/s.yaml"])
        check(r.stdout.strip() == "farm_controller --scenario /s.yaml",
              "farm-controller runs farm_controller")
        r = run(["recorder", "/s.yaml", "--transport", "dds", "--external", "agents"])
        check(r.stdout.strip() == "farmsim run /s.yaml --transport dds --external agents",
              "recorder runs farmsim run: " + r.stdout.strip())
        r = run(["farmsim", "deploy", "compose", "/s.yaml"])
        check(r.stdout.strip() == "farmsim deploy compose /s.yaml", "farmsim passes through")
        r = run(["agent", "--turbine-id-from-ordinal", "--scenario", "/s.yaml", "--dds", "fast"])
        check(r.stdout.strip() == "turbine_agent --turbine-id 5 --scenario /s.yaml --dds fast",
              "agent in pod farm-agent-4 runs turbine 5: " + r.stdout.strip())
        r = run(["agent", "--turbine-id-from-ordinal", "--scenario", "/s.yaml"],
                {"HOSTNAME": "farm-agent-0"})
        check(r.stdout.strip() == "turbine_agent --turbine-id 1 --scenario /s.yaml",
              "ordinal 0 is turbine 1")
        r = run(["agent", "--turbine-id", "3"])
        check(r.stdout.strip() == "turbine_agent --turbine-id 3", "an explicit turbine id stays")
        r = run(["agent", "--turbine-id-from-ordinal"], {"HOSTNAME": "agent"})
        check(r.returncode == 2 and "does not end in -N" in r.stderr,
              "a host name without an ordinal is an error")
        r = run(["plant", "--turbine-id-from-ordinal"])
        check(r.returncode == 2, "--turbine-id-from-ordinal is only for agents")
        r = run(["observer"])
        check(r.returncode == 2 and "unknown role" in r.stderr, "an unknown role is an error")
        r = run(["help"])
        check(r.returncode == 0 and "farm-role" in r.stdout and "agent" in r.stdout, "help")
        r = run(["plant"], {"STUB_EXIT": "3"})
        check(r.returncode == 3, "the service's exit code is the container's")

        t0 = time.monotonic()
        r = run(["plant", "--peers", "localhost,no-such-host.invalid", "--scenario", "/s.yaml"],
                {"FARM_PEER_WAIT_S": "2"})
        waited = time.monotonic() - t0
        check(r.returncode == 0 and "no-such-host.invalid does not resolve" in r.stderr and
              r.stdout.strip() == "farm_plant --peers localhost,no-such-host.invalid --scenario "
              "/s.yaml" and 1.5 < waited < 15,
              f"waits for unresolved peers, then starts anyway ({waited:.1f} s)")
        r = run(["plant", "--peers=localhost"], {"FARM_PEER_WAIT_S": "2"})
        check(r.returncode == 0 and r.stderr == "", "--peers=a,b resolves at once")

        # FARM_AFTER_RUN=idle: stays after the service, healthy after exit 0, ends on SIGTERM.
        domain, other = free_domains(2)
        hc_env = dict(env, FARM_DDS_DOMAIN=str(domain))
        for code, healthy in (("0", True), ("1", False)):
            state = os.path.join(work, "farm-service.exit")
            p = subprocess.Popen(["/bin/sh", role, "plant"],
                                 env=dict(env, FARM_AFTER_RUN="idle", STUB_EXIT=code),
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            procs.append(p)
            end = time.monotonic() + 10
            while not os.path.exists(state) and time.monotonic() < end:
                time.sleep(0.05)
            time.sleep(0.3)
            check(p.poll() is None, f"FARM_AFTER_RUN=idle: stays after the service exited {code}")
            h = subprocess.run(["/bin/sh", health], env=hc_env, stdout=subprocess.PIPE, text=True)
            check((h.returncode == 0) == healthy,
                  f"health after exit {code}: {'healthy' if healthy else 'unhealthy'} "
                  f"({h.stdout.strip()})")
            p.send_signal(signal.SIGTERM)
            try:
                rc = p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                rc = None
            check(rc == int(code), f"SIGTERM ends the idle container with the service's code "
                                   f"({rc})")
            os.remove(state)

        # Health without a state file: a UDP socket in the domain's port block.
        h = subprocess.run(["/bin/sh", health], env=hc_env, stdout=subprocess.PIPE, text=True)
        before = h.returncode
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            s.bind(("127.0.0.1", 7400 + 250 * domain + 10))
            h = subprocess.run(["/bin/sh", health], env=hc_env, stdout=subprocess.PIPE,
                               text=True)
            check(h.returncode == 0, "healthy with a UDP port of the domain bound: " +
                  h.stdout.strip())
            h = subprocess.run(["/bin/sh", health], env=dict(hc_env, FARM_DDS_DOMAIN=str(other)),
                               stdout=subprocess.PIPE, text=True)
            check(h.returncode == 1, "not healthy for another domain")
        except OSError as e:
            print(f"note: port of domain {domain} taken meanwhile ({e}); socket checks not run")
        finally:
            s.close()
        check(before in (0, 1), "health check runs without a participant")
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
        shutil.rmtree(work, ignore_errors=True)
    print(f"entrypoint: {len(FAILURES)} failure(s)", flush=True)
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
