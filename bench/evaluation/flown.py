"""Planned against flown, as a function of the flight record: per-leg rows by plan segment,
the mission's fuel and time, the outcome along the flown track, and the measures the checks
judge."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from aircraft.units import G0_MPS2, M_PER_FT, PA_PER_PSF
from bench.evaluation.checks import FlightMeasures, GlideMeasures, LandingMeasures
from bench.evaluation.legs import leg_rows, mission_planned, segments
from bench.evaluation.outcome import Outcome, outcome
from bench.evaluation.record import (
    FlightRecord,
    GlideRecord,
    TakeoffRecord,
    detection_delays_s,
)
from bench.sim.landing import ArrivalFlown

#: male.xml's wing reference area (m^2)
WING_AREA_M2 = 13.0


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


def arrival_row(a: ArrivalFlown, lw_id: str) -> dict:
    """One approach and landing as a per-leg comparison row (the LW, or where a go-around
    ended, to the runway): planned from that point, flown to the stop or the go-around's end."""
    f = a.landing
    time_flown = f.end_sim_s - a.start_sim_s
    return {"plan": None, "from": lw_id, "to": a.arrival.runway_id,
            "fuel_planned_kg": a.arrival.fuel_kg, "fuel_flown_kg": a.fuel_start_kg - f.fuel_end_kg,
            "time_planned_s": a.arrival.time_s, "time_flown_s": time_flown,
            "arrival_error_s": time_flown - a.arrival.time_s if f.stopped else None,
            "xtrack_rms_m": None, "xtrack_max_m": f.max_rollout_xtrack_m
            if math.isfinite(f.max_rollout_xtrack_m) else None, "alt_err_rms_m": None,
            "tas_err_rms_kt": None, "tas_plan_err_rms_kt": None, "turn_excess_deg": None,
            "cut": not f.stopped}


def landing_measures(a: ArrivalFlown) -> LandingMeasures:
    """The last landing's figures the checks judge: the touchdown zone of its runway, the
    gear's limit sink rate at the landing mass (`gear_limit_sink_mps`), a quarter of the
    runway's width for the centreline."""
    f, rw = a.landing, a.arrival.runway
    return LandingMeasures(
        touchdown_along_m=f.touchdown_along_m, touchdown_zone_m=rw.touchdown_zone_m(),
        sink_rate_mps=f.touchdown_sink_mps if math.isfinite(f.touchdown_sink_mps) else math.inf,
        sink_limit_mps=gear_limit_sink_mps(a.landing_mass_kg),
        centreline_m=abs(f.touchdown_xtrack_m) if math.isfinite(f.touchdown_xtrack_m)
        else math.inf, centreline_limit_m=rw.width_m / 4.0,
        stopped_on_runway=f.stopped_on_runway)


def gear_limit_sink_mps(mass_kg: float, wing_area_m2: float = WING_AREA_M2) -> float:
    """The limit descent velocity a light aeroplane's landing gear is designed for (m/s):
    V = 4.4 (W/S)^(1/4) ft/s, W/S in lb/ft^2, not less than 7 nor more than 10 ft/s (14 CFR
    23.473(d) before the 2017 rewrite; CS-23.473(d) alike)."""
    w_over_s_psf = mass_kg * G0_MPS2 / wing_area_m2 / PA_PER_PSF
    return min(max(4.4 * w_over_s_psf ** 0.25, 7.0), 10.0) * M_PER_FT


def glide_measures(g: GlideRecord) -> GlideMeasures:
    """The glide judged: reached when abeam the field at or above the approach height; the
    height error abeam the field (flown - predicted arrival), else where the glide ended on its
    straight (the flown altitude against the predicted one that far along)."""
    reached = g.arrival_alt_m is not None and g.arrival_alt_m >= g.approach_alt_m
    if g.arrival_alt_m is not None:
        error = g.arrival_alt_m - g.predicted_arrival_alt_m
    else:
        error = g.end_alt_m - g.predicted_alt_at_m(g.distance_m - g.end_distance_m)
    return GlideMeasures(predicted_reachable=g.reachable, reached=reached,
                         height_error_m=error)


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
    if rec.glide is not None:  # the powered plans are compared up to the glide's take-over
        end_t = rec.glide.start_sim_s
    last = rec.landings[-1] if rec.landings else None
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
    fuel_end = float(np.interp(end_t, times, fuel_t))
    fuel_min = min(fuel_t)
    if last is not None and landing is not None:  # the reserve is judged at the LW, as the
        # planner plans it; the arrival's fuel is the landing's (`bench run --json` landing)
        fuel_min = min(f for t, f in zip(times, fuel_t, strict=True) if t <= landing + 1e-6)
    if last is not None:  # the arrival after the LW: each attempt's own prediction (a
        # go-around's approach, flown, counts as planned: no plan can know it)
        lw_id = rec.plans[-1].plan.node_ids[-1]
        for a in rec.landings:
            legs = (*legs, (clock.mission_s(a.landing.end_sim_s), arrival_row(a, lw_id)))
            lw_id = a.arrival.runway_id
        for a in rec.landings[:-1]:
            fuel_planned += a.fuel_start_kg - a.landing.fuel_end_kg
            end_planned += a.landing.end_sim_s - a.start_sim_s
        fuel_planned += last.arrival.fuel_kg
        end_planned += last.arrival.time_s
        landed = landed and last.landing.stopped
        end_t = last.landing.end_sim_s
        fuel_end = last.landing.fuel_end_kg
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
        landed=landed, fuel_min_kg=fuel_min, worst_window_s=worst_window,
        exposure_planned=expo_planned, exposure_flown=rec.exposure,
        fuel_planned_kg=fuel_planned,
        fuel_flown_kg=fuel_start - fuel_end,
        duration_planned_s=end_planned, duration_flown_s=clock.mission_s(end_t),
        replans=sum(1 for r in rec.replans if not r.superseded),
        fallback_unsafe=rec.fallback_unsafe, supervised=supervised,
        detection_delays_s=tuple((f.event.id, d) for f, d, _ in
                                 detection_delays_s(rec.failures, rec.alarm_times_s)),
        landing=None if last is None or not last.landing.stopped else landing_measures(last),
        glide=None if rec.glide is None else dataclasses.replace(
            glide_measures(rec.glide), landing_attempted=bool(rec.landings)),
        takeoff_liftoff_m=None if to is None else (to.flown.liftoff_along_m,
                                                   to.runway_length_m))
    return FlownMission(legs, measures, out)
