"""Guidance flies the planner's fly-by path: a point mass guided through a plan covers, between
arrivals, the leg lengths `planner.flight_path` prices, and stays on the turn circles; a plan
without a radius gets the one of its fastest TAS and the wind its times imply."""

import dataclasses
import math

import numpy as np
import pytest

from aircraft.performance import PerformanceTable
from bench.benchmarks.plans import reference_plan
from guidance.flight_plan import FlightPlan
from guidance.frames import LocalFrame
from guidance.guide import Guidance, GuidanceInput
from guidance.path import path_leg_lengths_m
from guidance.turns import plan_wind_en_mps
from planner.flight_path import turn_radius_m

G = 9.80665
SHORT_KM = ((0.0, 0.0, 3000.0), (20.0, 0.0, 3000.0), (34.0, 14.0, 3000.0),
            (34.0, 34.0, 3000.0), (20.0, 28.0, 3000.0), (8.0, 36.0, 3000.0))


def unit(course):
    return np.array([math.sin(course), math.cos(course)])


def fly_point_mass(plan: FlightPlan, *, tas=45.0, dt=0.1, lag_s=1.0, heading_rad=None):
    """A coordinated-turn point mass at constant TAS in calm air, its bank following guidance's
    with a first-order lag; returns (path distance at each arrival, worst |xtrack| in turns)."""
    w0 = plan.waypoints[0]
    frame = LocalFrame(w0.lat_deg, w0.lon_deg)
    g = Guidance(plan)
    first = LocalFrame(w0.lat_deg, w0.lon_deg).to_enu(plan.waypoints[1].lat_deg,
                                                       plan.waypoints[1].lon_deg, 0.0)
    heading = math.atan2(first[0], first[1]) if heading_rad is None else heading_rad
    pos, bank, flown, t = np.zeros(2), 0.0, 0.0, 0.0
    at_arrival, worst_turn = [], 0.0
    while not g.finished and t < 5000.0:
        lat, lon, _ = frame.to_geodetic(pos[0], pos[1], 0.0)
        vel = tas * unit(heading)
        sp = g.update(GuidanceInput(t, lat, lon, 3000.0, vel[1], vel[0], tas, 900.0))
        while len(at_arrival) < len(g.arrivals):
            at_arrival.append(flown - tas * (t - g.arrivals[len(at_arrival)][1]))
        if sp.in_turn:
            worst_turn = max(worst_turn, abs(sp.xtrack_m))
        bank += (sp.bank_rad - bank) * dt / lag_s
        heading += G * math.tan(bank) / tas * dt
        pos = pos + vel * dt
        flown += tas * dt
        t += dt
    return np.array(at_arrival), worst_turn


def test_point_mass_flies_the_priced_leg_lengths():
    table = PerformanceTable()
    plan = reference_plan(table, points_km=SHORT_KM, tas_mps=45.0, timed=False)
    assert plan.turn_radius_m == pytest.approx(turn_radius_m(45.0, math.radians(20.0)))
    at_arrival, worst_turn = fly_point_mass(plan)
    priced = path_leg_lengths_m(plan, plan.turn_radius_m)
    assert len(at_arrival) == len(priced)
    flown = np.diff(np.concatenate([[0.0], at_arrival]))
    assert flown == pytest.approx(priced, rel=2e-3)  # bank lag: metres per turn
    assert worst_turn < 15.0
    straight = path_leg_lengths_m(plan, 0.0)
    assert sum(priced) < sum(straight) - 500.0  # the turns cut the corners


def test_implied_wind_recovers_the_wind_of_the_triangle():
    rng = np.random.default_rng(3)
    wind = np.array([9.0, -4.0])
    courses = rng.uniform(-math.pi, math.pi, 6)
    tas = rng.uniform(40.0, 55.0, 6)
    gs = []
    for c, v in zip(courses, tas, strict=True):
        u = unit(c)
        cross = u[0] * wind[1] - u[1] * wind[0]
        gs.append(float(wind @ u) + math.sqrt(v * v - cross * cross))
    assert plan_wind_en_mps(courses, gs, tas) == pytest.approx(tuple(wind), abs=1e-9)
    assert plan_wind_en_mps(courses[:2], gs[:2], tas[:2]) == (0.0, 0.0)  # too few legs
    assert plan_wind_en_mps([0.2] * 4, gs[:4], tas[:4]) == (0.0, 0.0)  # one course
    noisy = np.array(gs) + np.array([0.0, 3.0, 0.0, -3.0, 0.0, 2.0])
    assert plan_wind_en_mps(courses, noisy, tas) == (0.0, 0.0)  # not one wind


@pytest.mark.parametrize("heading_deg", [150.0, -100.0, 260.0])
def test_a_plan_that_starts_off_course_flies_the_priced_start_turn(heading_deg):
    table = PerformanceTable()
    base = reference_plan(table, points_km=SHORT_KM, tas_mps=45.0, timed=False)
    plan = dataclasses.replace(base, start_course_rad=math.radians(heading_deg))
    at_arrival, worst_turn = fly_point_mass(plan, heading_rad=math.radians(heading_deg))
    priced = path_leg_lengths_m(plan, plan.turn_radius_m)
    assert priced[0] > path_leg_lengths_m(base, base.turn_radius_m)[0]  # the turn costs path
    flown = np.diff(np.concatenate([[0.0], at_arrival]))
    assert flown == pytest.approx(priced, rel=2e-3)  # no loop beyond the planned turn
    assert worst_turn < 15.0


def test_a_plan_without_radius_gets_its_speed_and_implied_wind():
    table = PerformanceTable()
    frm = math.radians(250.0)
    timed = reference_plan(table, scale=1.4, wind_mps=15.0, wind_from_rad=frm)
    bare = FlightPlan(timed.waypoints, timed.legs)  # the same plan, radius not given
    bank = math.radians(25.0) * 0.8
    fastest = max(leg.tas_mps for leg in timed.legs)
    assert Guidance(bare).turn_radius_m == pytest.approx(
        turn_radius_m(fastest + 15.0, bank), rel=0.02)
    untimed = FlightPlan(bare.waypoints, tuple(type(leg)(leg.tas_mps) for leg in bare.legs))
    assert Guidance(untimed).turn_radius_m == pytest.approx(turn_radius_m(fastest, bank))
    assert Guidance(timed).turn_radius_m == timed.turn_radius_m
