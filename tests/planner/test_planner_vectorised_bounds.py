"""The route bound's vectorised arc costs (`planner.heuristics.arc_cost_bounds`: every arc's
level cost per metre in one array operation per altitude) give the arc-by-arc path's bits, on
the JSBSim table and the analytic model, calm and in a wind across the arcs."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from planner_fixtures import two_area_mission

from aircraft.performance import PerformanceTable
from planner.analytic_performance import AnalyticPerformance
from planner.heuristics import arc_cost_bounds, turn_cuts_m
from planner.plan import PlanState

STATE = PlanState("TOW", fuel_kg=250.0, mass_kg=512.0 + 150.0 + 250.0)


@pytest.fixture(scope="module")
def table() -> PerformanceTable:
    return PerformanceTable(payload_kg=150.0)


@pytest.mark.parametrize("model", ["table", "analytic"])
# the last wind is stronger than the slowest TAS: some grid points have no ground speed
@pytest.mark.parametrize("wind", [(0.0, 0.0), (9.0, -6.0), (-45.0, 30.0)])
def test_vectorised_arc_costs_equal_the_arc_by_arc_path(table, model, wind):
    perf = table if model == "table" else AnalyticPerformance()
    m = dataclasses.replace(two_area_mission(wind_mps=wind), turn_bank_rad=math.radians(25.0),
                            turn_tas_mps=60.0)
    cut_start, cut_end, _ = turn_cuts_m(m, bypass=False)
    c_vec, q_vec = arc_cost_bounds(m, STATE, perf, cut_start, cut_end)
    c_one, q_one = arc_cost_bounds(m, STATE, perf, cut_start, cut_end, vectorised=False)
    np.testing.assert_array_equal(c_vec, c_one)
    np.testing.assert_array_equal(q_vec, q_one)
    level = q_one > 0
    assert level.sum() >= 10  # the level arcs, where the vectorised path differs, are there
