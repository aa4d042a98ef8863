"""Frank-Wolfe speed optimisation against cvxpy (convex case) and scipy multistart (danger)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from planner_fixtures import random_chain_mission
from speed_reference import cvxpy_reference, danger_objective, multistart_reference

from planner.analytic_performance import AnalyticPerformance
from planner.frank_wolfe import frank_wolfe
from planner.lmo import chain_polytope
from planner.mission import Costs, Node
from planner.path_problem import freeze, path_data
from planner.plan import Leg, PlanState, Status
from planner.speed import optimise_speeds

# no idle floor in level flight: the closed-form references are then the same function
PERF = AnalyticPerformance(idle_shaft_power_w=0.0, idle_blend_w=1e-9)
STATE = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0)


def level(mission):
    """The same mission with every node at 3,000 m (closed-form level-flight fuel applies)."""
    nodes = tuple(dataclasses.replace(n, pos_m=(n.pos_m[0], n.pos_m[1], 3000.0))
                  for n in mission.nodes)
    return dataclasses.replace(mission, nodes=nodes)


def chain_problem(mission):
    legs = tuple(Leg(i) for i in range(1, mission.n_nodes))
    data = path_data(mission, STATE, legs)
    prob, status = freeze(data, mission, STATE, PERF, None)
    assert status is Status.OPTIMAL
    return legs, data, prob


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("variant", ["away", "pairwise"])
def test_fw_matches_cvxpy_on_convex_paths(seed, variant):
    rng = np.random.default_rng(seed)
    m = level(random_chain_mission(rng, n_legs=int(rng.integers(2, 11)), windows=True))
    m = dataclasses.replace(m, costs=Costs(price=1e6, fuel_per_kg=float(rng.uniform(20, 400)),
                                           time_per_s=float(rng.uniform(0.02, 1.0))))
    _, data, prob = chain_problem(m)
    poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
    ref_value, _, status = cvxpy_reference(prob, PERF)
    if poly is None:
        assert status == "infeasible"
        return
    res = frank_wolfe(prob, poly, variant=variant, gap_rel_tol=1e-9)
    assert status == "optimal"
    assert abs(res.value - ref_value) <= 1e-4 * abs(ref_value), (res.value, ref_value)
    # certificate: the Frank-Wolfe gap bounds the suboptimality in the convex case
    assert res.value - ref_value <= res.gap + 1e-6 * abs(ref_value)


@pytest.mark.parametrize("seed", range(6))
def test_fuel_budget_multiplier_matches_cvxpy(seed):
    rng = np.random.default_rng(100 + seed)
    m = level(random_chain_mission(rng, n_legs=int(rng.integers(3, 9))))
    m = dataclasses.replace(m, costs=Costs(price=1e6, fuel_per_kg=1.0, time_per_s=1.0))
    legs, _, _ = chain_problem(m)
    free = optimise_speeds(m, STATE, PERF, legs, refreeze_max=0)
    # a budget between the fuel-optimal and the unconstrained fuel makes the multiplier active
    min_fuel = optimise_speeds(dataclasses.replace(m, costs=Costs(1e6, 1.0, 0.0)), STATE, PERF,
                               legs, refreeze_max=0).terms.fuel_kg
    budget = min_fuel + 0.3 * (free.terms.fuel_kg - min_fuel)
    state = dataclasses.replace(STATE, fuel_kg=budget + m.reserve_fuel_kg)
    sol = optimise_speeds(m, state, PERF, legs, refreeze_max=0, fuel_tol_kg=1e-7)
    assert sol.status is Status.OPTIMAL
    assert sol.fuel_multiplier > 0
    assert sol.terms.fuel_kg <= budget + 1e-9
    ref_value, _, status = cvxpy_reference(sol.problem, PERF, fuel_budget_kg=budget)
    assert status == "optimal"
    assert abs(sol.g - ref_value) <= 1e-4 * abs(ref_value), (sol.g, ref_value)


def test_fuel_short_is_a_status():
    rng = np.random.default_rng(7)
    m = level(random_chain_mission(rng, n_legs=5))
    legs = tuple(Leg(i) for i in range(1, m.n_nodes))
    state = dataclasses.replace(STATE, fuel_kg=1.0)
    assert optimise_speeds(m, state, PERF, legs).status is Status.FUEL_SHORT


def test_unreachable_window_is_a_status():
    rng = np.random.default_rng(8)
    m = level(random_chain_mission(rng, n_legs=4))
    nodes = list(m.nodes)
    nodes[2] = dataclasses.replace(nodes[2], window_s=(0.0, 10.0))  # far too early
    m = dataclasses.replace(m, nodes=tuple(nodes))
    legs = tuple(Leg(i) for i in range(1, m.n_nodes))
    assert optimise_speeds(m, STATE, PERF, legs).status is Status.WINDOW_UNREACHABLE


@pytest.mark.parametrize("seed", range(8))
def test_fw_matches_multistart_with_danger(seed):
    rng = np.random.default_rng(200 + seed)
    m = level(random_chain_mission(rng, n_legs=int(rng.integers(3, 8)), zones=2, windows=True))
    zones = tuple(dataclasses.replace(z, kill_rate_per_s=float(rng.uniform(2e-6, 2e-5)))
                  for z in m.zones)
    m = dataclasses.replace(m, zones=zones, costs=Costs(1e6, float(rng.uniform(300, 1500)), 0.1))
    _, data, prob = chain_problem(m)
    poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
    if poly is None:
        pytest.skip("windows unreachable for this draw")
    res = frank_wolfe(prob, poly, variant="pairwise", gap_rel_tol=1e-9, max_iter=2000)
    g = danger_objective(prob, PERF)
    assert math.isclose(g(res.durations_s), res.value, rel_tol=1e-9)
    ref_value, _ = multistart_reference(prob, PERF, np.random.default_rng(seed))
    assert abs(res.value - ref_value) <= 1e-3 * abs(ref_value), (res.value, ref_value)


def test_node_positions_must_be_finite():
    with pytest.raises(ValueError, match="pos_m"):
        Node("X", random_chain_mission(np.random.default_rng(0), n_legs=2).nodes[0].type,
             (0.0, math.nan, 0.0))
