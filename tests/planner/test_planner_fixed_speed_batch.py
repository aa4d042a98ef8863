"""Method F's children extended together (`fixed_speed.extend_many`: their fuel in one model
call) give the bits of each child extended alone, on the JSBSim table, in turbulence and after
a power loss (legs split at their altitude change), with wind."""

from __future__ import annotations

import dataclasses
import math

import pytest
from planner_fixtures import two_area_mission

from aircraft.performance import PerformanceTable
from aircraft.turbulence import TurbulenceCosts, TurbulentPerformance
from planner import fixed_speed
from planner.analytic_performance import AnalyticPerformance
from planner.changes import DegradedPerformance
from planner.plan import PlanState

STATE = PlanState("TOW", fuel_kg=250.0, mass_kg=512.0 + 150.0 + 250.0)


@pytest.fixture(scope="module")
def table() -> PerformanceTable:
    return PerformanceTable(payload_kg=150.0)


def _models(table):
    return {"table": table, "turbulent": TurbulentPerformance(table, TurbulenceCosts(4)),
            "power loss": DegradedPerformance(table, max_tas_factor=0.7),
            "analytic": AnalyticPerformance()}


def _walk(m, perf, econ):
    """Every node reached depth-first (up to 4 legs, from the take-off and from both entries)
    with the fixed-speed prefix reaching it, and the (j, bypass) legs out of it."""
    out = []

    def rec(node, fx, depth):
        legs = tuple((int(j), b) for j in m.succ_nodes[node] for b in (False, True)
                     if not b or math.isfinite(m.arcs.bypass_ground_m[node, j]))
        out.append((node, fx, legs))
        if depth == 4:
            return
        for (j, b), kid in zip(legs, fixed_speed.extend_many(m, STATE, perf, {}, econ, fx, node,
                                                             legs), strict=True):
            if kid is not None and not b:
                rec(j, kid, depth + 1)
    for start in ("TOW", "ENU1", "ENU2"):
        rec(m.index[start], fixed_speed.root(STATE), 0)
    return out


@pytest.mark.parametrize("model", ["table", "turbulent", "power loss", "analytic"])
def test_children_extended_together_equal_each_alone(table, model):
    perf = _models(table)[model]
    m = dataclasses.replace(two_area_mission(wind_mps=(6.0, -4.0)),
                            turn_bank_rad=math.radians(25.0), turn_tas_mps=60.0)
    n_legs = n_split = 0
    for node, fx, legs in _walk(m, perf, 45.0):
        cache: dict = {}
        together = fixed_speed.extend_many(m, STATE, perf, cache, 45.0, fx, node, legs)
        for (j, b), got in zip(legs, together, strict=True):
            alone = fixed_speed.extend(m, STATE, perf, {}, 45.0, fx, node, j, b)
            assert got == alone  # every float of the dataclass, bit for bit
            n_legs += alone is not None
            band = cache.get(("band", node, j, b))
            n_split += alone is not None and band is not None and band.split
    assert n_legs > 50
    if model == "power loss":
        assert n_split > 0  # the split legs' vertical phase is batched too
