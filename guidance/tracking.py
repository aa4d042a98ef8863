"""Tracking report of a flight: per leg, how well guidance followed the plan. Shared with the
bench's planned-vs-flown comparison."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from guidance.flight_plan import FlightPlan

MPS_PER_KT = 1852.0 / 3600.0


@dataclass(frozen=True)
class TrackSample:
    """One recorded instant of a flight (SI)."""

    time_s: float
    leg: int
    xtrack_m: float
    in_turn: bool
    level: bool
    alt_m: float
    alt_cmd_m: float
    tas_mps: float
    tas_cmd_mps: float
    fuel_kg: float
    lat_deg: float = float("nan")
    lon_deg: float = float("nan")


@dataclass(frozen=True)
class LegReport:
    """Tracking figures of one leg; cross-track outside the turn zones, altitude on its level
    part, airspeed against the commanded TAS."""

    leg: int
    start: str
    end: str
    duration_s: float
    xtrack_rms_m: float
    xtrack_max_m: float
    alt_err_rms_m: float
    alt_err_max_m: float
    tas_err_rms_kt: float
    tas_err_max_kt: float
    arrival_time_s: float
    arrival_error_s: float | None
    fuel_kg: float


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x * x))) if x.size else math.nan


def _max_abs(x: np.ndarray) -> float:
    return float(np.max(np.abs(x))) if x.size else math.nan


def tracking_report(plan: FlightPlan, samples: Sequence[TrackSample],
                    arrivals: Sequence[tuple[int, float]], *, start_time_s: float,
                    settle_s: float = 60.0) -> list[LegReport]:
    """Per-leg report. Airspeed errors skip the first `settle_s` of each leg (the commanded TAS
    steps there); legs never reached are left out."""
    arrival_of = dict(arrivals)
    t = np.array([s.time_s for s in samples])
    leg = np.array([s.leg for s in samples])
    xt = np.array([s.xtrack_m for s in samples])
    turn = np.array([s.in_turn for s in samples])
    level = np.array([s.level for s in samples])
    alt_err = np.array([s.alt_m - s.alt_cmd_m for s in samples])
    tas_err = np.array([(s.tas_mps - s.tas_cmd_mps) / MPS_PER_KT for s in samples])
    fuel = np.array([s.fuel_kg for s in samples])
    reports = []
    t_prev = start_time_s
    for i, target in enumerate(plan.legs):
        if i + 1 not in arrival_of:
            break
        t_arr = arrival_of[i + 1]
        on = leg == i
        straight = on & ~turn
        settled = on & (t >= t_prev + settle_s)
        during = (t >= t_prev) & (t <= t_arr)
        fuel_used = float(np.interp(t_prev, t, fuel) - np.interp(t_arr, t, fuel))
        reports.append(LegReport(
            leg=i, start=plan.waypoints[i].name, end=plan.waypoints[i + 1].name,
            duration_s=t_arr - t_prev,
            xtrack_rms_m=_rms(xt[straight]), xtrack_max_m=_max_abs(xt[straight]),
            alt_err_rms_m=_rms(alt_err[on & level]), alt_err_max_m=_max_abs(alt_err[on & level]),
            tas_err_rms_kt=_rms(tas_err[settled & during]),
            tas_err_max_kt=_max_abs(tas_err[settled & during]),
            arrival_time_s=t_arr,
            arrival_error_s=(None if target.arrival_time_s is None
                             else t_arr - target.arrival_time_s),
            fuel_kg=fuel_used,
        ))
        t_prev = t_arr
    return reports
