#!/usr/bin/python3
"""run_interop_test.py: CTest driver of farm_status_client against interop_status_publisher.

    /usr/bin/python3 run_interop_test.py --case CASE --client EXE --publisher EXE
        --compare compare_status.py --work-dir DIR [--domain D]

Each case starts the Fast DDS client (and, but for `timeout` and `sigterm`, the Cyclone DDS
publisher) in a DDS domain of its own and checks their exit status and messages:
  roundtrip        3 turbines x 401 steps: the client passes, its CSV has every sample and
                   compare_status.py finds it equal to the publisher's results folder; then
                   compare_status.py must fail on a corrupted results value, a recorded step the
                   client lacks and an unrecorded step the client lacks.
  missing_step     one TurbineStatus not sent: the client fails naming turbine and step.
  duplicate        one sent twice; out_of_order: two swapped; non_finite: a NaN;
  unknown_turbine  a sample for turbine 9 of 3; stop_failed: Stop with STOP_FAILED.
  timeout          no run at all: the client gives up after --timeout-s with a message.
  sigterm          SIGTERM, then SIGINT, while waiting: it deletes its entities and exits 1.
  farmsim_cyclone, farmsim_fast, farmsim_mixed (need --farmsim and --scenario): the real thing,
                   `farmsim run SCENARIO --domain D --observers 1 --dds VENDOR` with the client
                   observing; both must pass and compare_status.py must find the client's CSV
                   equal to the run's results folder.
  farmsim_secure   the same under DDS Security (`farmsim run --secure --dds mixed`: the client,
                   on Fast DDS, reads writers of both vendors), the client with the observer_1
                   files of `farmsim security init DIR SCENARIO --observers 1 --mixed-vendors`:
                   it joins and reads every status; compare_status.py finds its CSV equal to the
                   run's results.
  farmsim_secure_uncertified  a secured run (no observer waited for) with the client joining
                   without certificates: it matches no writer and reads nothing (times out), and
                   the run's output_hash equals the in-process run's.
The domain is leased from 70..100 (the project's test range) with an exclusive flock on
$TMPDIR/farm-dds-domain-<id>.lock, the protocol of transport/domain_lease.h, so concurrent tests
never share a domain; only domains whose ports lie outside the ephemeral port range (all of
70..100 with Linux's default 32768..60999) are used, see isolated_domains(). Every child is killed if the driver exits or dies (PR_SET_PDEATHSIG and a
finally clause). Exit status 0: the case passed. Standard library only.
"""

import argparse
import ctypes
import fcntl
import os
import shutil
import signal
import subprocess
import sys
import time

TEST_DOMAIN_FIRST, TEST_DOMAIN_LAST = 70, 100  # transport/domain_lease.h
CHILD_TIMEOUT_S = 90

_children = []


class Failure(Exception):
    pass


def isolated_domains():
    """The test domains whose RTPS port block (7400 + 250 d .. + 249) lies outside the kernel's
    ephemeral port range. Another process's kernel-chosen port can then never be one of the
    domain's well-known ports, through which that process (Cyclone receives on such a socket by
    default) would discover our participants although it is in another domain: Fast DDS 2.9 and
    Cyclone DDS 0.10 do not reject a foreign domain id (seen here: a client in domain 205 talked
    to a publisher in domain 193 listening on port 58708 = 7400 + 250 * 205 + 10 + 2 * 24)."""
    try:
        with open("/proc/sys/net/ipv4/ip_local_port_range") as f:
            low, high = (int(x) for x in f.read().split())
    except (OSError, ValueError):
        low, high = 32768, 60999  # the Linux default
    return [d for d in range(TEST_DOMAIN_FIRST, TEST_DOMAIN_LAST + 1)
            if 7400 + 250 * d + 249 < low or 7400 + 250 * d > high]


def lease_domain(wait_s=120):
    """(domain id, fd): the fd holds the lock until this process exits. Waits while all are
    taken (other tests hold them)."""
    tmp = (os.environ.get("TMPDIR") or "/tmp").rstrip("/") or "/"
    domains = isolated_domains()
    if not domains:
        raise Failure(f"no domain in {TEST_DOMAIN_FIRST}..{TEST_DOMAIN_LAST} has its ports "
                      "outside the ephemeral port range")
    deadline = time.monotonic() + wait_s
    while True:
        for k in range(len(domains)):
            domain = domains[(os.getpid() + k) % len(domains)]
            path = os.path.join(tmp, f"farm-dds-domain-{domain}.lock")
            try:
                fd = os.open(path, os.O_RDONLY | os.O_CREAT | os.O_CLOEXEC, 0o666)
            except OSError:
                continue
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                return domain, fd
            except OSError:
                os.close(fd)
        if time.monotonic() > deadline:
            raise Failure(f"no free DDS domain among {domains} within {wait_s} s")
        time.sleep(0.5)


