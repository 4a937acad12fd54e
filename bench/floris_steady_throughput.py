#!/usr/bin/python3
"""Times FLORIS's steady solve of a FLORIS input over a sweep of wind directions, for the side-by-
side benchmark in bench_wake.cpp (BM_FlorisSteady*). FLORIS is not part of this project: the
script imports it from the Python path (a pip-installed FLORIS, or a FLORIS source tree on
PYTHONPATH) and exits 3 when it cannot.

Usage: bench/floris_steady_throughput.py FILE DIRECTIONS REPEATS
Prints one line: the best wall time of `run()` in seconds over REPEATS, for DIRECTIONS directions
spread evenly over 360 deg at the file's wind speed and TI."""
import sys
import time

try:
    from floris import FlorisModel
except Exception as e:  # noqa: BLE001 (any failure to import means: no FLORIS here)
    print(f"FLORIS not importable: {e}", file=sys.stderr)
    sys.exit(3)
import numpy as np


def main():
    path, count, repeats = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    model = FlorisModel(path)
    u = float(model.core.flow_field.wind_speeds[0])
    ti = float(model.core.flow_field.turbulence_intensities[0])
    directions = np.arange(count) * (360.0 / count)
    model.set(wind_directions=directions, wind_speeds=np.full(count, u),
              turbulence_intensities=np.full(count, ti))
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        model.run()
        model.get_turbine_powers()
        best = min(best, time.perf_counter() - t0)
    print(f"{best:.6f}")


if __name__ == "__main__":
    main()
