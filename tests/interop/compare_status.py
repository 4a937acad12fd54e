#!/usr/bin/python3
"""compare_status.py: compare what farm_status_client received with a run's results folder.

    /usr/bin/python3 compare_status.py CLIENT.csv RESULTS_DIR [--rel 1e-9] [--abs 1e-12]

CLIENT.csv is farm_status_client's output (turbine_id, step and the TurbineStatus fields in SI
units, %.17g). RESULTS_DIR is the folder of the same run: turbine_NN.csv (Time_s, GenPwr_kW,
PwrRef_kW, PwrDem_kW, PwrAvail_kW, u_kW, ThrustEst_kN, WindEst_m_s, Mode, Greedy, Region and,
optionally, ThrustLim_kN; one row every `output_every` steps, 10 significant digits) and
manifest.json or summary.json with "control_step_s" (and, in manifest.json, "steps").

Checks:
  * the client has each (turbine, step) at most once, and only for turbines of the folder;
  * the client has every step of every turbine: from the first recorded step to the manifest's
    "steps" (else to the last recorded step), all consecutive;
  * at every recorded row (step = Time_s / control_step_s, which must be a whole number), each
    channel equals the client's value, converted W -> kW and N -> kN:
    |a - b| <= rel * max(|a|, |b|) + abs (defaults 1e-9 and 1e-12, in the CSV's unit), the
    results having only 10 significant digits; infinities must match exactly (ThrustLim_kN
    "inf" is "no limit"), NaN never matches.
Exit status: 0 everything matches; 1 a mismatch (the first one is named on stderr: turbine, step,
channel, both values, then a count of all); 2 unreadable input. Standard library only.
"""

import argparse
import csv
import json
import math
import os
import re
import sys

CLIENT_COLUMNS = [
    "turbine_id", "step", "power_reference_w", "demanded_power_w", "u_w", "power_w",
    "thrust_estimate_n", "wind_estimate_m_s", "thrust_limit_n", "mode", "greedy",
    "available_power_w", "region",
]

# results channel -> (client column, factor from the client's unit to the channel's), required?
CHANNELS = [
    ("GenPwr_kW", "power_w", 1e-3, True),
    ("PwrRef_kW", "power_reference_w", 1e-3, True),
    ("PwrDem_kW", "demanded_power_w", 1e-3, True),
    ("PwrAvail_kW", "available_power_w", 1e-3, True),
    ("u_kW", "u_w", 1e-3, True),
    ("ThrustEst_kN", "thrust_estimate_n", 1e-3, True),
    ("WindEst_m_s", "wind_estimate_m_s", 1.0, True),
    ("Mode", "mode", 1.0, True),
    ("Greedy", "greedy", 1.0, True),
    ("Region", "region", 1.0, True),
    ("ThrustLim_kN", "thrust_limit_n", 1e-3, False),
]


class InputError(Exception):
    pass


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}") from e
    if not rows:
        raise InputError(f"{path}: empty file (no header)")
    return rows[0], rows[1:]


def to_float(text, where):
    try:
        return float(text)
    except ValueError as e:
        raise InputError(f"{where}: '{text}' is not a number") from e


def read_client(path):
    """{(turbine, step): {column: float}}, and the duplicates found."""
    header, rows = read_csv(path)
    if header != CLIENT_COLUMNS:
        raise InputError(f"{path}: unexpected header {','.join(header)}")
    samples, duplicates = {}, []
    for n, row in enumerate(rows, start=2):
        if len(row) != len(header):
            raise InputError(f"{path}:{n}: {len(row)} fields, expected {len(header)}")
        try:
            key = (int(row[0]), int(row[1]))
        except ValueError as e:
            raise InputError(f"{path}:{n}: turbine_id and step must be integers") from e
        values = {c: to_float(v, f"{path}:{n} {c}") for c, v in zip(header[2:], row[2:])}
        if key in samples:
            duplicates.append(key)
        else:
            samples[key] = values
    return samples, duplicates


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as e:
        raise InputError(f"cannot read {path}: {e}") from e