def _die_with_parent():
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


class Child:
    def __init__(self, name, argv, work):
        self.name = name
        self.argv = argv
        self.out_path = os.path.join(work, f"{name}.stdout")
        self.err_path = os.path.join(work, f"{name}.stderr")
        with open(self.out_path, "w") as out, open(self.err_path, "w") as err:
            self.proc = subprocess.Popen(argv, stdout=out, stderr=err, stdin=subprocess.DEVNULL,
                                         preexec_fn=_die_with_parent)
        self.started = time.monotonic()
        _children.append(self)
        print(f"started {name} (pid {self.proc.pid}): {' '.join(argv)}", flush=True)

    def wait(self, timeout=CHILD_TIMEOUT_S):
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired as e:
            raise Failure(f"{self.name} still running after {timeout} s") from e
        print(f"{self.name} exited {rc} after {time.monotonic() - self.started:.2f} s", flush=True)
        return rc

    def stderr(self):
        with open(self.err_path) as f:
            return f.read()

    def stdout(self):
        with open(self.out_path) as f:
            return f.read()

    def dump(self):
        for label, text in (("stdout", self.stdout()), ("stderr", self.stderr())):
            if text.strip():
                print(f"--- {self.name} {label}:\n{text.rstrip()}")


def kill_children():
    for c in _children:
        if c.proc.poll() is None:
            c.proc.terminate()
            try:
                c.proc.wait(5)
            except subprocess.TimeoutExpired:
                c.proc.kill()
                c.proc.wait()


def expect(condition, message):
    if not condition:
        raise Failure(message)


def expect_in(needle, text, who):
    expect(needle in text, f"{who}: expected '{needle}' in:\n{text}")


