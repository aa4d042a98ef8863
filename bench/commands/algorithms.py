"""`bench algorithms SCENARIO.toml [--budget-nodes N | --budget-s S] [--variants A,B,…]
[--performance table|analytic] [--json]`: the paper's Table 1 on one mission, every variant."""

from __future__ import annotations

import argparse
from pathlib import Path

from bench.commands.options import (
    budget_nodes,
    budget_seconds,
    dumps_json,
    load_scenario_input,
    seed,
    variant_list,
)
from bench.exit_codes import ExitCode

NAME = "algorithms"
HELP = "compare the paper's search variants on one scenario (a Table 1 of the paper)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the sub-command."""
    parser.add_argument("scenario", type=Path, help="scenario TOML file")
    budget = parser.add_mutually_exclusive_group()
    budget.add_argument("--budget-nodes", type=budget_nodes, default=None,
                        help="developed-node budget per variant (default: the scenario's)")
    budget.add_argument("--budget-s", type=budget_seconds, default=None,
                        help="wall-time budget per variant, s")
    parser.add_argument("--variants", type=variant_list, default=None,
                        help="comma-separated variant names (default: the paper's ten)")
    parser.add_argument("--performance", choices=("table", "analytic"), default="table",
                        help="fuel model: the JSBSim performance table (default) or the "
                        "planner's analytic MALE model")
    parser.add_argument("--seed", type=seed, default=None,
                        help="seed of the scenario's ranges' draw (>= 0; default: the "
                        "scenario's `seed`, else 0)")
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")


def run(args: argparse.Namespace) -> int:
    """Run every variant and print the table; exit 1 when a variant found no plan."""
    from aircraft.performance import PerformanceTable
    from bench.departure import planning_start
    from bench.run import scenario_seed
    from bench.scenario.draw import realise
    from bench.scenario.mission import planning_performance
    from planner.report import compare_variants, table1_text
    from planner.strategy import PAPER_VARIANTS

    names = PAPER_VARIANTS if args.variants is None else args.variants  # checked by argparse
    sc = load_scenario_input(args.scenario)
    sc = realise(sc, scenario_seed(sc, args.seed))  # a ranged scenario: this seed's draw
    table = PerformanceTable(payload_kg=sc.payload_kg)
    if args.performance == "table":
        perf = planning_performance(sc, table)
    else:
        from planner.analytic_performance import AnalyticPerformance
        perf = AnalyticPerformance()
    budget = ({"budget_s": args.budget_s} if args.budget_s is not None
              else {"budget_nodes": sc.budget_nodes if args.budget_nodes is None
                    else args.budget_nodes})
    mission, state, _ = planning_start(sc, perf, table)  # a whole flight: after its take-off
    rows = compare_variants(mission, state, perf, names, **budget)
    if args.json:
        print(dumps_json({"scenario": sc.name, "performance": args.performance,
                          "budget": budget, "rows": rows}))
    else:
        print(f"{sc.name}: {len(rows)} variants, budget {budget}, {args.performance} fuel model")
        print(table1_text(rows))
        for r in rows:
            print(f"  {r['algorithm']:9s} {r['status']:17s} {' '.join(r['path'])}")
    return ExitCode.OK if all(r["path"] for r in rows) else ExitCode.CHECK_FAILED
