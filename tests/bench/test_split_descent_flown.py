"""Planned is flown on a split descent (issue #12): the engine at 60 % volumetric efficiency,
the planner given the maximum-speed factor awareness estimated at that power (0.6956, alarm of
`bench run` on replan_power's mission at power_fraction 0.6, seed 0), so that no single TAS
fits the 3,000 -> 1,500 m leg; JSBSim flies the plan through guidance and burns, per leg and
in total, what the evaluator planned, within the gated scenarios' default tolerances."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aircraft.flight import start_trimmed
from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft
from bench.onboard.flight_plans import flight_plan_of
from bench.scenario.spec import Checks
from bench.sim.loop import fly_plan
from guidance.frames import LocalFrame
from guidance.guide import Guidance
from guidance.tracking import tracking_report
from planner.changes import DegradedPerformance
from planner.evaluate import evaluate
from planner.mission import Costs, Mission, Node, NodeType, Subset
from planner.plan import Leg, Plan, PlanState
from planner.speed import optimise_speeds

pytestmark = pytest.mark.slow

ESTIMATED_MAX_TAS_FACTOR = 0.6956
POWER_FRACTION = 0.6
FUEL_KG, PAYLOAD_KG, EMPTY_KG = 270.0, 204.0, 512.0


@pytest.fixture(scope="module")
def flown():
    table = PerformanceTable()
    perf = DegradedPerformance(table, max_tas_factor=ESTIMATED_MAX_TAS_FACTOR)
    east_km, alts = (0.0, 30.0, 110.0, 130.0), (3000.0, 3000.0, 1500.0, 1500.0)
    names = ("A", "B", "C", "D")
    nodes = tuple(Node(nm, NodeType.LW if k == 3 else (NodeType.TOW if k == 0 else NodeType.TW),
                       (1e3 * e, 0.0, a))
                  for k, (nm, e, a) in enumerate(zip(names, east_km, alts, strict=True)))
    subsets = tuple(Subset(f"W{nm}", (nm,), True, (f"W{names[k + 1]}",) if k < 3 else ())
                    for k, nm in enumerate(names))
    mission = Mission(nodes, subsets, reserve_fuel_kg=30.0,
                      costs=Costs(price=1e6, fuel_per_kg=10.0, time_per_s=1.0))
    state = PlanState("A", fuel_kg=FUEL_KG, mass_kg=EMPTY_KG + PAYLOAD_KG + FUEL_KG)
    sol = optimise_speeds(mission, state, perf, (Leg(1), Leg(2), Leg(3)))
    vert = tuple(float(v) for v in sol.problem.vertical_tas_mps)
    plan = Plan(names, (False,) * 3, tuple(float(t) for t in sol.durations_s), sol.g, 0.0, vert)
    ev = evaluate(mission, perf, state, plan)
    assert ev.feasible, ev.violations
    frame = LocalFrame(43.6, 1.4)
    ac = Aircraft()
    lat, lon, _ = frame.to_geodetic(0.0, 0.0, 0.0)
    start_trimmed(ac, lat_rad=math.radians(float(lat)), lon_rad=math.radians(float(lon)),
                  alt_m=3000.0, tas_mps=ev.leg_tas_mps[0], heading_rad=math.pi / 2,
                  fuel_kg=FUEL_KG, payload_kg=PAYLOAD_KG)
    ac.set_power_fraction(POWER_FRACTION)
    fp, _ = flight_plan_of(frame, mission, plan, ev, mission_start_sim_s=ac.time_s)
    rec = fly_plan(ac, Guidance(fp, envelope=table), guidance_hz=5.0)
    report = tracking_report(fp, rec.samples, rec.arrivals, start_time_s=rec.start_time_s)
    return plan, ev, rec, report


def test_the_descent_is_split(flown):
    plan, ev, _, _ = flown
    assert np.isfinite(plan.vertical_tas_mps[1]) and not np.isfinite(plan.vertical_tas_mps[0])
    table = PerformanceTable()
    mass = ev.mass_end_kg
    # the level TAS lies below the 3,000 m minimum: no single TAS could fly this leg
    assert ev.leg_tas_mps[1] < table.tas_limits_mps(3000.0, mass)[0] <= ev.leg_vertical_tas_mps[1]


def test_split_descent_flown_as_planned(flown):
    plan, ev, rec, report = flown
    assert rec.finished and len(report) == 3
    checks = Checks()
    planned_fuel, flown_fuel = ev.fuel_kg, sum(r.fuel_kg for r in report)
    assert flown_fuel == pytest.approx(planned_fuel, rel=checks.fuel_rel_tol)
    planned_s, flown_s = ev.duration_s, report[-1].arrival_time_s - rec.start_time_s
    assert flown_s == pytest.approx(planned_s, rel=checks.time_rel_tol)
    descent = report[1]
    assert descent.fuel_kg == pytest.approx(ev.leg_fuel_kg[1], rel=checks.fuel_rel_tol)
    assert descent.duration_s == pytest.approx(plan.durations_s[1], rel=checks.time_rel_tol)