class Case:
    def __init__(self, args, domain):
        self.args = args
        self.domain = domain
        self.work = args.work_dir
        self.client_csv = os.path.join(self.work, "client.csv")
        self.results = os.path.join(self.work, "results")

    def client(self, turbines, timeout_s=60, name="client", extra=()):
        return Child(name, [self.args.client, "--domain", str(self.domain), "--turbines",
                            str(turbines), "--out", self.client_csv, "--timeout-s",
                            str(timeout_s), *extra], self.work)

    def security_init(self, observers, mixed_vendors=False):
        sec = os.path.join(self.work, "security")
        p = subprocess.run([self.args.farmsim, "security", "init", sec, self.args.scenario,
                            "--observers", str(observers)] +
                           (["--mixed-vendors"] if mixed_vendors else []),
                           capture_output=True, text=True, timeout=120)
        expect(p.returncode == 0, f"farmsim security init failed:\n{p.stdout}{p.stderr}")
        return sec

    def output_hash(self, results):
        import json
        with open(os.path.join(results, "manifest.json")) as f:
            m = json.load(f)
        expect(m.get("complete"), f"{results}: the run is not complete")
        return m["output_hash"]

    def publisher(self, turbines, steps, *extra):
        return Child("publisher", [self.args.publisher, "--domain", str(self.domain),
                                   "--turbines", str(turbines), "--steps", str(steps),
                                   "--timeout-s", "60", *extra], self.work)

    def compare(self, client_csv, results):
        p = subprocess.run([sys.executable, "-B", self.args.compare, client_csv, results],
                           capture_output=True, text=True, timeout=120)
        return p.returncode, p.stdout + p.stderr

    # A run whose client must fail naming `needle`; the publisher must complete.
    def faulty_run(self, needle, *fault, turbines=3, steps=100, publisher_first=False):
        if publisher_first:
            pub = self.publisher(turbines, steps, *fault)
            cli = self.client(turbines)
        else:
            cli = self.client(turbines)
            pub = self.publisher(turbines, steps, *fault)
        rc_cli, rc_pub = cli.wait(), pub.wait()
        expect(rc_pub == 0, f"publisher exited {rc_pub}")
        expect(rc_cli == 1, f"client exited {rc_cli}, expected 1")
        expect_in(needle, cli.stderr(), "client stderr")
        expect_in("FAILED", cli.stderr(), "client stderr")

    def roundtrip(self):
        turbines, steps = 3, 400
        cli = self.client(turbines)
        pub = self.publisher(turbines, steps, "--results", self.results, "--output-every", "4")
        rc_cli, rc_pub = cli.wait(), pub.wait()
        expect(rc_pub == 0, f"publisher exited {rc_pub}")
        expect(rc_cli == 0, f"client exited {rc_cli}")
        expect_in("OK", cli.stdout(), "client stdout")
        with open(self.client_csv) as f:
            lines = f.read().splitlines()
        expect(len(lines) == 1 + turbines * (steps + 1),
               f"client CSV has {len(lines) - 1} samples, expected {turbines * (steps + 1)}")
        expect(lines[1].split(",")[8] == "inf", f"turbine 1 thrust_limit_n not inf: {lines[1]}")
        rc, text = self.compare(self.client_csv, self.results)
        expect(rc == 0, f"compare_status failed on a good run ({rc}):\n{text}")
        print(text.strip())

        # compare_status must see a changed value ...
        bad = os.path.join(self.work, "results_bad")
        shutil.copytree(self.results, bad)
        path = os.path.join(bad, "turbine_02.csv")
        with open(path) as f:
            rows = f.read().splitlines()
        header = rows[0].split(",")
        col, row = header.index("PwrDem_kW"), 1 + 100 // 4  # step 100
        cells = rows[row].split(",")
        cells[col] = "%.10g" % (float(cells[col]) * (1 + 1e-7))
        rows[row] = ",".join(cells)
        with open(path, "w") as f:
            f.write("\n".join(rows) + "\n")
        rc, text = self.compare(self.client_csv, bad)
        expect(rc == 1, f"compare_status accepted a changed value ({rc}):\n{text}")
        expect_in("MISMATCH: turbine 2, step 100, PwrDem_kW", text, "compare_status")

        # ... a recorded step the client lacks, and an unrecorded one.
        for turbine, step, needle in ((3, 200, "MISMATCH: turbine 3, step 200 "),
                                      (3, 201, "MISMATCH: turbine 3: the client lacks 1 of steps "
                                               "0..400, first 201")):
            cut = os.path.join(self.work, f"client_without_{turbine}_{step}.csv")
            with open(cut, "w") as f:
                f.write("\n".join(l for l in lines if not l.startswith(f"{turbine},{step},"))
                        + "\n")
            rc, text = self.compare(cut, self.results)
            expect(rc == 1, f"compare_status accepted a missing step ({rc}):\n{text}")
            expect_in(needle, text, "compare_status")

    def farmsim(self, vendor, client_extra=(), run_extra=()):
        expect(self.args.farmsim and self.args.scenario, "this case needs --farmsim and --scenario")
        turbines = 5  # interop_row5.yaml
        cli = self.client(turbines, timeout_s=240, extra=client_extra)
        run = Child("farmsim", [self.args.farmsim, "run", self.args.scenario, "--out",
                                self.results, "--no-plots", "--quiet", "--domain",
                                str(self.domain), "--observers", "1", "--dds", vendor,
                                *run_extra], self.work)
        rc_run = run.wait(300)
        rc_cli = cli.wait(300)
        expect(rc_run == 0, f"farmsim run exited {rc_run}")
        expect(rc_cli == 0, f"client exited {rc_cli}")
        rc, text = self.compare(self.client_csv, self.results)
        expect(rc == 0, f"compare_status failed ({rc}):\n{text}")
        print(text.strip())

    def farmsim_cyclone(self):
        self.farmsim("cyclone")

    def farmsim_fast(self):
        self.farmsim("fast")

    def farmsim_mixed(self):
        self.farmsim("mixed")

    def farmsim_secure(self):
        expect(self.args.farmsim and self.args.scenario, "this case needs --farmsim and --scenario")
        sec = self.security_init(1, mixed_vendors=True)
        self.farmsim("mixed", client_extra=("--security", sec, "--participant", "observer_1"),
                     run_extra=("--secure", "--security", sec))

    def farmsim_secure_uncertified(self):
        expect(self.args.farmsim and self.args.scenario, "this case needs --farmsim and --scenario")
        turbines = 5  # interop_row5.yaml
        sec = self.security_init(0)
        ref = os.path.join(self.work, "inproc")
        p = subprocess.run([self.args.farmsim, "run", self.args.scenario, "--transport", "inproc",
                            "--out", ref, "--no-plots", "--quiet"], capture_output=True,
                           text=True, timeout=300)
        expect(p.returncode == 0, f"the in-process run failed:\n{p.stdout}{p.stderr}")
        want = self.output_hash(ref)
        cli = self.client(turbines, timeout_s=30)
        run = Child("farmsim", [self.args.farmsim, "run", self.args.scenario, "--out",
                                self.results, "--no-plots", "--quiet", "--domain",
                                str(self.domain), "--dds", "fast", "--secure", "--security",
                                sec], self.work)
        rc_run = run.wait(300)
        rc_cli = cli.wait(300)
        expect(rc_run == 0, f"farmsim run exited {rc_run}")
        expect(rc_cli == 1, f"the client without certificates exited {rc_cli}, expected 1")
        expect_in(f"timeout: matched only 0 of {turbines} TurbineStatus writers", cli.stderr(),
                  "client")
        with open(self.client_csv) as f:
            lines = f.read().splitlines()
        expect(len(lines) == 1, f"the client without certificates read {len(lines) - 1} samples")
        got = self.output_hash(self.results)
        expect(got == want, f"secured run output_hash {got}, in-process {want}")
        print(f"uncertified client: 0 writers matched, 0 samples; output_hash {got} as in-process")

    def missing_step(self):
        self.faulty_run("turbine 2: step 57 missing (step 58 followed step 56)", "--skip", "2:57",
                        publisher_first=True)

    def duplicate(self):
        self.faulty_run("turbine 1: step 10 received twice (duplicate)",
                        "--duplicate", "1:10")

    def out_of_order(self):
        self.faulty_run("turbine 3: step 30 arrived after step 31 (out of order or duplicate)", "--swap", "3:30")

    def non_finite(self):
        self.faulty_run("turbine 2, step 20: wind_estimate_m_s = nan (must be finite)", "--nan",
                        "2:20")

    def unknown_turbine(self):
        self.faulty_run("TurbineStatus for turbine id 9 (outside 1..3) at step 0",
                        "--foreign-turbine", "9")

    def stop_failed(self):
        self.faulty_run("the run stopped with reason_code 1", "--stop-reason", "1")

    def timeout(self):
        t0 = time.monotonic()
        cli = self.client(3, timeout_s=2)
        rc = cli.wait()
        elapsed = time.monotonic() - t0
        expect(rc == 1, f"client exited {rc}, expected 1")
        expect_in("timeout: matched only 0 of 3 TurbineStatus writers", cli.stderr(), "client")
        expect(elapsed < 20, f"client took {elapsed:.1f} s to time out after 2 s")

    def sigterm(self):
        for sig, name in ((signal.SIGTERM, "SIGTERM"), (signal.SIGINT, "SIGINT")):
            cli = self.client(3, name=f"client_{name}")
            deadline = time.monotonic() + 30
            while "waiting for" not in cli.stderr():  # the driver may poll; the client may not
                expect(cli.proc.poll() is None, f"client exited early: {cli.proc.returncode}")
                expect(time.monotonic() < deadline, "client did not start")
                time.sleep(0.1)
            time.sleep(0.5)
            t0 = time.monotonic()
            cli.proc.send_signal(sig)
            rc = cli.wait(20)
            expect(rc == 1, f"client exited {rc} on {name}, expected 1")
            expect_in(f"interrupted by {name}", cli.stderr(), "client")
            expect(time.monotonic() - t0 < 10, f"client took too long to stop on {name}")
            with open(self.client_csv) as f:
                expect(f.readline().startswith("turbine_id,step,"), "no CSV header written")


