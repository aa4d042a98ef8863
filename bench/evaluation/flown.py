"""Planned against flown, as a function of the flight record: per-leg rows by plan segment,
the mission's fuel and time, the outcome along the flown track, and the measures the checks
judge."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bench.evaluation.checks import FlightMeasures
from bench.evaluation.legs import leg_rows, mission_planned, segments
from bench.evaluation.outcome import Outcome, outcome
from bench.evaluation.record import FlightRecord, TakeoffRecord, detection_delays_s


@dataclass(frozen=True)
class FlownMission:
    """The flight judged: per-leg rows (with the mission time they end), the measures the
    checks use, and the outcome (profits, survival)."""

    legs: tuple[tuple[float, dict], ...]
    measures: FlightMeasures
    outcome: Outcome


def takeoff_row(to: TakeoffRecord) -> dict:
    """The take-off as the per-leg comparison's first row (runway to climb-out point); its
    tracking figures are the centreline's on the ground."""
    f = to.flown
    return {"plan": None, "from": to.runway_id, "to": to.tow_id,
            "fuel_planned_kg": to.planned_fuel_kg, "fuel_flown_kg": f.fuel_kg,
            "time_planned_s": to.planned_time_s, "time_flown_s": f.time_s,
            "arrival_error_s": f.time_s - to.planned_time_s, "xtrack_rms_m": None,
            "xtrack_max_m": f.max_xtrack_on_ground_m, "alt_err_rms_m": None,
            "tas_err_rms_kt": None, "tas_plan_err_rms_kt": None, "turn_excess_deg": None,
            "cut": False}


def judge_flight(rec: FlightRecord, *, window_tol_s: float, supervised: bool) -> FlownMission:
    """Compare the flight with its plans; `window_tol_s` is how far outside a window an
    arrival still counts for profit (the scenario's time-window tolerance)."""
    clock = rec.clock
    samples = rec.samples
    times = [s.time_s for s in samples]
    fuel_t = [s.fuel_kg for s in samples]
    landing = rec.landing_sim_s()
    landed = rec.finished and landing is not None
    end_t = landing if landing is not None else rec.end_sim_s
    segs = segments(rec.plans, clock, end_t, landed)
    legs = tuple((seg.end_s, row) for seg in segs
                 for row in leg_rows(seg, samples, rec.arrivals, clock))
    fuel_planned, end_planned, expo_planned = mission_planned(segs)
    fuel_start = samples[0].fuel_kg
    to = rec.takeoff
    if to is not None:  # the take-off is the mission's first part: planned and flown
        fuel_planned += to.planned_fuel_kg
        fuel_start = to.flown.fuel_start_kg
        legs = ((clock.mission_s(to.flown.end_sim_s), takeoff_row(to)), *legs)
    worst_window = 0.0
    for k, wp, t in rec.arrivals:
        p = rec.plans[k]
        node = p.node_of_waypoint(wp)
        if node is None:
            continue
        lo, hi = p.mission.windows_s[p.mission.index[p.plan.node_ids[node]]]
        worst_window = max(worst_window, lo - clock.mission_s(t), clock.mission_s(t) - hi)
    first = rec.plans[0].state
    out = outcome(rec.plans, rec.arrivals, clock, rec.exposure_at,
                  first.p_alive * math.exp(-expo_planned), window_tol_s=window_tol_s)
    measures = FlightMeasures(
        landed=landed, fuel_min_kg=min(fuel_t), worst_window_s=worst_window,
        exposure_planned=expo_planned, exposure_flown=rec.exposure,
        fuel_planned_kg=fuel_planned,
        fuel_flown_kg=fuel_start - float(np.interp(end_t, times, fuel_t)),
        duration_planned_s=end_planned, duration_flown_s=clock.mission_s(end_t),
        replans=sum(1 for r in rec.replans if not r.superseded),
        fallback_unsafe=rec.fallback_unsafe, supervised=supervised,
        detection_delays_s=tuple((f.event.id, d) for f, d, _ in
                                 detection_delays_s(rec.failures, rec.alarm_times_s)))
    return FlownMission(legs, measures, out)
