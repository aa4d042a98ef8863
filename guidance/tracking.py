"""Tracking report of a flight: per leg, how well guidance followed the plan. Shared with the
bench's planned-vs-flown comparison."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from guidance.flight_plan import FlightPlan
from guidance.path import PathLeg, plan_path

MPS_PER_KT = 1852.0 / 3600.0
#: A turn ends once the ground track is within this of the new leg's course (deg): what is
#: flown after the planned arc until then (an overshoot, a loop) counts as turn flown.
CAPTURED_WITHIN_DEG = 5.0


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
    track_rad: float = float("nan")  # ground track, from true north


@dataclass(frozen=True)
class LegReport:
    """Tracking figures of one leg; cross-track outside the turn zones, altitude on its level
    part, airspeed against the commanded TAS and against the plan's, and the turn at the leg's
    start flown beyond the planned one (deg; negative: less)."""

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
    tas_plan_err_rms_kt: float = math.nan
    turn_excess_deg: float = math.nan


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x * x))) if x.size else math.nan


def _max_abs(x: np.ndarray) -> float:
    return float(np.max(np.abs(x))) if x.size else math.nan


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2.0 * np.pi) - np.pi


class _Columns:
    """The samples as arrays, once."""

    def __init__(self, samples: Sequence[TrackSample]):
        self.t = np.array([s.time_s for s in samples])
        self.leg = np.array([s.leg for s in samples])
        self.xt = np.array([s.xtrack_m for s in samples])
        self.turn = np.array([s.in_turn for s in samples], dtype=bool)
        self.level = np.array([s.level for s in samples], dtype=bool)
        self.alt_err = np.array([s.alt_m - s.alt_cmd_m for s in samples])
        self.tas = np.array([s.tas_mps for s in samples])
        self.tas_err = (self.tas - np.array([s.tas_cmd_mps for s in samples])) / MPS_PER_KT
        self.fuel = np.array([s.fuel_kg for s in samples])
        self.track = np.array([s.track_rad for s in samples])


def _turn_flown_rad(c: _Columns, t_from: float, t_to: float, course_rad: float) -> float:
    """Track change flown in the turn that starts near `t_from`: over the in-turn run there,
    then on until the track is within `CAPTURED_WITHIN_DEG` of the leg's course (rad,
    signed), before `t_to`."""
    idx = np.nonzero((c.t >= t_from - 1e-6) & (c.t <= t_to + 1e-6))[0]
    if idx.size < 2 or not np.all(np.isfinite(c.track[idx])):
        return math.nan
    # the in-turn run around t_from (it began in the previous leg for a fly-by turn)
    k = int(idx[0])
    start = k
    while start > 0 and c.turn[start - 1]:
        start -= 1
    end = k
    while end + 1 < len(c.t) and c.turn[end + 1]:
        end += 1
    within = math.radians(CAPTURED_WITHIN_DEG)
    while (end + 1 < len(c.t) and c.t[end + 1] <= t_to
           and abs(_wrap(np.array([c.track[end] - course_rad]))[0]) > within):
        end += 1
    if end == start and not c.turn[start]:
        return 0.0  # no turn there
    # from the last sample before the turn to the first after it
    start, end = max(start - 1, 0), min(end + 1, len(c.t) - 1)
    return float(np.sum(_wrap(np.diff(c.track[start:end + 1]))))


def _planned_turn_rad(path: Sequence[PathLeg] | None, i: int) -> float:
    if path is None:
        return math.nan
    leg = path[i]
    return leg.entry.change_rad if leg.entry is not None else leg.turn_in.change_rad


def _figures(plan: FlightPlan, c: _Columns, i: int, t_from: float, t_to: float,
             settle_s: float, path: Sequence[PathLeg] | None) -> dict:
    """Tracking figures of leg i flown from t_from to t_to."""
    on = (c.leg == i) & (c.t >= t_from - 1e-6) & (c.t <= t_to + 1e-6)
    straight = on & ~c.turn
    settled = on & (c.t >= t_from + settle_s)
    planned_tas = plan.legs[i].tas_mps
    excess = math.nan
    if path is not None and i < len(path):
        planned_turn = _planned_turn_rad(path, i)
        flown_turn = _turn_flown_rad(c, t_from, t_to, path[i].course_rad)
        excess = math.degrees(abs(flown_turn) - abs(planned_turn))
    return {
        "xtrack_rms_m": _rms(c.xt[straight]), "xtrack_max_m": _max_abs(c.xt[straight]),
        "alt_err_rms_m": _rms(c.alt_err[on & c.level]),
        "alt_err_max_m": _max_abs(c.alt_err[on & c.level]),
        "tas_err_rms_kt": _rms(c.tas_err[settled]), "tas_err_max_kt": _max_abs(c.tas_err[settled]),
        "tas_plan_err_rms_kt": _rms((c.tas[settled] - planned_tas) / MPS_PER_KT),
        "turn_excess_deg": excess,
        "fuel_kg": float(np.interp(t_from, c.t, c.fuel) - np.interp(t_to, c.t, c.fuel)),
    }


def _path(plan: FlightPlan) -> tuple[PathLeg, ...] | None:
    return plan_path(plan, plan.turn_radius_m) if plan.turn_radius_m is not None else None


def tracking_report(plan: FlightPlan, samples: Sequence[TrackSample],
                    arrivals: Sequence[tuple[int, float]], *, start_time_s: float,
                    settle_s: float = 60.0) -> list[LegReport]:
    """Per-leg report. Airspeed errors skip the first `settle_s` of each leg (the commanded TAS
    steps there); legs never reached are left out. Turn figures need the plan's turn radius
    (the path guidance flew); without it they are nan."""
    arrival_of = dict(arrivals)
    c = _Columns(samples)
    path = _path(plan)
    reports = []
    t_prev = start_time_s
    for i, target in enumerate(plan.legs):
        if i + 1 not in arrival_of:
            break
        t_arr = arrival_of[i + 1]
        reports.append(LegReport(
            leg=i, start=plan.waypoints[i].name, end=plan.waypoints[i + 1].name,
            duration_s=t_arr - t_prev, arrival_time_s=t_arr,
            arrival_error_s=(None if target.arrival_time_s is None
                             else t_arr - target.arrival_time_s),
            **_figures(plan, c, i, t_prev, t_arr, settle_s, path)))
        t_prev = t_arr
    return reports


def partial_leg_figures(plan: FlightPlan, samples: Sequence[TrackSample], leg: int, *,
                        from_s: float, to_s: float, settle_s: float = 60.0) -> dict:
    """Tracking figures of leg `leg` flown from `from_s` until it was cut at `to_s` (a replan
    took over): the same keys as a `LegReport`'s figures."""
    return _figures(plan, _Columns(samples), leg, from_s, to_s, settle_s, _path(plan))