def run_parameters(results):
    """(control_step_s, last step or None) from manifest.json, else summary.json."""
    manifest = read_json(os.path.join(results, "manifest.json")) or {}
    summary = read_json(os.path.join(results, "summary.json")) or {}
    dt = manifest.get("control_step_s", summary.get("control_step_s"))
    if not isinstance(dt, (int, float)) or not dt > 0:
        raise InputError(f"{results}: no positive control_step_s in manifest.json or summary.json")
    steps = manifest.get("steps")
    return float(dt), (int(steps) if isinstance(steps, int) else None)


def turbine_files(results):
    found = {}
    try:
        names = os.listdir(results)
    except OSError as e:
        raise InputError(f"cannot list {results}: {e.strerror}") from e
    for name in names:
        m = re.fullmatch(r"turbine_(\d+)\.csv", name)
        if m:
            found[int(m.group(1))] = os.path.join(results, name)
    if not found:
        raise InputError(f"{results}: no turbine_NN.csv")
    return dict(sorted(found.items()))


def same(a, b, rel, abs_tol):
    if math.isnan(a) or math.isnan(b):
        return False
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= rel * max(abs(a), abs(b)) + abs_tol


def compare(client_csv, results, rel, abs_tol):
    """The list of problems, first mismatch first."""
    samples, duplicates = read_client(client_csv)
    dt, last_step = run_parameters(results)
    files = turbine_files(results)
    problems = [f"client: turbine {t}, step {s}: received more than once" for t, s in duplicates]
    for t in sorted({t for t, _ in samples} - set(files)):
        problems.append(f"client: turbine {t} has no turbine_{t:02d}.csv in {results}")

    steps_of = {}
    for t, s in samples:
        steps_of.setdefault(t, set()).add(s)

    for turbine, path in files.items():
        header, rows = read_csv(path)
        index = {name: i for i, name in enumerate(header)}
        for channel, _, _, required in CHANNELS:
            if required and channel not in index:
                raise InputError(f"{path}: no column {channel}")
        if "Time_s" not in index:
            raise InputError(f"{path}: no column Time_s")
        channels = [c for c in CHANNELS if c[0] in index]
        recorded = []
        for n, row in enumerate(rows, start=2):
            if len(row) != len(header):
                raise InputError(f"{path}:{n}: {len(row)} fields, expected {len(header)}")
            time_s = to_float(row[index["Time_s"]], f"{path}:{n} Time_s")
            step = round(time_s / dt)
            if abs(time_s / dt - step) > 1e-6:
                raise InputError(f"{path}:{n}: Time_s {time_s} is not a whole control step")
            recorded.append(step)
            sample = samples.get((turbine, step))
            if sample is None:
                problems.append(f"turbine {turbine}, step {step} (t = {row[index['Time_s']]} s): "
                                f"recorded in {os.path.basename(path)}, not received by the client")
                continue
            for channel, column, factor, _ in channels:
                expected = to_float(row[index[channel]], f"{path}:{n} {channel}")
                got = sample[column] * factor
                if not same(got, expected, rel, abs_tol):
                    problems.append(f"turbine {turbine}, step {step}, {channel}: client "
                                    f"{column} = {sample[column]!r} -> {got!r}, "
                                    f"{os.path.basename(path)} has {row[index[channel]]}")
        if not recorded:
            problems.append(f"{path}: no rows")
            continue
        last = last_step if last_step is not None else recorded[-1]
        have = steps_of.get(turbine, set())
        missing = [s for s in range(recorded[0], last + 1) if s not in have]
        if missing:
            problems.append(f"turbine {turbine}: the client lacks {len(missing)} of steps "
                            f"{recorded[0]}..{last}, first {missing[0]}")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("client_csv")
    parser.add_argument("results_dir")
    parser.add_argument("--rel", type=float, default=1e-9, help="relative tolerance")
    parser.add_argument("--abs", type=float, default=1e-12, dest="abs_tol",
                        help="absolute tolerance, in the results' units")
    args = parser.parse_args()
    try:
        problems = compare(args.client_csv, args.results_dir, args.rel, args.abs_tol)
    except InputError as e:
        print(f"compare_status: {e}", file=sys.stderr)
        return 2
    if problems:
        print(f"compare_status: MISMATCH: {problems[0]}", file=sys.stderr)
        for p in problems[1:20]:
            print(f"compare_status:   {p}", file=sys.stderr)
        print(f"compare_status: {len(problems)} problems", file=sys.stderr)
        return 1
    print(f"compare_status: OK: {args.client_csv} matches {args.results_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
