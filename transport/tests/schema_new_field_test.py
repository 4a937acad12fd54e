#!/usr/bin/python3
"""A field added to farm.idl reaches every layer with no other edit.

Copies idl/farm.idl and idl/generate.py to a scratch folder, adds fields there (a double to
TurbineStatus, which StatusRecord also holds 12 times; a bounded string to Announce; an array to
FarmStatus), generates the plain structs and conversions (generate.py), both vendors' types
(fastddsgen, idlc), builds schema_roundtrip.cpp against them and runs it: every field, the new
ones included, must be visited and survive plain -> vendor -> plain for both vendors. Then checks
that generate.py refuses IDL it must not accept, naming the file and line.

    schema_new_field_test.py --source-dir DIR --work-dir DIR --cxx CXX --cc CC
                             --fastddsgen PATH --idlc PATH
"""

import argparse
import os
import re
import shutil
import subprocess
import sys

ADDED = {
    "TurbineStatus": "    double scratch_added_w;        // added by the test, W\n",
    "Announce": "    string<64> scratch_note;       // added by the test\n",
    "FarmStatus": "    uint16 scratch_counts[3];      // added by the test\n",
}
EXPECTED_FIELDS = [
    "TurbineStatus.scratch_added_w",
    "StatusRecord.statuses[0].scratch_added_w",
    "StatusRecord.statuses[11].scratch_added_w",
    "Announce.scratch_note",
    "FarmStatus.scratch_counts[2]",
]


def run(cmd, cwd=None, expect_ok=True):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if expect_ok and p.returncode != 0:
        print(f"command failed ({p.returncode}): {' '.join(cmd)}\n{p.stdout}")
        sys.exit(1)
    return p


def add_fields(idl):
    for struct, line in ADDED.items():
        m = re.search(r"struct " + struct + r" \{.*?\n(  \};)", idl, re.DOTALL)
        if not m:
            sys.exit(f"struct {struct} not found in farm.idl")
        idl = idl[:m.start(1)] + line + idl[m.start(1):]
    return idl


def generate(gen, work, idl_path):
    return run([sys.executable, gen, idl_path,
                "--plain", os.path.join(work, "plain", "idl", "farm_messages.h"),
                "--fast", os.path.join(work, "fast", "farm_wire.h"),
                "--cyclone", os.path.join(work, "cyclone", "farm_wire.h")], expect_ok=False)


