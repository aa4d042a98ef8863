"""The checks are a function of what was measured: the same flight re-judged under other
tolerances passes above its measured error and fails below it, without flying again."""

from __future__ import annotations

import dataclasses
import math

from bench.clock import MissionClock
from bench.evaluation.checks import FlightMeasures, flight_checks
from bench.evaluation.record import detection_delays_s
from bench.scenario import Checks, Expectations
from bench.sim.world import FailureOnset

MEASURED = FlightMeasures(
    landed=True, fuel_min_kg=41.0, worst_window_s=-5.0, exposure_planned=0.010,
    exposure_flown=0.0104, fuel_planned_kg=50.0, fuel_flown_kg=51.2, duration_planned_s=8000.0,
    duration_flown_s=8004.0, replans=1, fallback_unsafe=False, supervised=True,
    detection_delays_s=(("LEAK1", 120.0),))


def _by_name(checks):
    return {c.name: c for c in checks}


def test_tolerances_either_side_of_the_measured_errors():
    fuel_err = abs(51.2 - 50.0) / 50.0  # 2.4 %
    time_err = 4.0 / 8000.0
    for factor, passed in ((0.5, False), (2.0, True)):
        c = _by_name(flight_checks(
            MEASURED, reserve_kg=30.0,
            checks=Checks(fuel_rel_tol=factor * fuel_err, time_rel_tol=factor * time_err),
            expect=Expectations()))
        assert c["mission_fuel_error"].passed is passed
        assert c["mission_time_error"].passed is passed
        assert math.isclose(c["mission_fuel_error"].value, 100 * fuel_err)


def test_reserve_exposure_replans_and_detection_against_their_limits():
    c = _by_name(flight_checks(MEASURED, reserve_kg=41.5, checks=Checks(),
                               expect=Expectations(replans_min=2, detection_delay_max_s=100.0)))
    assert not c["fuel_reserve"].passed and c["fuel_reserve"].value == 41.0
    assert c["danger_exposure"].passed  # 0.0104 <= 0.010 * 1.1 + 1e-4
    assert not c["replan_count"].passed
    assert not c["detection_delay[LEAK1]"].passed
    assert c["safe_plan_held"].passed
    unsupervised = dataclasses.replace(MEASURED, supervised=False)
    names = [x.name for x in flight_checks(unsupervised, reserve_kg=30.0, checks=Checks(),
                                           expect=Expectations())]
    assert "replan_count" not in names and "safe_plan_held" not in names


def test_a_failure_is_detected_by_the_first_alarm_at_or_after_its_onset():
    leak = FailureOnset(event=None, onset_s=100.0)  # the rule does not look at the event
    late = FailureOnset(event=None, onset_s=500.0)
    never = FailureOnset(event=None, onset_s=900.0)
    alarms = (50.0, 160.0, 520.0)
    got = detection_delays_s((leak, late, never), alarms)
    assert [(d, i) for _, d, i in got] == [(60.0, 1), (20.0, 2), (math.inf, None)]


def test_mission_clock_converts_both_ways():
    clock = MissionClock(12.5)
    assert clock.mission_s(112.5) == 100.0
    assert clock.sim_s(100.0) == 112.5
