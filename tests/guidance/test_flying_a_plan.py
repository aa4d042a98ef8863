"""Guidance flies a plan in JSBSim: legs followed, altitudes held, times kept, and the fuel
the planner's leg model predicts from the performance table is what JSBSim burns."""

import math

import numpy as np
import pytest

from aircraft.performance import PerformanceTable
from bench.benchmarks.guidance_tracking import fly_case
from bench.benchmarks.plans import leg_lengths_m, reference_plan
from guidance.flight_plan import FlightPlan, FlightPlanError, LegTarget, check_flyable
from guidance.lateral import L1Settings
from planner.flight_path import turn_radius_m
from planner.leg_fuel import leg_fuel_kg

# five waypoints: turns of 45-113 deg, +-500 m, legs of 15-20 km
SHORT_KM = ((0.0, 0.0, 3000.0), (20.0, 0.0, 3000.0), (34.0, 14.0, 3500.0),
            (34.0, 34.0, 3500.0), (20.0, 28.0, 3000.0))


@pytest.fixture(scope="module")
def table():
    return PerformanceTable()


@pytest.fixture(scope="module")
def flown(table):
    plan = reference_plan(table, points_km=SHORT_KM, tas_mps=46.0)
    record, report = fly_case(table, plan)
    return plan, record, report


def test_all_waypoints_reached_in_order(flown):
    plan, record, report = flown
    assert record.finished
    assert [wp for wp, _ in record.arrivals] == list(range(1, len(plan.waypoints)))
    assert len(report) == len(plan.legs)


def test_tracking_within_the_issue_bounds(flown):
    _, _, report = flown
    for leg in report:
        assert leg.xtrack_rms_m < 30.0, leg
        assert leg.xtrack_max_m < 150.0, leg
        assert leg.alt_err_max_m < 20.0, leg
        assert leg.tas_err_max_kt < 1.5, leg
        assert abs(leg.arrival_error_s) < max(10.0, 0.005 * leg.duration_s), leg


def test_no_overshoot_past_a_waypoint_beyond_the_turn_radius(flown):
    # after each fly-by turn the aircraft may swing past the outgoing leg to the outside of
    # the turn, but by less than one turn radius (at the bank limit and the plan's speed)
    plan, record, _ = flown
    radius = turn_radius_m(plan.legs[0].tas_mps, L1Settings().bank_limit_rad)
    for leg in range(1, len(plan.legs)):
        xs = [s.xtrack_m for s in record.samples if s.leg == leg and s.in_turn]
        side = math.copysign(1.0, xs[0])  # inside of the turn, where the leg is joined from
        overshoot = max(0.0, max(-side * x for x in xs))
        assert overshoot < radius, (leg, overshoot, radius)


def test_planner_leg_fuel_matches_what_jsbsim_burns(flown, table):
    plan, record, report = flown
    mass = record.samples[0].fuel_kg + 204.0 + 512.0
    predicted = []
    for i, (leg, flown_leg) in enumerate(zip(plan.legs, report, strict=True)):
        a, b = plan.waypoints[i], plan.waypoints[i + 1]
        dz = b.alt_m - a.alt_m
        rate = leg.climb_rate_mps if dz > 0 else leg.descent_rate_mps
        fuel, _ = leg_fuel_kg(
            table, np.array([flown_leg.duration_s]), np.array([leg.tas_mps]), np.zeros(1),
            climb_s=np.array([abs(dz) / rate]),
            alt2_m=np.array([0.5 * (a.alt_m + b.alt_m), b.alt_m]),
            mass2_kg=np.array([mass, mass]),
            vs2_mps=np.array([math.copysign(rate, dz) if dz else 0.0, 0.0]))
        predicted.append(float(fuel[0]))
        mass -= fuel[0]
    flown_kg = sum(r.fuel_kg for r in report)
    assert flown_kg == pytest.approx(sum(predicted), rel=0.02)


def test_time_keeping_absorbs_a_late_schedule(table):
    # every planned arrival 90 s later than the plan's speed gives: guidance must slow down
    base = reference_plan(table, points_km=SHORT_KM[:3], tas_mps=50.0)
    late = FlightPlan(base.waypoints, tuple(
        LegTarget(tas_mps=leg.tas_mps, arrival_time_s=leg.arrival_time_s + 90.0 * (i + 1),
                  climb_rate_mps=leg.climb_rate_mps) for i, leg in enumerate(base.legs)))
    _, report = fly_case(table, late)
    assert abs(report[-1].arrival_error_s) < 10.0


def test_plan_outside_the_envelope_is_rejected_before_flight(table):
    base = reference_plan(table, points_km=SHORT_KM, tas_mps=46.0)
    lengths = leg_lengths_m(base.waypoints)
    too_fast = FlightPlan(base.waypoints, tuple(
        LegTarget(tas_mps=75.0) for _ in base.legs))
    with pytest.raises(FlightPlanError, match=r"leg WP0->WP1: too fast: TAS 75.0 m/s"):
        check_flyable(too_fast, table, mass_kg=1000.0, leg_lengths_m=lengths)
    steep = list(base.waypoints)
    steep[2] = type(steep[2])("WP2", steep[2].lat_deg, steep[2].lon_deg, 5000.0)
    with pytest.raises(FlightPlanError, match=r"leg WP1->WP2: too steep"):
        check_flyable(FlightPlan(tuple(steep), base.legs), table, mass_kg=1000.0,
                      leg_lengths_m=lengths)
