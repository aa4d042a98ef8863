"""The speed figures of the bench in one run: the flight loop against raw JSBSim stepping, the
speed optimiser against cvxpy, the search on nominal and on the paper-size mission.

    python -m bench.benchmarks.speed [--json] [--quick] [--batch]

- `raw_step_x_realtime`: bare `fdm.run()` of our model at 120 Hz, autopilot engaged
  (`bench.benchmarks.stepping`), simulated s per wall s.
- `loop_x_realtime`: the flight loop of `bench run scenarios/smoke.toml` as it ships (guidance,
  the on-board system, the world's accounting and the log at its rates: /state 10 Hz,
  /setpoints at each guidance output, /track 1 Hz), simulated s per wall s of the loop.
- `loop_over_raw`: their ratio. The loop and the raw stepping are measured alternately, three
  times each, and the best of each is kept: the machines are shared, and the best is the run
  the least disturbed.
- `fw_10leg_us`, `cvxpy_10leg_us`: one 10-leg speed optimisation with the JSBSim table, ours
  (compiled, warmed) and cvxpy's (`bench.benchmarks.speed_optimiser`, which says what problem
  is timed); `fw_10leg_python_us`, ours on its Python reference path; `fw_kernel_compile_s`
  and `fw_kernel_cached_load_s`, the compiled solver's one-off compilation and its load from
  the cache in a fresh process.
- `nominal_fh3e2r4_first_ms`, `nominal_fh3e2r4_end_ms`, `paper_size_fh3e2r4_end_s` (and the
  mission of our own with FH2E1R4): `bench.benchmarks.search_speed`, each search on a fresh
  mission (cold); nominal's `_median` figures, and its `_warm` ones: a second search of one
  mission from the same state, which reuses the tables kept on the mission.
- with `--batch`: `batch_jobs2_over_jobs1`, the speed-up of `bench batch --jobs 2` over
  `--jobs 1` on the same set of scenarios.

A benchmark, not a test: it reports figures and asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from bench.benchmarks import stepping

SMOKE = Path("scenarios/smoke.toml")
# four runs of nearly one length (8,280-8,550 s flown), so that two workers can share them
# evenly: the speed-up then measures the runs' independence, not the batch's balance
BATCH_SCENARIOS = ("scenarios/nominal.toml", "scenarios/replan_objective.toml",
                   "scenarios/replan_threat.toml", "scenarios/replan_threat_close.toml")


def loop_x_realtime(scenario: Path = SMOKE) -> float:
    """The flight loop's simulated s per wall s in one `bench run` of `scenario` (its log
    written to a temporary folder)."""
    from bench.run import run_scenario
    from bench.scenario import load_scenario

    with tempfile.TemporaryDirectory() as out:
        return run_scenario(load_scenario(scenario), out_dir=Path(out)).realtime_factor


def loop_figures(rounds: int = 3, raw_seconds: float = 300.0) -> dict[str, float]:
    """Raw stepping and the flight loop, alternately `rounds` times; the best of each."""
    raw, loop = [], []
    for _ in range(rounds):
        raw.append(stepping.measure(raw_seconds)["bare_run_x_realtime"])
        loop.append(loop_x_realtime())
    return {"raw_step_x_realtime": max(raw), "loop_x_realtime": max(loop),
            "loop_over_raw": max(loop) / max(raw),
            "raw_step_x_realtime_all": raw, "loop_x_realtime_all": loop}


def batch_speedup(scenarios: tuple[str, ...] = BATCH_SCENARIOS) -> dict[str, float]:
    """Wall time of `bench batch --jobs 1` and `--jobs 2` on `scenarios`, and their ratio."""
    walls = {}
    for jobs in (1, 2):
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "bench", "batch", *scenarios, "--jobs",
                            str(jobs), "--out", out], check=False, capture_output=True)
            walls[jobs] = time.perf_counter() - t0
    return {"batch_jobs1_s": walls[1], "batch_jobs2_s": walls[2],
            "batch_jobs2_over_jobs1": walls[1] / walls[2]}


def measure(*, quick: bool = False, batch: bool = False) -> dict[str, Any]:
    """Every figure of the module docstring, in one run."""
    from bench.benchmarks import search_speed, speed_optimiser

    load_before = os.getloadavg()[0]
    result: dict[str, Any] = {}
    result.update(loop_figures(rounds=1 if quick else 3, raw_seconds=60.0 if quick else 300.0))
    result.update(speed_optimiser.measure())
    result.update(search_speed.measure())
    if batch:
        result.update(batch_speedup())
    result["machine"] = (f"{platform.machine()} {platform.python_version()}, "
                         f"{os.cpu_count()} CPUs")
    result["load_before"], result["load_after"] = load_before, os.getloadavg()[0]
    return result


def main() -> None:
    """Command-line entry: print the figures (one JSON object with --json)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")
    parser.add_argument("--quick", action="store_true", help="one round, shorter stepping")
    parser.add_argument("--batch", action="store_true",
                        help="also time bench batch --jobs 1 against --jobs 2 (minutes)")
    args = parser.parse_args()
    res = measure(quick=args.quick, batch=args.batch)
    if args.json:
        print(json.dumps(res, sort_keys=True))
        return
    for key, value in res.items():
        text = f"{value:,.6g}" if isinstance(value, float) and math.isfinite(value) else value
        print(f"{key:<36} {text}")


if __name__ == "__main__":
    main()
