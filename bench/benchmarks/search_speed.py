"""The search's speed with the JSBSim performance table (issue #13, 'Must show'): nominal with
FH3E2R4 (first admissible plan and end), the 25-node mission of the paper's size with FH3E2R4
(end, optimality proven), and a mission of our own (scenarios/studies/big_mission.toml: 22
waypoints, three objective areas with windows, two TWs, three zones) with FH2E1R4.

    python -m bench.benchmarks.search_speed [--repeat 3]      (one JSON object on stdout)

A benchmark, not a test: it reports figures (the fastest of `repeat` runs of each search, the
machine being shared and noisy; for nominal also the median), with the nodes developed and the
Frank-Wolfe calls, which do not depend on the machine. Each search runs without a budget, to
its end, on a fresh mission (cold: its arc table and heuristic tables built on the search's
clock). Nominal's `_warm` figures are searches of a mission already searched from the same
state with the same model: the heuristic tables, the route problems solved and the per-arc
cache are kept on the mission (`planner.heuristics.search_tables`), as for a second search of
one mission; the plan is the same.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
NOMINAL = ROOT / "scenarios" / "nominal.toml"
PAPER_SIZE = ROOT / "tests" / "planner" / "data" / "paper_size.toml"
BIG_MISSION = ROOT / "scenarios" / "studies" / "big_mission.toml"


def _plan(path: Path, algorithm: str, repeat: int, *, warm: bool = False) -> dict:
    """The fastest of `repeat` searches of the scenario to their end (no budget), the medians
    of their first-plan and end times; with `warm`, the fastest of `repeat` more searches of
    the last mission from the same state (s)."""
    from aircraft.performance import PerformanceTable
    from bench.scenario.loader import load_scenario
    from bench.scenario.mission import build_mission, initial_state, planning_performance
    from planner.plan import Status
    from planner.search import search

    sc = load_scenario(path)
    perf = planning_performance(sc, PerformanceTable(payload_kg=sc.payload_kg))
    best = None
    firsts, ends = [], []
    for _ in range(max(1, repeat)):
        mission = build_mission(sc, perf)  # fresh: its arc table is built on the search's clock
        res = search(mission, initial_state(sc), perf, algorithm)
        firsts.append(res.stats.first_time_s)
        ends.append(res.stats.end_time_s)
        if best is None or res.stats.end_time_s < best.stats.end_time_s:
            best = res
    s = best.stats
    out = {"first_s": s.first_time_s, "end_s": s.end_time_s, "nodes": s.nodes_developed,
           "fw_calls": s.fw_calls, "g": best.plan.g if best.plan is not None else None,
           "optimal": best.status is Status.OPTIMAL and s.completed,
           "first_median_s": statistics.median(firsts), "end_median_s": statistics.median(ends)}
    if warm:  # the last mission again, from the same state: its kept tables
        runs = [search(mission, initial_state(sc), perf, algorithm) for _ in range(max(1, repeat))]
        w = min(runs, key=lambda r: r.stats.end_time_s)
        same = all(r.plan is not None and best.plan is not None and r.plan.g == best.plan.g
                   and r.stats.nodes_developed == s.nodes_developed for r in runs)
        out.update(first_warm_s=w.stats.first_time_s, end_warm_s=w.stats.end_time_s,
                   warm_same_plan=same)
    return out


def measure(repeat: int = 3) -> dict:
    """The search figures of issue #13 (times s or ms as named, node and Frank-Wolfe counts)."""
    nominal = _plan(NOMINAL, "FH3E2R4", repeat, warm=True)
    paper = _plan(PAPER_SIZE, "FH3E2R4", repeat)
    big = _plan(BIG_MISSION, "FH2E1R4", repeat)
    return {
        "nominal_fh3e2r4_first_ms": 1e3 * nominal["first_s"],
        "nominal_fh3e2r4_end_ms": 1e3 * nominal["end_s"],
        "nominal_fh3e2r4_first_ms_median": 1e3 * nominal["first_median_s"],
        "nominal_fh3e2r4_end_ms_median": 1e3 * nominal["end_median_s"],
        "nominal_fh3e2r4_first_warm_ms": 1e3 * nominal["first_warm_s"],
        "nominal_fh3e2r4_end_warm_ms": 1e3 * nominal["end_warm_s"],
        "nominal_fh3e2r4_warm_same_plan": nominal["warm_same_plan"],
        "nominal_fh3e2r4_nodes": nominal["nodes"],
        "nominal_fh3e2r4_fw_calls": nominal["fw_calls"],
        "nominal_fh3e2r4_g": nominal["g"],
        "paper_size_fh3e2r4_end_s": paper["end_s"],
        "paper_size_optimal": paper["optimal"],
        "paper_size_fh3e2r4_nodes": paper["nodes"],
        "paper_size_fh3e2r4_fw_calls": paper["fw_calls"],
        "paper_size_fh3e2r4_g": paper["g"],
        "big_mission_fh2e1r4_end_s": big["end_s"],
        "big_mission_optimal": big["optimal"],
        "big_mission_fh2e1r4_nodes": big["nodes"],
        "big_mission_fh2e1r4_fw_calls": big["fw_calls"],
        "big_mission_fh2e1r4_g": big["g"],
    }


def main(argv: list[str] | None = None) -> int:
    """Print the figures as one JSON object (--json accepted, the only format)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs of each search (fastest)")
    parser.add_argument("--json", action="store_true", help="one JSON object (the default)")
    args = parser.parse_args(argv)
    out = measure(args.repeat)
    print(json.dumps({**out, "machine": platform.machine()}, sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
