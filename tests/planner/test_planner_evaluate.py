"""The independent evaluator agrees with the optimiser's criterion and catches violations."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from planner_fixtures import random_chain_mission

from planner.analytic_performance import AnalyticPerformance
from planner.evaluate import evaluate
from planner.flight_path import leg_lengths_m, start_turn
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


def _draw(seed):
    rng = np.random.default_rng(300 + seed)
    wind = tuple(rng.uniform(-10, 10, 2))
    return random_chain_mission(rng, n_legs=6, zones=2, windows=True), wind


@pytest.mark.parametrize("seed", range(12))  # 10 feasible draws, 2 with unreachable windows
def test_optimiser_g_matches_the_evaluator(seed):
    m, sol, plan = chain_plan(*_draw(seed))
    if sol.status is not Status.OPTIMAL:
        # a draw whose windows cannot all be met (seeds 5 and 8 today): the optimiser must say
        # so, and the evaluator must agree that the best schedule ignoring the windows breaks
        # one of them
        assert sol.status is Status.WINDOW_UNREACHABLE, sol.status
        free = dataclasses.replace(m, nodes=tuple(
            dataclasses.replace(n, window_s=(-math.inf, math.inf)) for n in m.nodes))
        _, free_sol, free_plan = chain_plan(free, m.wind_mps)
        assert free_sol.status is Status.OPTIMAL, free_sol.status
        assert evaluate(free, PERF, STATE, free_plan).feasible
        late = evaluate(m, PERF, STATE, free_plan).violations
        assert any("window" in v for v in late), late
        return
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


def test_a_start_course_adds_the_start_turn_to_the_first_leg():
    m, _ = _draw(0)
    turning = dataclasses.replace(m, turn_bank_rad=math.radians(20.0), turn_tas_mps=60.0,
                                  nodes=tuple(dataclasses.replace(n, window_s=(-math.inf, math.inf))
                                              for n in m.nodes))
    legs = tuple(Leg(i) for i in range(1, turning.n_nodes))
    p0, p1 = (np.array(turning.nodes[i].pos_m[:2]) for i in (0, 1))
    away = math.atan2(*(p0 - p1))  # flying straight away from the first waypoint
    results = []
    for course in (None, away):
        state = dataclasses.replace(STATE, course_rad=course)
        sol = optimise_speeds(turning, state, PERF, legs, gap_rel_tol=1e-8)
        assert sol.status is Status.OPTIMAL
        plan = Plan(tuple(n.id for n in turning.nodes), (False,) * len(legs),
                    tuple(sol.durations_s), sol.g, 0.0)
        ev = evaluate(turning, PERF, state, plan)
        assert ev.feasible and abs(ev.g - sol.g) <= 1e-5 * abs(ev.g)
        results.append(ev.leg_tas_mps[0] * plan.durations_s[0])
    st = start_turn(away, p1 - p0, turning.turn_radius_m)
    assert math.degrees(abs(st.change_rad)) > 180.0  # a reversal, a little more than 180 deg
    pts = np.array([n.pos_m[:2] for n in turning.nodes])
    pts[0] = p0 + np.array(st.exit_en)
    expected = st.length_m - st.straight_m + leg_lengths_m(pts, turning.turn_radius_m)[0]
    assert results[1] == pytest.approx(expected, rel=1e-9)
    assert results[1] > results[0] + turning.turn_radius_m  # the reversal costs path


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_optimiser_and_evaluator_agree_with_fly_by_turns(seed):
    m, _ = _draw(seed)
    turning = dataclasses.replace(m, turn_bank_rad=math.radians(20.0), turn_tas_mps=60.0,
                                  nodes=tuple(dataclasses.replace(n, window_s=(-math.inf, math.inf))
                                              for n in m.nodes))
    tm, sol, plan = chain_plan(turning)  # calm air: ground speed is the TAS
    assert sol.status is Status.OPTIMAL
    assert tm.turn_radius_m > 1000.0
    ev = evaluate(tm, PERF, STATE, plan)
    assert ev.feasible, ev.violations
    assert abs(ev.g - sol.g) <= 1e-5 * abs(ev.g)
    assert abs(ev.fuel_kg - sol.terms.fuel_kg) <= 1e-4 * ev.fuel_kg
    # each leg is flown along the fly-by path: TAS x duration is its length between turn
    # middles, shorter than the straight distance wherever a turn cuts a corner
    pts = np.array([n.pos_m[:2] for n in tm.nodes])
    path = leg_lengths_m(pts, tm.turn_radius_m)
    flown = np.array(ev.leg_tas_mps) * np.array(plan.durations_s)
    assert flown == pytest.approx(path, rel=1e-9)
    straight = np.hypot(*np.diff(pts, axis=0).T)
    assert np.all(path[1:-1] < straight[1:-1])


def test_speed_reserve_keeps_the_plan_below_the_band_top():
    m, _ = _draw(1)
    free = dataclasses.replace(m, nodes=tuple(
        dataclasses.replace(n, window_s=(-math.inf, math.inf)) for n in m.nodes),
        costs=dataclasses.replace(m.costs, time_per_s=50.0))  # time dear: as fast as allowed
    kept = dataclasses.replace(free, speed_reserve_frac=0.05)
    _, sol, fast = chain_plan(free)
    _, sol_kept, slower = chain_plan(kept)
    assert sol.status is Status.OPTIMAL and sol_kept.status is Status.OPTIMAL
    ev = evaluate(kept, PERF, STATE, slower)
    assert ev.feasible, ev.violations
    tops = [min(PERF.tas_limits_mps(a, STATE.mass_kg)[1] for a in
                (kept.nodes[k].pos_m[2], kept.nodes[k + 1].pos_m[2]))
            for k in range(kept.n_nodes - 1)]
    assert all(v <= 0.95 * top * (1 + 1e-6) for v, top in zip(ev.leg_tas_mps, tops, strict=True))
    assert max(evaluate(free, PERF, STATE, fast).leg_tas_mps) > 0.96 * min(tops)
    assert any("tas" in v for v in evaluate(kept, PERF, STATE, fast).violations)
