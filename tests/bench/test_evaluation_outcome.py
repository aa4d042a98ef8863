"""The flown outcome (`bench.evaluation.outcome`) against hand-computed profits and survivals: the
observation rule with the flown arrival windows, transmission at a TW or an in-range EXO, and an
observation leg split by a replan."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from bench.clock import MissionClock
from bench.evaluation.outcome import outcome
from bench.onboard.active_plan import ActivePlan
from planner.mission import Mission, Node, NodeType, Objective, Subset
from planner.plan import Plan, PlanState
from planner.replan import insert_start

KM = 1000.0
T0_SIM = 100.0  # simulation clock at mission time 0
RATE = 2e-5  # flown exposure per second (a stand-in for the flight's trace)
PATH = ("TOW", "ENO1", "EXO1", "TW", "ENO2", "EXO2", "LW")


def exposure_at(t_s: float) -> float:
    return RATE * min(t_s, 3000.0)


def chain_mission(o2_window_s: tuple[float, float]) -> Mission:
    """TOW → area 1 (exit out of station range) → TW → area 2 (exit in range) → LW."""
    pos = {"TOW": 0, "ENO1": 20, "EXO1": 30, "TW": 40, "ENO2": 50, "EXO2": 60, "LW": 70}
    kinds = {"TOW": NodeType.TOW, "ENO1": NodeType.ENO, "EXO1": NodeType.EXO, "TW": NodeType.TW,
             "ENO2": NodeType.ENO, "EXO2": NodeType.EXO, "LW": NodeType.LW}
    nodes = tuple(Node(n, kinds[n], (pos[n] * KM, 0.0, 3000.0), in_station_range=n == "EXO2")
                  for n in PATH)
    subsets = tuple(Subset(f"W_{n}", (n,), True, (f"W_{PATH[k + 1]}",) if k + 1 < len(PATH)
                           else ()) for k, n in enumerate(PATH))
    objectives = (Objective("O1", 10_000.0, "W_ENO1", "W_EXO1"),
                  Objective("O2", 20_000.0, "W_ENO2", "W_EXO2", o2_window_s))
    return Mission(nodes, subsets, objectives)


def active(index: int, mission: Mission, state: PlanState, path: tuple[str, ...],
           start_sim_s: float) -> ActivePlan:
    n = len(path) - 1
    plan = Plan(path, (False,) * n, (500.0,) * n, 0.0, 0.0)
    return ActivePlan(index, "test", mission, state, plan, SimpleNamespace(profit=0.0), None,
                      start_sim_s, None, tuple(range(n)))


def arrivals_every_500_s(k: int, path: tuple[str, ...], first_s: float) -> list:
    return [(k, wp, T0_SIM + first_s + 500.0 * (wp - 1)) for wp in range(1, len(path))]


@pytest.mark.parametrize(("window", "achieved"), [((0.0, 5000.0), ("O1", "O2")),
                                                  ((0.0, 2000.0), ("O1",))])
def test_profits_go_down_where_the_rule_says(window, achieved):
    m = chain_mission(window)
    plans = [active(0, m, PlanState("TOW"), PATH, T0_SIM)]
    out = outcome(plans, arrivals_every_500_s(0, PATH, 500.0), MissionClock(T0_SIM),
                  exposure_at, 0.9, window_tol_s=1.0)
    # O1: observed at EXO1 (1,000 s, out of range), sent at TW (1,500 s); O2: observed and sent
    # at EXO2 (2,500 s) when that arrival is inside its window (late for (0, 2000))
    want = {"O1": 10_000.0 * math.exp(-RATE * 1500.0), "O2": 20_000.0 * math.exp(-RATE * 2500.0)}
    profit = {"O1": 10_000.0, "O2": 20_000.0}
    assert out.profit_achieved == sum(profit[o] for o in achieved)
    assert math.isclose(out.expected_profit_achieved, sum(want[o] for o in achieved),
                        rel_tol=1e-12)
    assert out.survival_planned == 0.9
    assert math.isclose(out.survival_flown, math.exp(-RATE * 3000.0), rel_tol=1e-12)


@pytest.mark.parametrize("observing", ["O1", None])
def test_an_observation_leg_split_by_a_replan_still_counts(observing):
    m = chain_mission((0.0, 5000.0))
    m1 = insert_start(m, (25 * KM, 0.0, 3000.0), after_node_id="ENO1", iw_id="IW1")
    rest = ("IW1", *PATH[2:])
    plans = [active(0, m, PlanState("TOW"), PATH, T0_SIM),
             active(1, m1, PlanState("IW1", time_s=750.0, observing=observing), rest,
                    T0_SIM + 750.0)]
    arrivals = [(0, 1, T0_SIM + 500.0), *arrivals_every_500_s(1, rest, 1000.0)]
    out = outcome(plans, arrivals, MissionClock(T0_SIM), exposure_at, 1.0, window_tol_s=1.0)
    o1 = 10_000.0 if observing else 0.0  # without the split state the IW is no area entry
    assert out.profit_achieved == o1 + 20_000.0
    assert math.isclose(out.expected_profit_achieved,
                        o1 * math.exp(-RATE * 1500.0) + 20_000.0 * math.exp(-RATE * 2500.0),
                        rel_tol=1e-12)
