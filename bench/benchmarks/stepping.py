"""Raw stepping rate of the MALE model at 120 Hz with the autopilot engaged, and the cost of
the wrapper's reads and writes against bare `fdm.run()`, measured in the same run.

    python -m bench.benchmarks.stepping [--seconds 600] [--json]

A benchmark, not a test: it reports figures, it asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import time

from aircraft.flight import start_trimmed
from aircraft.sim import Aircraft


def _fresh() -> Aircraft:
    ac = Aircraft("male", dt_s=1 / 120)
    start_trimmed(ac, lat_rad=0.75, lon_rad=0.05, alt_m=3000.0, tas_mps=42.0, heading_rad=1.0,
                  fuel_kg=300.0, payload_kg=204.0)
    ac.step(120)  # past the engagement transient
    return ac


def measure(sim_seconds: float = 600.0) -> dict[str, float]:
    """Steps per second of three loops over `sim_seconds` of simulated flight each."""
    n = round(sim_seconds * 120)
    results: dict[str, float] = {"dt_s": 1 / 120, "steps": n}

    ac = _fresh()
    run = ac._fdm.run
    t0 = time.perf_counter()
    for _ in range(n):
        run()
    bare = time.perf_counter() - t0

    ac = _fresh()
    t0 = time.perf_counter()
    ac.step(n)
    wrapped = time.perf_counter() - t0

    # What a guidance loop costs at the wrapper: a full SI state read and a set-point write
    # every step (far more than guidance needs: it updates at a few Hz).
    ac = _fresh()
    heading = ac.node("ap/heading-setpoint-rad")
    t0 = time.perf_counter()
    for _ in range(n):
        ac.step()
        s = ac.state()
        heading.set_double_value(s.heading_rad)
    per_step_io = time.perf_counter() - t0

    for name, wall in (("bare_run", bare), ("wrapper_step", wrapped),
                       ("wrapper_state_and_setpoint_every_step", per_step_io)):
        results[f"{name}_steps_per_s"] = n / wall
        results[f"{name}_x_realtime"] = sim_seconds / wall
    results["wrapper_step_overhead_us"] = (wrapped - bare) / n * 1e6
    results["state_and_setpoint_cost_us"] = (per_step_io - wrapped) / n * 1e6
    results["bare_us_per_step"] = bare / n * 1e6
    return results


def main() -> None:
    """Command-line entry: print the measured figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=600.0, help="simulated s per loop")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    res = measure(args.seconds)
    res["machine"] = f"{platform.machine()} {platform.python_version()}"
    if args.json:
        print(json.dumps(res, sort_keys=True))
        return
    for key, value in res.items():
        text = f"{value:,.6g}" if isinstance(value, float) and math.isfinite(value) else value
        print(f"{key:<48} {text}")


if __name__ == "__main__":
    main()
