"""The heuristic tables cached across searches (`planner.heuristics.search_tables`): a search
from another state, model or variant gets the tables a fresh build gives it, never another
key's; a repeated search gets the same tables back and the same result as a cold one."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from planner_fixtures import two_area_mission

from planner.analytic_performance import AnalyticPerformance
from planner.heuristics import SEARCH_TABLES_KEPT, build_tables, search_tables
from planner.plan import PlanState
from planner.search import search

PERF = AnalyticPerformance()
STATE = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0)


def _mission():
    return dataclasses.replace(two_area_mission(), turn_bank_rad=math.radians(25.0),
                               turn_tas_mps=60.0)


def _arrays(tables) -> dict[str, np.ndarray]:
    """Every number of the tables, the line graphs' included, by name."""
    out = {}
    for f in dataclasses.fields(tables):
        v = getattr(tables, f.name)
        if dataclasses.is_dataclass(v):
            for g in dataclasses.fields(v):
                w = getattr(v, g.name)
                if isinstance(w, np.ndarray):
                    out[f"{f.name}.{g.name}"] = w
        elif v is not None and not isinstance(v, dict):
            out[f.name] = np.asarray(v, dtype=float)
    return out


def _same(a, b) -> bool:
    x, y = _arrays(a), _arrays(b)
    return x.keys() == y.keys() and all(np.array_equal(x[k], y[k], equal_nan=True) for k in x)


# each change alters what build_tables computes: a key that left it out would hand the first
# state's tables to the second
CHANGES = {
    "mass": dict(state=dataclasses.replace(STATE, mass_kg=850.0)),
    "fuel": dict(state=dataclasses.replace(STATE, fuel_kg=200.0)),
    "survival": dict(state=dataclasses.replace(STATE, p_alive=0.9)),
    "bypass": dict(bypass=True),
    "model": dict(perf=AnalyticPerformance(fuel_flow_factor=1.3)),
    "line graph": dict(time_s=0.0),
}


@pytest.mark.parametrize("name", list(CHANGES))
def test_a_changed_key_gets_a_fresh_build_not_the_cached_one(name):
    m = _mission()
    ch = CHANGES[name]
    state, perf = ch.get("state", STATE), ch.get("perf", PERF)
    bypass, time_s = ch.get("bypass", False), ch.get("time_s", math.inf)
    first, _ = search_tables(m, STATE, PERF, bypass=False)
    second, _ = search_tables(m, state, perf, bypass=bypass, time_s=time_s)
    fresh = build_tables(_mission(), state, perf, bypass=bypass, time_s=time_s)
    assert not _same(first, fresh)  # the change matters: this test can fail
    assert _same(second, fresh)
    assert second is not first


def test_the_same_key_gets_the_same_tables_and_route_problems():
    m = _mission()
    t1, r1 = search_tables(m, STATE, PERF, bypass=False)
    later = dataclasses.replace(STATE, time_s=600.0)  # the time is not read by the tables
    t2, r2 = search_tables(m, later, PERF, bypass=False)
    assert t2 is t1 and r2 is r1
    assert _same(t1, build_tables(_mission(), later, PERF, bypass=False))
    # a changed mission is a new object, with a cache of its own
    t3, _ = search_tables(dataclasses.replace(m, reserve_fuel_kg=30.0), STATE, PERF,
                          bypass=False)
    assert t3 is not t1


def test_only_the_latest_keys_are_kept():
    m = _mission()
    first, _ = search_tables(m, STATE, PERF, bypass=False)
    for k in range(SEARCH_TABLES_KEPT):
        search_tables(m, dataclasses.replace(STATE, mass_kg=880.0 - k), PERF, bypass=False)
    again, _ = search_tables(m, STATE, PERF, bypass=False)
    assert again is not first and _same(again, first)


@pytest.mark.parametrize("algorithm", ["FH3E2R4", "FH2E1R4", "FH3E2R4-paper"])
def test_a_search_after_another_state_equals_a_cold_one(algorithm):
    m = _mission()
    other = dataclasses.replace(STATE, mass_kg=860.0, fuel_kg=210.0)
    search(m, other, PERF, algorithm)
    for _ in range(2):  # after another state's search, then on its own cache
        warm = search(m, STATE, PERF, algorithm)
        cold = search(_mission(), STATE, PERF, algorithm)
        assert warm.plan is not None and cold.plan is not None
        assert warm.plan.node_ids == cold.plan.node_ids
        assert warm.plan.durations_s == cold.plan.durations_s
        assert warm.plan.g == cold.plan.g
        assert (warm.stats.nodes_developed, warm.stats.fw_calls) == (
            cold.stats.nodes_developed, cold.stats.fw_calls)


@pytest.mark.parametrize("first, then", [("FH2E1R4", "FH3E2R4"), ("BH1E1R1", "FH2E1R4"),
                                         ("FH3E2R4", "FBH3E2R2")])
def test_a_search_after_another_variant_from_the_same_state_equals_a_cold_one(first, then):
    """The per-arc cache carried from a search of the same state keeps no path-dependent
    entry: the first variant optimises other paths first."""
    m = _mission()
    search(m, STATE, PERF, first)
    warm = search(m, STATE, PERF, then)
    cold = search(_mission(), STATE, PERF, then)
    assert warm.plan is not None
    assert (warm.plan.node_ids, warm.plan.durations_s, warm.plan.g) == (
        cold.plan.node_ids, cold.plan.durations_s, cold.plan.g)
    assert (warm.stats.nodes_developed, warm.stats.fw_calls, warm.stats.fw_iterations) == (
        cold.stats.nodes_developed, cold.stats.fw_calls, cold.stats.fw_iterations)


def test_the_per_arc_cache_is_not_carried_to_another_state_time():
    """The arcs' windows are kept relative to the state's time: a search from a later time
    builds its own (a key without the time would hand it the earlier windows)."""
    def mission():
        return dataclasses.replace(two_area_mission(window2_s=(0.0, 3000.0)),
                                   turn_bank_rad=math.radians(25.0), turn_tas_mps=60.0)
    m = mission()
    early = search(m, STATE, PERF, "FH2E1R4")
    later_state = dataclasses.replace(STATE, time_s=1500.0)
    warm = search(m, later_state, PERF, "FH2E1R4")
    cold = search(mission(), later_state, PERF, "FH2E1R4")
    assert early.plan.g != cold.plan.g  # the window binds differently: this test can fail
    assert (warm.plan.node_ids, warm.plan.durations_s, warm.plan.g) == (
        cold.plan.node_ids, cold.plan.durations_s, cold.plan.g)
