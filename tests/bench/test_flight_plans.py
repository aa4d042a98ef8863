"""A plan as guidance flies it: a bypassed leg's pieces (its detour's vertices) get arrival times
in proportion to their lengths along the fly-by path, so the whole leg is one ground speed."""

import math

import numpy as np
import pytest

from bench.onboard.flight_plans import flight_plan_of
from guidance.frames import LocalFrame
from guidance.path import path_leg_lengths_m
from planner.analytic_performance import AnalyticPerformance
from planner.evaluate import evaluate
from planner.mission import Costs, DangerZone, Mission, Node, NodeType, Subset
from planner.plan import Leg, Plan, PlanState
from planner.speed import optimise_speeds


def test_a_bypassed_legs_pieces_share_its_time_along_the_flown_path():
    nodes = (Node("TOW", NodeType.TOW, (-30_000.0, -6000.0, 3000.0)),
             Node("ENU", NodeType.ENU, (-20_000.0, 1000.0, 3000.0)),
             Node("LW", NodeType.LW, (25_000.0, 1000.0, 3000.0)))
    subsets = (Subset("A", ("TOW",), True, ("B",)), Subset("B", ("ENU",), True, ("C",)),
               Subset("C", ("LW",), False, ()))
    m = Mission(nodes, subsets, (), (DangerZone("Z", (0.0, 0.0, 0.0), 8000.0, 1e-4),),
                (0.0, 0.0), Costs(), turn_bank_rad=math.radians(20.0), turn_tas_mps=55.0,
                flown_bypass=True)
    state = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0)
    perf = AnalyticPerformance()
    legs = (Leg(1), Leg(2, True))
    sol = optimise_speeds(m, state, perf, legs, gap_rel_tol=1e-8)
    plan = Plan(("TOW", "ENU", "LW"), (False, True), tuple(sol.durations_s), sol.g, 0.0)
    ev = evaluate(m, perf, state, plan)
    assert ev.feasible, ev.violations
    fp, leg_of = flight_plan_of(LocalFrame(43.0, 1.0), m, plan, ev, mission_start_sim_s=100.0)
    assert leg_of[0] == 0 and set(leg_of[1:]) == {1} and len(leg_of) > 3
    lengths = np.array(path_leg_lengths_m(fp, fp.turn_radius_m))
    times = np.diff([100.0, *(leg.arrival_time_s for leg in fp.legs)])
    speeds = lengths / times
    # calm air: each piece of the bypassed leg at the leg's ground speed (= its TAS)
    assert speeds[1:] == pytest.approx(ev.leg_tas_mps[1], rel=1e-4)
    assert fp.legs[-1].arrival_time_s == pytest.approx(100.0 + ev.arrival_s[-1])
