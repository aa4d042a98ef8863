"""`bench plan SCENARIO.toml | --optw FILE [--algorithm NAME] [--budget-nodes N | --budget-s S]
[--json]`: plan only (a scenario on the JSBSim performance table, or an OPTW benchmark instance)
and print the search statistics."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bench.commands.options import (
    algorithm_name,
    budget_nodes,
    budget_seconds,
    dumps_json,
    load_scenario_input,
    seed,
)
from bench.errors import one_line
from bench.exit_codes import ExitCode

NAME = "plan"
HELP = "plan a scenario (or an OPTW instance) only and print the search statistics"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the sub-command."""
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("scenario", type=Path, nargs="?", default=None, help="scenario TOML file")
    what.add_argument("--optw", type=Path, default=None, metavar="FILE",
                      help="an OPTW instance (standard text format) instead of a scenario")
    parser.add_argument("--algorithm", type=algorithm_name, default=None,
                        help="variant, e.g. FH2E1R4 (default: the scenario's; not used with "
                        "--optw)")
    budget = parser.add_mutually_exclusive_group()
    budget.add_argument("--budget-nodes", type=budget_nodes, default=None,
                        help="developed-node budget (deterministic; default: the scenario's)")
    budget.add_argument("--budget-s", type=budget_seconds, default=None,
                        help="wall-time budget, s")
    parser.add_argument("--decimals", "--optw-decimals", dest="decimals", type=int, default=None,
                        choices=range(7), metavar="N", help="OPTW travel times truncated to N "
                        "decimals (default: the instance family's, 2 for pr*, else 1)")
    parser.add_argument("--seed", type=seed, default=None,
                        help="seed (>= 0): of the scenario's ranges' draw (default: the "
                        "scenario's `seed`, else 0), or of the OPTW local search (default 0)")
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")
    parser.add_argument("--plan-out", type=Path, default=None, metavar="FILE",
                        help="write the plan as a plan file (README 'Plan files'), for "
                        "`bench fly`")


def run(args: argparse.Namespace) -> int:
    """Plan and print; exit 1 when no admissible plan exists."""
    if args.optw is not None:
        return _run_optw(args)
    from aircraft.performance import PerformanceTable
    from bench.commands import tables
    from bench.departure import planning_start
    from bench.run import scenario_seed
    from bench.scenario.draw import realise
    from bench.scenario.mission import planning_performance
    from planner.report import result_to_dict, table1_text
    from planner.search import search
    from planner.strategy import parse_strategy

    sc = load_scenario_input(args.scenario)
    draw_seed = scenario_seed(sc, args.seed)
    sc = realise(sc, draw_seed)  # a ranged scenario: this seed's draw
    name = args.algorithm or sc.algorithm
    try:
        parse_strategy(name)
    except ValueError as exc:
        print(f"bench plan: error: --algorithm {name!r}: {exc}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    budget = ({"budget_s": args.budget_s} if args.budget_s is not None
              else {"budget_nodes": sc.budget_nodes if args.budget_nodes is None
                    else args.budget_nodes})
    table = PerformanceTable(payload_kg=sc.payload_kg)
    perf = planning_performance(sc, table)
    mission, state, departure = planning_start(sc, perf, table)  # whole flight: after take-off
    result = search(mission, state, perf, name, **budget)
    if args.plan_out is not None and result.plan is not None:
        from bench.planfile import write_plan_file
        write_plan_file(args.plan_out, sc, mission, perf, state, result.plan,
                        planner={"name": name, "status": result.status.value})
    out = result_to_dict(result)
    out.update(tables.plan_dict(mission, perf, state, result.plan))
    out.update(seed=draw_seed, drawn=dict(sc.drawn))
    if departure is not None:  # the take-off before the plan's first leg (table: calibrated)
        c = departure.cost
        out["takeoff"] = {"runway": departure.runway_id, "time_s": c.time_s,
                          "fuel_kg": c.fuel_kg, "ground_roll_m": c.ground_roll_m,
                          "climb_out_along_m": c.along_m,
                          "climb_out_agl_m": departure.climb_out_agl_m,
                          "vr_mps": departure.vr_mps, "vy_mps": departure.vy_mps}
    if args.json:
        print(dumps_json(out))
    else:
        print(f"{sc.name}: {out['status']} {' '.join(out['path'])}  g = {out['g']}")
        print(table1_text([out]))
        if departure is not None:
            t = out["takeoff"]
            print(f"take-off from {t['runway']}: {t['time_s']:.1f} s, {t['fuel_kg']:.2f} kg, "
                  f"ground roll {t['ground_roll_m']:.0f} m, climb-out at "
                  f"{t['climb_out_agl_m']:.0f} m above the runway {t['climb_out_along_m']:.0f} m "
                  f"from the start of the roll (the plan's first node, DEP); the totals below "
                  f"are from there")
        if result.plan is not None:
            print(tables.plan_text(out["legs"], out["totals"]))
    return ExitCode.OK if result.plan is not None else ExitCode.CHECK_FAILED



def _run_optw(args: argparse.Namespace) -> int:
    """Solve an OPTW instance and print; exit 2 for a file that cannot be read."""
    from planner.optw import OptwFormatError, read_optw
    from planner.optw_solver import solve_optw
    from planner.report import optw_to_dict, table1_text

    if args.algorithm is not None:
        print("bench plan: error: --algorithm does not apply to --optw (F construction, local "
              "search, then the tree search)", file=sys.stderr)
        return ExitCode.BAD_INPUT
    if args.plan_out is not None:  # a plan file flies a scenario's mission: none here
        print("bench plan: error: --plan-out does not apply to --optw (an OPTW instance has "
              "no aircraft or waypoints to fly: its route is in the output)", file=sys.stderr)
        return ExitCode.BAD_INPUT
    try:
        inst = read_optw(args.optw)
    except OptwFormatError as exc:  # names the file, line, column and field itself
        print(f"bench plan: error: --optw {one_line(str(exc))}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    except (OSError, ValueError, IndexError, RecursionError) as exc:
        print(f"bench plan: error: --optw {args.optw}: {one_line(str(exc))}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    budget_s = args.budget_s if args.budget_s is not None else (
        None if args.budget_nodes is not None else 1.0)
    res = solve_optw(inst, budget_s=budget_s, budget_nodes=args.budget_nodes,
                     decimals=args.decimals, seed=args.seed or 0)
    out = optw_to_dict(inst, res, decimals=res.decimals)
    if args.json:
        print(dumps_json(out))
    else:
        print(f"{inst.name}: {out['status']} profit {out['profit']:g} route "
              f"{' '.join(out['path'])}")
        print(table1_text([out]))
    return ExitCode.OK