def main():
    ap = argparse.ArgumentParser()
    for a in ("--source-dir", "--work-dir", "--cxx", "--cc", "--fastddsgen", "--idlc"):
        ap.add_argument(a, required=True)
    args = ap.parse_args()
    src, work = args.source_dir, args.work_dir
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "fast"))
    os.makedirs(os.path.join(work, "cyclone"))
    gen = os.path.join(work, "generate.py")
    shutil.copy(os.path.join(src, "idl", "generate.py"), gen)
    with open(os.path.join(src, "idl", "farm.idl"), encoding="utf-8") as f:
        original = f.read()
    idl = os.path.join(work, "farm.idl")
    with open(idl, "w", encoding="utf-8") as f:
        f.write(add_fields(original))

    p = generate(gen, work, idl)
    if p.returncode != 0:
        sys.exit(f"generate.py failed on the IDL with the added fields:\n{p.stdout}")
    run([args.fastddsgen, "-replace", "-d", os.path.join(work, "fast"), idl])
    run([args.idlc, "-x", "final", "-Wno-implicit-extensibility", idl],
        cwd=os.path.join(work, "cyclone"))

    # The vendors' generated code is theirs (no warnings asked of it); the test's and the
    # generated conversions build with the project's warnings, as errors.
    objects, jobs = [], []
    vendor = ["-std=c++20", "-O0", "-w", "-isystem", work]
    for source, compiler, flags in [
            (os.path.join(work, "fast", "farm.cxx"), args.cxx, vendor),
            (os.path.join(work, "fast", "farmPubSubTypes.cxx"), args.cxx, vendor),
            (os.path.join(work, "cyclone", "farm.c"), args.cc, ["-O0", "-w", "-isystem", work]),
            (os.path.join(src, "transport", "tests", "schema_roundtrip.cpp"), args.cxx,
             ["-std=c++20", "-O0", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
              "-I", os.path.join(work, "plain"), "-isystem", work])]:
        obj = os.path.join(work, os.path.basename(source) + ".o")
        objects.append(obj)
        jobs.append(([compiler] + flags + ["-c", source, "-o", obj], source))
    for i in range(0, len(jobs), 2):  # two at a time: the machine has two cores
        procs = [(subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                   text=True), source) for cmd, source in jobs[i:i + 2]]
        for proc, source in procs:
            out, _ = proc.communicate()
            if proc.returncode != 0:
                sys.exit(f"compiling {source} failed:\n{out}")
    exe = os.path.join(work, "schema_roundtrip")
    run([args.cxx] + objects + ["-o", exe, "-lfastrtps", "-lfastcdr", "-lddsc"])
    p = run([exe], expect_ok=False)
    print(p.stdout)
    if p.returncode != 0:
        sys.exit("the round trip failed with the added fields")
    listed = set(re.findall(r"^field (\S+)$", p.stdout, re.MULTILINE))
    missing = [f for f in EXPECTED_FIELDS if f not in listed]
    if missing:
        sys.exit(f"the field list does not have the added fields: {missing}")

    # IDL the generator must refuse, with the line of the offence.
    bad_cases = [
        ("@final struct TurbineCommand", "struct TurbineCommand",
         r"must be @final"),
        ("@final struct TurbineCommand", "@appendable struct TurbineCommand",
         r"must be @final .* found @appendable"),
        ("    double pitch_command_rad;", "    @optional double pitch_command_rad;",
         r"@optional is not allowed"),
        ("    double pitch_command_rad;", "    sequence<double, 4> pitch_command_rad;",
         r"sequence members are not supported"),
        ("    double pitch_command_rad;", "    string pitch_command_rad;",
         r"unbounded string"),
        ("    double pitch_command_rad;", "    typedef double pitch_command_rad;",
         r"unknown type 'typedef'|not understood"),
        ("    double pitch_command_rad;", "    double pitch_command_rad;  //@units(rad)",
         r"unknown generator directive"),
        ("    TurbineStatus statuses[12];", "    TurbineStatus statuses[STATUS_RECORD_TURBINES];",
         r"write the number"),
        ("//@size(STATUS_RECORD_TURBINES)", "//@size(PLANT_RECORD_TURBINES)",
         r"PLANT_RECORD_TURBINES is 6, the array has 12"),
    ]
    for old, new, message in bad_cases:
        if old not in original:
            sys.exit(f"the refusal case needs '{old}' in farm.idl")
        text = original.replace(old, new, 1)
        line = original[:original.index(old)].count("\n") + 1
        bad = os.path.join(work, "bad.idl")
        with open(bad, "w", encoding="utf-8") as f:
            f.write(text)
        p = generate(gen, os.path.join(work, "bad"), bad)
        where = re.search(r"bad\.idl:(\d+): error: (.*)", p.stdout)
        if p.returncode == 0 or not where or not re.search(message, where.group(2)):
            sys.exit(f"generate.py did not refuse '{new.strip()}' as expected "
                     f"(rc {p.returncode}):\n{p.stdout}")
        if abs(int(where.group(1)) - line) > 1:
            sys.exit(f"'{new.strip()}' is on line {line}, the error names line "
                     f"{where.group(1)}")
        print(f"refused as expected: {new.strip()} -> {where.group(0)}")
    print("OK: the added fields reached the plain structs, the field list and both vendors")
    return 0


if __name__ == "__main__":
    sys.exit(main())
