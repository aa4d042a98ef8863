"""Replanning from any state: at a node, mid-leg, and after mission changes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from planner_fixtures import two_area_mission

from planner.analytic_performance import AnalyticPerformance
from planner.changes import DegradedPerformance, add_objective, add_threat, set_wind
from planner.evaluate import evaluate
from planner.mission import DangerZone, Node, NodeType, Objective
from planner.plan import Plan, PlanState, Status
from planner.replan import state_after, state_mid_leg
from planner.search import search

PERF = AnalyticPerformance()
STATE = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0)
FAST = dict(fw_gap_rel_tol=1e-5)


@pytest.fixture(scope="module")
def nominal():
    m = two_area_mission()
    return m, search(m, STATE, PERF, "FH2E1R4", **FAST).plan


def tail(plan: Plan, k: int) -> Plan:
    return Plan(plan.node_ids[k:], plan.bypass[k:], plan.durations_s[k:], plan.g, 0.0)


@pytest.mark.parametrize("k", [1, 3, 5])
def test_replan_at_a_node_is_no_worse_than_the_rest_of_the_plan(nominal, k):
    m, plan = nominal
    s = state_after(m, PERF, STATE, plan, k)
    assert s.node_id == plan.node_ids[k] and s.fuel_kg < STATE.fuel_kg
    r = search(m, s, PERF, "FH2E1R4", **FAST)
    rest = evaluate(m, PERF, s, tail(plan, k))
    assert rest.feasible, rest.violations
    assert r.plan.g <= rest.g + 1e-5 * abs(rest.g)
    assert evaluate(m, PERF, s, r.plan).feasible


def test_replan_mid_observation_keeps_the_observation(nominal):
    m, plan = nominal
    k = next(i for i, nid in enumerate(plan.node_ids) if nid.startswith("ENO"))
    m2, s = state_mid_leg(m, PERF, STATE, plan, k, 0.5)
    assert s.node_id == "IW" and s.observing is not None
    r = search(m2, s, PERF, "FH2E1R4", **FAST)
    assert r.status is Status.OPTIMAL
    assert r.plan.node_ids[1] == plan.node_ids[k + 1]  # only the area's exit follows
    ev = evaluate(m2, PERF, s, r.plan)
    assert ev.feasible, ev.violations
    assert s.observing in ev.transmitted


def test_close_threat_fast_replan_then_full_search_with_bypass(nominal):
    m, plan = nominal
    s = state_after(m, PERF, STATE, plan, 5)
    nxt = m.node(plan.node_ids[6]).pos_m
    m2 = add_threat(m, DangerZone("NEW", (nxt[0], nxt[1], 0.0), 6000.0, 1e-3))
    fast = search(m2, s, PERF, "FH2E1R4", budget_nodes=0)
    assert fast.plan is not None and fast.stats.nodes_developed == 0
    assert evaluate(m2, PERF, s, fast.plan).feasible
    full = search(m2, s, PERF, "FBH2E1R4", **FAST)
    assert full.plan.g <= fast.plan.g
    assert plan.node_ids[6] not in full.plan.node_ids[1:] or any(full.plan.bypass)


def test_degraded_aircraft_plans_within_its_new_limits(nominal):
    m, _ = nominal
    slow = DegradedPerformance(PERF, max_tas_factor=0.8, fuel_flow_factor=1.3)
    r = search(m, STATE, slow, "FH2E1R4", **FAST)
    ev = evaluate(m, slow, STATE, r.plan)
    assert ev.feasible, ev.violations
    assert evaluate(m, PERF, STATE, r.plan).fuel_kg < ev.fuel_kg


def test_headwind_lengthens_the_plan(nominal):
    m, plan = nominal
    windy = set_wind(m, (-12.0, 3.0))
    r = search(windy, STATE, PERF, "FH2E1R4", **FAST)
    assert evaluate(windy, PERF, STATE, r.plan).feasible
    assert r.plan.g > plan.g  # a net headwind costs time and fuel on this mission


def test_new_objective_is_taken_when_worth_it(nominal):
    m, plan = nominal
    s = state_after(m, PERF, STATE, plan, 2)
    km = 1000.0
    entry = (Node("ENO31", NodeType.ENO, (40 * km, 5 * km, 3000.0)),)
    exit_ = (Node("EXO31", NodeType.EXO, (48 * km, 5 * km, 3000.0), in_station_range=True),)
    m2 = add_objective(m, Objective("O3", 60_000.0, "W_ENO3", "W_EXO3"), entry=entry, exit=exit_,
                       reachable_from=("W_ENU", "W_TW", "W_EXO1", "W_EXO2"),
                       leads_to=("W_ENO1", "W_ENO2", "W_TW", "W_EXU"))
    r = search(m2, s, PERF, "FH2E1R4", **FAST)
    assert "ENO31" in r.plan.node_ids and r.plan.profit >= 60_000.0
    assert evaluate(m2, PERF, s, r.plan).feasible


def test_state_validation_messages():
    with pytest.raises(ValueError, match="p_alive"):
        dataclasses.replace(STATE, p_alive=1.5)
    with pytest.raises(ValueError, match="fuel_kg"):
        dataclasses.replace(STATE, fuel_kg=-1.0)
    assert np.isfinite(STATE.time_s)


def test_a_leak_adds_to_the_fuel_flow_whichever_call_is_used():
    leaky = DegradedPerformance(PERF, fuel_flow_factor=1.1, extra_flow_kg_s=0.01)
    v = np.array([35.0, 45.0])
    base = np.asarray(PERF.fuel_flow_kg_s(v, 3000.0, 900.0))
    np.testing.assert_allclose(leaky.fuel_flow_kg_s(v, 3000.0, 900.0), 1.1 * base + 0.01)
    flow, slope = leaky.fuel_flow_and_slope(v, 3000.0, 900.0)
    np.testing.assert_allclose(flow, 1.1 * base + 0.01)
    np.testing.assert_allclose(slope, 1.1 * np.asarray(PERF.fuel_flow_slope(v, 3000.0, 900.0)))