CASES = ["roundtrip", "missing_step", "duplicate", "out_of_order", "non_finite",
         "unknown_turbine", "stop_failed", "timeout", "sigterm", "farmsim_cyclone", "farmsim_fast",
         "farmsim_mixed", "farmsim_secure", "farmsim_secure_uncertified"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--case", required=True, choices=CASES)
    parser.add_argument("--client", required=True)
    parser.add_argument("--publisher", required=True)
    parser.add_argument("--compare", required=True)
    parser.add_argument("--work-dir", required=True)
    parser.add_argument("--farmsim", help="the farmsim executable (farmsim_* cases)")
    parser.add_argument("--scenario", help="the scenario of the farmsim_* cases")
    parser.add_argument("--domain", type=int, help="use this domain instead of leasing one")
    args = parser.parse_args()

    # CTest's timeout (SIGTERM/SIGKILL) or ^C: run the finally clause, which kills the children.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(3))
    shutil.rmtree(args.work_dir, ignore_errors=True)
    os.makedirs(args.work_dir)
    try:
        domain = args.domain
        if domain is None:
            domain, _lock = lease_domain()
        print(f"case {args.case}, DDS domain {domain}, work dir {args.work_dir}", flush=True)
        case = Case(args, domain)
        getattr(case, args.case)()
        print(f"PASS {args.case}")
        return 0
    except Failure as e:
        print(f"FAIL {args.case}: {e}")
        for c in _children:
            c.dump()
        return 1
    finally:
        kill_children()


if __name__ == "__main__":
    sys.exit(main())
