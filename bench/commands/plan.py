"""`bench plan SCENARIO.toml [--algorithm NAME] [--budget-nodes N | --budget-s S] [--json]`:
plan only, on the JSBSim performance table, and print the search statistics."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from bench.exit_codes import ExitCode

NAME = "plan"
HELP = "plan a scenario only and print the search statistics (Table 1 figures)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the sub-command."""
    parser.add_argument("scenario", type=Path, help="scenario TOML file")
    parser.add_argument("--algorithm", default=None, help="variant, e.g. FH2E1R4 (default: the "
                        "scenario's)")
    budget = parser.add_mutually_exclusive_group()
    budget.add_argument("--budget-nodes", type=int, default=None,
                        help="developed-node budget (deterministic; default: the scenario's)")
    budget.add_argument("--budget-s", type=float, default=None, help="wall-time budget, s")
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")


def run(args: argparse.Namespace) -> int:
    """Plan and print; exit 1 when no admissible plan exists."""
    from aircraft.performance import PerformanceTable
    from bench.mission_build import build_mission, initial_state
    from bench.scenario import load_scenario
    from planner.report import result_to_dict, table1_text
    from planner.search import search
    from planner.strategy import parse_strategy

    sc = load_scenario(args.scenario)
    name = args.algorithm or sc.algorithm
    try:
        parse_strategy(name)
    except ValueError as exc:
        print(f"bench plan: error: --algorithm {name!r}: {exc}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    budget = ({"budget_s": args.budget_s} if args.budget_s is not None
              else {"budget_nodes": args.budget_nodes or sc.budget_nodes})
    result = search(build_mission(sc), initial_state(sc), PerformanceTable(), name, **budget)
    out = result_to_dict(result)
    if args.json:
        print(json.dumps(out, sort_keys=True))
    else:
        print(f"{sc.name}: {out['status']} {' '.join(out['path'])}  g = {out['g']}")
        print(table1_text([out]))
    return ExitCode.OK if result.plan is not None else ExitCode.CHECK_FAILED
