"""Fly-by turns in wind against the calm-air fillet and a brute-force integration of a
constant-bank turn drifting with the air mass; the wind a timed plan implies against the wind
the plan was built with."""

import math

import numpy as np
import pytest

from aircraft.performance import PerformanceTable
from bench.benchmarks.plans import reference_plan
from guidance.guide import Guidance
from guidance.lateral import turn_radius_m
from guidance.turns import crab_heading_rad, fly_by_turn, plan_wind_en_mps

G = 9.80665
BANK = math.radians(20.0)


def unit(course):
    return np.array([math.sin(course), math.cos(course)])


@pytest.mark.parametrize("dchi_deg", [-120.0, -45.0, 30.0, 90.0, 140.0])
def test_calm_turn_is_the_fillet(dchi_deg):
    dchi = math.radians(dchi_deg)
    turn = fly_by_turn(50.0, 0.3, 0.3 + dchi, (0.0, 0.0), BANK)
    r = turn_radius_m(50.0, BANK)
    assert turn.lead_m == pytest.approx(r * math.tan(abs(dchi) / 2), rel=1e-9)
    assert turn.arc_m == pytest.approx(r * abs(dchi), rel=1e-4)
    assert turn.half_arc_m == pytest.approx(r * abs(dchi) / 2, rel=0.02)
    assert turn.duration_s == pytest.approx(r * abs(dchi) / 50.0, rel=1e-9)


@pytest.mark.parametrize("course_in, course_out", [(0.0, 1.5), (1.6, 0.2), (3.0, 4.9),
                                                   (-0.5, 1.8)])
@pytest.mark.parametrize("wind_from_deg", [0.0, 100.0, 225.0])
def test_wind_turn_ends_on_the_outbound_leg(course_in, course_out, wind_from_deg):
    tas, speed = 45.0, 15.0
    frm = math.radians(wind_from_deg)
    wind = np.array([-speed * math.sin(frm), -speed * math.cos(frm)])
    turn = fly_by_turn(tas, course_in, course_out, wind, BANK)
    # integrate the turn: start `lead` before the waypoint (at the origin), crabbed onto the
    # inbound course, heading swept at g tan(bank) / V until the outbound crab heading
    psi = crab_heading_rad(course_in, tas, wind)
    psi_end = crab_heading_rad(course_out, tas, wind)
    sign = math.copysign(1.0, math.atan2(math.sin(course_out - course_in),
                                         math.cos(course_out - course_in)))
    pos = -turn.lead_m * unit(course_in)
    dt, travelled, closest = 0.01, 0.0, (math.inf, 0.0)
    rate = G * math.tan(BANK) / tas
    while sign * math.atan2(math.sin(psi_end - psi), math.cos(psi_end - psi)) > 0:
        vel = tas * unit(psi) + wind
        pos = pos + vel * dt
        travelled += float(np.hypot(*vel)) * dt
        closest = min(closest, (float(np.hypot(*pos)), travelled))
        psi += sign * rate * dt
    u_out = unit(course_out)
    xtrack = float(u_out[0] * pos[1] - u_out[1] * pos[0])
    assert abs(xtrack) < 2.0  # ended on the outbound leg through the waypoint
    assert float(pos @ u_out) > -1.0  # past the waypoint's abeam point, not short of it
    assert closest[1] == pytest.approx(turn.half_arc_m, abs=0.02 * turn.arc_m)
    assert travelled == pytest.approx(turn.arc_m, rel=0.01)


def test_crab_heading_makes_good_the_course():
    wind = np.array([8.0, -11.0])
    for course in np.linspace(-3.0, 3.0, 13):
        psi = crab_heading_rad(course, 40.0, wind)
        ground = 40.0 * unit(psi) + wind
        u = unit(course)
        assert abs(u[0] * ground[1] - u[1] * ground[0]) < 1e-9
        assert ground @ u > 0


def test_tailwind_turn_needs_a_longer_lead_than_a_headwind_turn():
    wind = (0.0, -15.0)  # from the north
    downwind = fly_by_turn(45.0, math.pi, math.pi / 2, wind, BANK)  # southbound, turn east
    upwind = fly_by_turn(45.0, 0.0, math.pi / 2, wind, BANK)  # northbound, turn east
    calm = fly_by_turn(45.0, 0.0, math.pi / 2, (0.0, 0.0), BANK)
    assert downwind.lead_m > calm.lead_m > upwind.lead_m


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


def test_guidance_reads_the_wind_from_a_timed_plan():
    table = PerformanceTable()
    frm = math.radians(250.0)
    plan = reference_plan(table, scale=1.4, wind_mps=15.0, wind_from_rad=frm)
    wind = Guidance(plan).wind_en_mps
    assert wind == pytest.approx((-15.0 * math.sin(frm), -15.0 * math.cos(frm)), abs=0.3)
    untimed = reference_plan(table, scale=1.4, timed=False)
    assert Guidance(untimed).wind_en_mps == (0.0, 0.0)
