"""The independent evaluator agrees with the optimiser's criterion and catches violations."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from planner_fixtures import random_chain_mission

from planner.analytic_performance import AnalyticPerformance
from planner.evaluate import evaluate
from planner.plan import Leg, Plan, PlanState, Status
from planner.speed import optimise_speeds

PERF = AnalyticPerformance()
STATE = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0)


def chain_plan(m, wind=(0.0, 0.0)):
    m = dataclasses.replace(m, wind_mps=wind)
    legs = tuple(Leg(i) for i in range(1, m.n_nodes))
    sol = optimise_speeds(m, STATE, PERF, legs, gap_rel_tol=1e-8)
    if sol.durations_s is None:
        return m, sol, None
    return m, sol, Plan(tuple(n.id for n in m.nodes), (False,) * len(legs),
                        tuple(sol.durations_s), sol.g, 0.0)


@pytest.mark.parametrize("seed", range(10))
def test_optimiser_g_matches_the_evaluator(seed):
    rng = np.random.default_rng(300 + seed)
    wind = tuple(rng.uniform(-10, 10, 2))
    m, sol, plan = chain_plan(random_chain_mission(rng, n_legs=6, zones=2, windows=True), wind)
    if sol.status is not Status.OPTIMAL:
        pytest.skip(f"draw infeasible: {sol.status}")
    ev = evaluate(m, PERF, STATE, plan)
    assert ev.feasible, ev.violations
    assert abs(ev.g - sol.g) <= 1e-5 * abs(ev.g)
    assert abs(ev.fuel_kg - sol.terms.fuel_kg) <= 1e-4 * ev.fuel_kg
    assert abs(ev.p_alive_end - sol.terms.p_alive_end) <= 1e-6


def test_evaluator_reports_speed_window_and_fuel_violations():
    rng = np.random.default_rng(5)
    m, _, plan = chain_plan(random_chain_mission(rng, n_legs=4))
    fast = dataclasses.replace(plan, durations_s=tuple(0.5 * t for t in plan.durations_s))
    msgs = evaluate(m, PERF, STATE, fast).violations
    assert any("outside" in s and "m/s" in s for s in msgs)
    nodes = list(m.nodes)
    nodes[2] = dataclasses.replace(nodes[2], window_s=(0.0, 1.0))
    late = evaluate(dataclasses.replace(m, nodes=tuple(nodes)), PERF, STATE, plan).violations
    assert any("window" in s for s in late)
    short = evaluate(m, PERF, dataclasses.replace(STATE, fuel_kg=1.0), plan).violations
    assert any("reserve" in s for s in short)
    cut = dataclasses.replace(plan, node_ids=plan.node_ids[:-1], bypass=plan.bypass[:-1],
                              durations_s=plan.durations_s[:-1])
    assert any("landing" in s for s in evaluate(m, PERF, STATE, cut).violations)
