"""Planner benchmarks (not a test): python tests/planner/bench_planner.py [--quick]."""

from __future__ import annotations

import dataclasses
import sys
import time

import numpy as np
from planner_fixtures import paper_size_mission, random_chain_mission, two_area_mission
from speed_reference import cvxpy_reference

from planner.analytic_performance import AnalyticPerformance
from planner.changes import add_threat
from planner.frank_wolfe import frank_wolfe
from planner.lmo import chain_polytope
from planner.mission import Costs, DangerZone
from planner.path_problem import freeze, path_data
from planner.plan import Leg, PlanState
from planner.replan import state_after
from planner.report import compare_variants, table1_text
from planner.search import search
from planner.speed import optimise_speeds
from planner.strategy import PAPER_VARIANTS

PERF = AnalyticPerformance()
PERF_POLAR = AnalyticPerformance(idle_shaft_power_w=0.0, idle_blend_w=1e-9)  # = cvxpy's model
STATE = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0)


def best_of(fn, repeats=5):
    out = None
    t_best = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        t_best = min(t_best, time.perf_counter() - t)
    return t_best, out


def bench_speed():
    rng = np.random.default_rng(42)
    m = random_chain_mission(rng, n_legs=10, windows=True)
    nodes = tuple(dataclasses.replace(n, pos_m=(n.pos_m[0], n.pos_m[1], 3000.0)) for n in m.nodes)
    m = dataclasses.replace(m, nodes=nodes, costs=Costs(1e6, 100.0, 0.2))
    legs = tuple(Leg(i) for i in range(1, m.n_nodes))
    data = path_data(m, STATE, legs)
    prob, _ = freeze(data, m, STATE, PERF_POLAR, None)
    poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
    t_fw, res = best_of(lambda: frank_wolfe(prob, poly, variant="pairwise", gap_rel_tol=1e-6))
    t_cp, (ref, _, _) = best_of(lambda: cvxpy_reference(prob, PERF_POLAR), repeats=3)
    t_full, sol = best_of(lambda: optimise_speeds(m, STATE, PERF, legs, gap_rel_tol=1e-6))
    parent = optimise_speeds(m, STATE, PERF, legs[:-1], gap_rel_tol=1e-6)
    t_warm, warm = best_of(lambda: optimise_speeds(m, STATE, PERF, legs, gap_rel_tol=1e-6,
                                                   parent=parent))
    print(f"10-leg path: inner FW {t_fw * 1e3:.2f} ms ({res.iterations} it, gap {res.gap:.2e}), "
          f"cvxpy {t_cp * 1e3:.1f} ms, ratio cvxpy/FW {t_cp / t_fw:.1f}; "
          f"rel. diff {(res.value - ref) / abs(ref):+.1e}")
    print(f"  optimise_speeds with refreezes: cold {t_full * 1e3:.2f} ms, "
          f"({sol.iterations} it), warm from parent {t_warm * 1e3:.2f} ms ({warm.iterations} it)")


def bench_search(quick: bool):
    missions = [("two-area (13 nodes)", two_area_mission())]
    if "--paper-size" in sys.argv:
        missions.append(("paper-size (25 nodes)", paper_size_mission()))
    for name, m in missions:
        m = dataclasses.replace(m, costs=Costs(1e6, 100.0, 0.2))
        print(f"\n{name}: Table 1 analogue (budget 60 s per variant)")
        rows = compare_variants(m, STATE, PERF, PAPER_VARIANTS if not quick else ("FH3E2R4",),
                                budget_s=60.0)
        print(table1_text(rows))
        for r in rows:
            print(f"  {r['algorithm']:9s} {r['status']:9s} {' '.join(r['path'])}")


def bench_replan():
    m = dataclasses.replace(two_area_mission(), costs=Costs(1e6, 100.0, 0.2))
    plan = search(m, STATE, PERF, "FH2E1R4").plan
    s = state_after(m, PERF, STATE, plan, 5)
    nxt = m.node(plan.node_ids[6]).pos_m
    m2 = add_threat(m, DangerZone("NEW", (nxt[0], nxt[1], 0.0), 4000.0, 1e-3))
    t, r = best_of(lambda: search(m2, s, PERF, "FH2E1R4", budget_nodes=0))
    t2, r2 = best_of(lambda: search(m2, s, PERF, "FBH2E1R4"), repeats=1)
    print(f"\nclose-threat replan after {plan.node_ids[5]}: F only {t * 1e3:.2f} ms -> "
          f"{' '.join(r.plan.labels)} g={r.plan.g:.1f}; full FBH2E1R4 {t2 * 1e3:.0f} ms -> "
          f"{' '.join(r2.plan.labels)} g={r2.plan.g:.1f}")


def bench_optw():
    from pathlib import Path

    from planner.optw import read_optw
    from planner.optw_solver import exact_optw, solve_optw

    print("\nOPTW (own instances, tests/planner/data): score after 1 s and 10 s; exact DP "
          "when small")
    for f in sorted(Path(__file__).parent.joinpath("data").glob("optw_*.txt")):
        inst = read_optw(f)
        n = len(inst.profit) - 1
        row = [f"{inst.name:10s} N={n:3d}"]
        for b in (1.0, 10.0):
            r = solve_optw(inst, budget_s=b)
            assert inst.route_score(list(r.route)) == (r.profit, True)
            row.append(f"{b:4.0f} s: {r.profit:6.0f} ({'proved' if r.optimal else 'budget'}, "
                       f"best at {r.best_time_s:.2f} s, F {r.first_profit:.0f} in "
                       f"{r.first_time_s * 1e3:.1f} ms)")
        if n <= 14:
            t = time.perf_counter()
            row.append(f"DP {exact_optw(inst):.0f} in {time.perf_counter() - t:.2f} s")
        print("  ".join(row))


def bench_budget():
    """Precomputation time (arc table, heuristic tables) and memory by mission size, then a 1 s
    timed search: its reported end time, or the refusal (README, budgets and supported sizes)."""
    import tracemalloc

    from scaled_mission import scaled_mission

    from planner.heuristics import build_tables
    from planner.search import MissionTooLargeError

    print("\nPrecomputation by mission size (scaled_mission), then search(budget_s=1)")
    for areas, per, zones in ((2, 3, 2), (4, 5, 5), (6, 10, 10), (10, 10, 20), (16, 12, 40)):
        m = scaled_mission(areas, per, zones)
        t = time.perf_counter()
        m.build_arcs()
        t_arc = time.perf_counter() - t
        t = time.perf_counter()
        build_tables(m, STATE, PERF, bypass=True)
        t_tab = time.perf_counter() - t
        tracemalloc.start()
        m2 = scaled_mission(areas, per, zones)
        m2.build_arcs()
        build_tables(m2, STATE, PERF, bypass=True)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        try:
            r = search(scaled_mission(areas, per, zones), STATE, PERF, "FH2E1R4", budget_s=1.0)
            out = (f"{r.status.value}, first plan {r.stats.first_time_s:.3f} s, end "
                   f"{r.stats.end_time_s:.3f} s")
        except MissionTooLargeError as exc:
            out = f"refused: {exc}"
        print(f"  N={m.n_nodes:3d} K={zones:2d} arcs={m.n_arcs:6d}: arc table {t_arc:.3f} s, "
              f"tables {t_tab:.3f} s, peak {peak / 1e6:.1f} MB; {out}")


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    if "--budget" in sys.argv:
        bench_budget()
        sys.exit(0)
    if "--optw" in sys.argv:
        bench_optw()
        sys.exit(0)
    bench_speed()
    bench_replan()
    bench_search(quick)
