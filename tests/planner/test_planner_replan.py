"""Replanning from any state: at a node, mid-leg, and after mission changes."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from planner_fixtures import two_area_mission

from planner.analytic_performance import AnalyticPerformance
from planner.changes import (
    DegradedPerformance,
    add_objective,
    add_threat,
    landing_only,
    set_wind,
)
from planner.evaluate import evaluate
from planner.mission import DangerZone, Node, NodeType, Objective
from planner.plan import Plan, PlanState, Status
from planner.replan import Measured, predicted_mid_leg, state_after, state_mid_leg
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
    with pytest.raises(ValueError, match="fuel_kg"):
        dataclasses.replace(STATE, mass_kg=STATE.fuel_kg)  # no dry mass
    with pytest.raises(ValueError, match="time_s"):
        dataclasses.replace(STATE, time_s=math.inf)
    ok = dataclasses.replace(STATE, p_alive=0.0, fuel_kg=0.0, time_s=-5.0)  # the limits hold
    assert (ok.p_alive, ok.fuel_kg, ok.time_s) == (0.0, 0.0, -5.0)


def test_a_leak_adds_to_the_fuel_flow_whichever_call_is_used():
    leaky = DegradedPerformance(PERF, fuel_flow_factor=1.1, extra_flow_kg_s=0.01)
    v = np.array([35.0, 45.0])
    base = np.asarray(PERF.fuel_flow_kg_s(v, 3000.0, 900.0))
    np.testing.assert_allclose(leaky.fuel_flow_kg_s(v, 3000.0, 900.0), 1.1 * base + 0.01)
    flow, slope = leaky.fuel_flow_and_slope(v, 3000.0, 900.0)
    np.testing.assert_allclose(flow, 1.1 * base + 0.01)
    np.testing.assert_allclose(slope, 1.1 * np.asarray(PERF.fuel_flow_slope(v, 3000.0, 900.0)))


def objective_of(m, eno_id: str) -> str:
    """The objective whose entry subset holds node eno_id (read off the mission's data)."""
    sub = next(s.id for s in m.subsets if eno_id in s.node_ids)
    return next(o.id for o in m.objectives if o.entry_subset == sub)


def observation_leg(plan: Plan) -> int:
    return next(i for i, nid in enumerate(plan.node_ids) if nid.startswith("ENO"))


def test_measured_start_is_the_predicted_one_when_they_agree(nominal):
    m, plan = nominal
    k = observation_leg(plan)
    at = state_after(m, PERF, STATE, plan, k)
    pred = predicted_mid_leg(m, PERF, at, plan, k, 0.3)
    m_f, s_f = state_mid_leg(m, PERF, STATE, plan, k, 0.3)
    m_m, s_m = state_mid_leg(m, PERF, STATE, plan, k, pred)
    assert s_f == s_m and m_f.node("IW") == m_m.node("IW")
    # independent: a level leg, so time, position and fuel are the fraction of the leg's own
    leg = Plan(plan.node_ids[k:k + 2], plan.bypass[k:k + 1], plan.durations_s[k:k + 1], 0, 0)
    ev = evaluate(m, PERF, at, leg, require_landing=False)
    p, q = (np.array(m.node(n).pos_m) for n in plan.node_ids[k:k + 2])
    assert p[2] == q[2]
    np.testing.assert_allclose(m_f.node("IW").pos_m, p + 0.3 * (q - p), rtol=0, atol=1e-6)
    assert math.isclose(s_f.time_s, at.time_s + 0.3 * plan.durations_s[k], rel_tol=1e-12)
    assert math.isclose(s_f.fuel_kg, at.fuel_kg - 0.3 * ev.fuel_kg, rel_tol=1e-12)
    assert s_f.observing == objective_of(m, plan.node_ids[k])


def test_measured_estimates_are_clipped_to_a_valid_state(nominal):
    m, plan = nominal
    k = observation_leg(plan)
    meas = Measured(1234.0, (1.0, 2.0, 3000.0), fuel_kg=-0.5, mass_kg=700.0, p_alive=1.0000001)
    m2, s = state_mid_leg(m, PERF, STATE, plan, k, meas, iw_id="IW7")
    assert (s.node_id, s.time_s, s.fuel_kg, s.mass_kg, s.p_alive) == ("IW7", 1234.0, 0.0,
                                                                        700.0, 1.0)
    assert m2.node("IW7").pos_m == (1.0, 2.0, 3000.0)
    assert m2.subsets[m2.subset_of[m2.index["IW7"]]].successors == \
        m.subsets[m.subset_of[m.index[plan.node_ids[k]]]].successors


@pytest.mark.parametrize("second", ["fraction", "measured"])
def test_a_second_split_of_an_observation_leg_keeps_the_observation(nominal, second):
    m, plan = nominal
    k = observation_leg(plan)
    want = objective_of(m, plan.node_ids[k])
    m1, s1 = state_mid_leg(m, PERF, STATE, plan, k, 0.4, iw_id="IW1")
    r1 = search(m1, s1, PERF, "FH2E1R4", **FAST).plan  # IW1 → the area's exit → …
    at = (0.5 if second == "fraction"
          else predicted_mid_leg(m1, PERF, s1, r1, 0, 0.5))
    m2, s2 = state_mid_leg(m1, PERF, s1, r1, 0, at, iw_id="IW2")
    assert s1.observing == s2.observing == want
    r2 = search(m2, s2, PERF, "FH2E1R4", **FAST).plan
    ev = evaluate(m2, PERF, s2, r2)
    assert ev.feasible, ev.violations
    assert want in ev.transmitted and ev.profit >= m.objectives[
        [o.id for o in m.objectives].index(want)].profit


def test_landing_only_leads_the_start_to_the_landing_subsets_only(nominal):
    m, plan = nominal
    m1, s1 = state_mid_leg(m, PERF, STATE, plan, 2, 0.5, iw_id="IW1")
    direct = landing_only(m1, "IW1")
    lw_subsets = {s.id for s in m1.subsets if any(n.startswith("LW") for n in s.node_ids)}
    assert lw_subsets == {"W_LW"}
    for a, b in zip(m1.subsets, direct.subsets, strict=True):
        assert b.successors == (("W_LW",) if a.id == "W_IW1" else a.successors)
    r = search(direct, s1, PERF, "FH2E1R4", bound0=math.inf, **FAST)  # g > 0: no profit
    assert len(r.plan.node_ids) == 2 and r.plan.node_ids[1] in ("LW1", "LW2")
    assert evaluate(direct, PERF, s1, r.plan).feasible
