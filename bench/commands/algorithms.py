"""`bench algorithms SCENARIO.toml [--budget-nodes N | --budget-s S] [--variants A,B,…]
[--performance table|analytic] [--json]`: the paper's Table 1 on one mission, every variant."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from bench.exit_codes import ExitCode

NAME = "algorithms"
HELP = "compare the paper's search variants on one scenario (a Table 1 of the paper)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the sub-command."""
    parser.add_argument("scenario", type=Path, help="scenario TOML file")
    budget = parser.add_mutually_exclusive_group()
    budget.add_argument("--budget-nodes", type=int, default=None,
                        help="developed-node budget per variant (default: the scenario's)")
    budget.add_argument("--budget-s", type=float, default=None,
                        help="wall-time budget per variant, s")
    parser.add_argument("--variants", default=None,
                        help="comma-separated variant names (default: the paper's ten)")
    parser.add_argument("--performance", choices=("table", "analytic"), default="table",
                        help="fuel model: the JSBSim performance table (default) or the "
                        "planner's analytic MALE model")
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")


def run(args: argparse.Namespace) -> int:
    """Run every variant and print the table; exit 1 when a variant found no plan."""
    from bench.scenario import load_scenario
    from bench.scenario.mission import build_mission, initial_state
    from planner.report import compare_variants, table1_text
    from planner.strategy import PAPER_VARIANTS, parse_strategy

    names = PAPER_VARIANTS if args.variants is None else tuple(
        v.strip() for v in args.variants.split(",") if v.strip())
    for name in names:
        try:
            parse_strategy(name)
        except ValueError as exc:
            print(f"bench algorithms: error: --variants {name!r}: {exc}", file=sys.stderr)
            return ExitCode.BAD_INPUT
    for flag, value in (("--budget-s", args.budget_s), ("--budget-nodes", args.budget_nodes)):
        if value is not None and not value > 0:
            print(f"bench algorithms: error: {flag} must be > 0, got {value}", file=sys.stderr)
            return ExitCode.BAD_INPUT
    sc = load_scenario(args.scenario)
    if args.performance == "table":
        from aircraft.performance import PerformanceTable
        perf = PerformanceTable()
    else:
        from planner.analytic_performance import AnalyticPerformance
        perf = AnalyticPerformance()
    budget = ({"budget_s": args.budget_s} if args.budget_s is not None
              else {"budget_nodes": args.budget_nodes or sc.budget_nodes})
    rows = compare_variants(build_mission(sc), initial_state(sc), perf, names, **budget)
    if args.json:
        print(json.dumps({"scenario": sc.name, "performance": args.performance,
                          "budget": budget, "rows": rows}, sort_keys=True))
    else:
        print(f"{sc.name}: {len(rows)} variants, budget {budget}, {args.performance} fuel model")
        print(table1_text(rows))
        for r in rows:
            print(f"  {r['algorithm']:9s} {r['status']:17s} {' '.join(r['path'])}")
    return ExitCode.OK if all(r["path"] for r in rows) else ExitCode.CHECK_FAILED
