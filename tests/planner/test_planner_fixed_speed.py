"""Method F's incremental fixed-speed estimate against the independent evaluator."""

from __future__ import annotations

import itertools
import math

from planner_fixtures import two_area_mission

from planner import fixed_speed
from planner.analytic_performance import AnalyticPerformance
from planner.evaluate import evaluate
from planner.plan import Plan, PlanState

PERF = AnalyticPerformance()
STATE = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0)
PATH = ("TOW", "ENU2", "TW1", "ENO21", "EXO21", "ENO11", "EXO12", "EXU2", "LW2")


def test_fixed_speed_g_and_fuel_match_the_evaluator():
    m = two_area_mission()
    fx, cache = fixed_speed.root(STATE), {}
    for a, b in itertools.pairwise(PATH):
        fx = fixed_speed.extend(m, STATE, PERF, cache, 45.0, fx, m.index[a], m.index[b], False)
        assert fx is not None
    ev = evaluate(m, PERF, STATE, Plan(PATH, (False,) * 8, fx.durations_s, fx.g, 0.0))
    assert ev.feasible, ev.violations
    assert math.isclose(fx.time_s, ev.duration_s, rel_tol=1e-12)
    # the estimate burns each leg's fuel at its start mass: a little more than the evaluator
    assert 0.0 <= fx.fuel_kg - ev.fuel_kg <= 2e-3 * ev.fuel_kg
    assert math.isclose(fx.g, ev.g, rel_tol=1e-3)
    assert fx.pending == frozenset() and fx.observed == {"O1", "O2"}


def test_an_unreachable_window_stops_the_extension():
    m = two_area_mission(window2_s=(0.0, 10.0))  # O2's window closes 10 s after take-off
    fx, cache = fixed_speed.root(STATE), {}
    for a, b in (("TOW", "ENU2"), ("ENU2", "ENO21")):
        fx = fixed_speed.extend(m, STATE, PERF, cache, 45.0, fx, m.index[a], m.index[b], False)
    assert fx is None
