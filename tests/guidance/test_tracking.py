"""The tracking report's turn and speed figures on synthetic samples whose answer is known:
a fly-by turn flown as planned, the same turn with a full loop, and the TAS against the plan."""

import math

import numpy as np
import pytest

from guidance.flight_plan import FlightPlan, LegTarget, Waypoint
from guidance.frames import LocalFrame
from guidance.tracking import TrackSample, partial_leg_figures, tracking_report

FRAME = LocalFrame(43.0, 1.0)


def plan_with_right_angle() -> FlightPlan:
    """North 20 km, then east 20 km: a 90 deg right turn at WP1, radius 1 km."""
    pts = [(0.0, 0.0), (0.0, 20000.0), (20000.0, 20000.0)]
    wps = tuple(Waypoint(f"WP{i}", *FRAME.to_geodetic(e, n, 0.0)[:2], 3000.0)
                for i, (e, n) in enumerate(pts))
    return FlightPlan(wps, (LegTarget(50.0), LegTarget(50.0)), turn_radius_m=1000.0)


def samples(turn_deg: float, *, tas=50.0, dt=1.0):
    """Leg 0 straight north, a turn of `turn_deg` (right) around t = 400 s, then straight east
    on leg 1: the track as it would be flown, TAS constant."""
    out, t = [], 0.0
    turn_s = math.radians(turn_deg) * 1000.0 / tas
    t0 = 400.0 - 0.5 * turn_s
    while t < 800.0:
        if t < t0:
            track, in_turn = 0.0, False
        elif t < t0 + turn_s:
            track, in_turn = (t - t0) / turn_s * math.radians(turn_deg), True
        else:
            track, in_turn = math.radians(90.0), False
        out.append(TrackSample(time_s=t, leg=0 if t < 400.0 else 1, xtrack_m=0.0,
                               in_turn=in_turn, level=True, alt_m=3000.0, alt_cmd_m=3000.0,
                               tas_mps=tas, tas_cmd_mps=tas, fuel_kg=100.0 - 0.001 * t,
                               track_rad=(track + math.pi) % (2 * math.pi) - math.pi))
        t += dt
    return out


@pytest.mark.parametrize(("flown_deg", "excess_deg"), [(90.0, 0.0), (450.0, 360.0)])
def test_turn_excess_is_the_turn_flown_beyond_the_planned_one(flown_deg, excess_deg):
    plan = plan_with_right_angle()
    report = tracking_report(plan, samples(flown_deg), [(1, 400.0), (2, 800.0)],
                             start_time_s=0.0)
    assert report[0].turn_excess_deg == pytest.approx(0.0, abs=1e-9)  # no turn at the start
    assert report[1].turn_excess_deg == pytest.approx(excess_deg, abs=1.5)


def test_tas_against_the_plan_not_the_set_point():
    plan = plan_with_right_angle()
    fast = [TrackSample(**{**s.__dict__, "tas_mps": 52.0, "tas_cmd_mps": 52.0})
            for s in samples(90.0)]
    report = tracking_report(plan, fast, [(1, 400.0), (2, 800.0)], start_time_s=0.0)
    assert report[0].tas_err_rms_kt == pytest.approx(0.0)
    assert report[0].tas_plan_err_rms_kt == pytest.approx(2.0 * 3600 / 1852)


def test_a_cut_leg_reports_what_was_flown():
    plan = plan_with_right_angle()
    fig = partial_leg_figures(plan, samples(90.0), 1, from_s=400.0, to_s=600.0)
    assert fig["xtrack_rms_m"] == 0.0 and fig["fuel_kg"] == pytest.approx(0.2)
    assert fig["turn_excess_deg"] == pytest.approx(0.0, abs=1.5)
    assert np.isfinite(fig["tas_plan_err_rms_kt"])
