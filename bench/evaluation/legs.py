"""Planned against flown, over a flight made of one or more plans: each plan is compared on the
part of the flight it was in force (from its take-over to the next one, or to the end)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from bench.clock import MissionClock
from bench.onboard.active_plan import ActivePlan
from guidance.tracking import TrackSample, partial_leg_figures, tracking_report
from planner.evaluate import evaluate


@dataclass(frozen=True)
class Segment:
    """One plan's share of the flight, mission clock (s)."""

    plan: ActivePlan
    start_s: float
    end_s: float
    finished: bool  # the plan was flown to its last waypoint


def segments(plans: Sequence[ActivePlan], clock: MissionClock, end_sim_s: float,
             finished: bool) -> list[Segment]:
    """Split the flight by take-over times."""
    out = []
    for k, p in enumerate(plans):
        end = plans[k + 1].start_sim_s if k + 1 < len(plans) else end_sim_s
        out.append(Segment(p, clock.mission_s(p.start_sim_s), clock.mission_s(end),
                           finished and k == len(plans) - 1))
    return out


def planned_fuel_at(p: ActivePlan, t_s: float) -> float:
    """Fuel (kg) plan `p` predicted to have burnt by mission time t_s: piecewise linear over
    each leg's phases, its climb or descent (at its own flow) and then its level flight."""
    ev = p.ev
    if len(ev.leg_climb_s) != len(ev.leg_fuel_kg) or len(ev.leg_vertical_fuel_kg) != len(
            ev.leg_fuel_kg):  # an evaluation without phases: pro rata of each leg's time
        cum = np.concatenate([[0.0], np.cumsum(ev.leg_fuel_kg)])
        return float(np.interp(t_s, ev.arrival_s, cum))
    times, burnt, total = [ev.arrival_s[0]], [0.0], 0.0
    for k, fuel in enumerate(ev.leg_fuel_kg):
        start, climb_s = ev.arrival_s[k], ev.leg_climb_s[k]
        if 0.0 < climb_s < ev.arrival_s[k + 1] - start:
            times.append(start + climb_s)
            burnt.append(total + ev.leg_vertical_fuel_kg[k])
        total += fuel
        times.append(ev.arrival_s[k + 1])
        burnt.append(total)
    return float(np.interp(t_s, times, burnt))


def planned_exposure_at(p: ActivePlan, t_s: float) -> float:
    """Exposure Σλ·dt (dimensionless) plan `p` predicted by mission time t_s: complete legs from
    the evaluator, the leg in progress pro rata of its time."""
    arr = p.ev.arrival_s
    if t_s >= arr[-1]:
        return -math.log(max(p.ev.p_alive_end, 1e-300) / p.state.p_alive)
    j = int(np.searchsorted(arr, t_s, side="right")) - 1
    j = max(0, min(j, len(arr) - 2))

    def upto(legs: int) -> float:
        if legs == 0:
            return 0.0
        pl = p.plan
        prefix = pl.legs_between(0, legs)
        ev = evaluate(p.mission, p.perf, p.state, prefix, require_landing=False)
        return -math.log(max(ev.p_alive_end, 1e-300) / p.state.p_alive)

    a, b = upto(j), upto(j + 1)
    frac = (t_s - arr[j]) / max(arr[j + 1] - arr[j], 1e-9)
    return a + frac * (b - a)


def _combine(values: list[float], weights: list[float]) -> float:
    """RMS over pieces from their RMS values, weighted by duration (nan pieces skipped)."""
    pairs = [(v, w) for v, w in zip(values, weights, strict=True) if math.isfinite(v)]
    if not pairs:
        return math.nan
    total = sum(w for _, w in pairs)
    return math.sqrt(sum(v * v * w for v, w in pairs) / total) if total > 0 else pairs[0][0]


def leg_rows(seg: Segment, samples: Sequence[TrackSample],
             arrivals: Sequence[tuple[int, int, float]], clock: MissionClock) -> list[dict]:
    """Per-leg comparison rows of one segment (a bypassed leg's pieces summed into its plan
    leg); a leg cut by a replan is a row marked `cut`."""
    p = seg.plan
    a0, a1 = clock.sim_s(seg.start_s), clock.sim_s(seg.end_s)
    mine = [s for s in samples if a0 - 1e-6 <= s.time_s <= a1 + 1e-6]
    arr = [(wp, t) for k, wp, t in arrivals if k == p.index]
    if len(mine) < 2:
        return []
    pieces = tracking_report(p.fp, mine, arr, start_time_s=p.start_sim_s)
    rows = []
    n_legs = len(p.plan.durations_s)
    for k in range(n_legs):
        mine_k = [r for r in pieces if p.leg_of[r.leg] == k]
        n_pieces = p.leg_of.count(k)
        if len(mine_k) < n_pieces:
            break
        dur = [r.duration_s for r in mine_k]
        rows.append({"plan": p.index, "from": p.plan.labels[k], "to": p.plan.labels[k + 1],
                     "fuel_planned_kg": p.ev.leg_fuel_kg[k],
                     "fuel_flown_kg": sum(r.fuel_kg for r in mine_k),
                     "time_planned_s": p.plan.durations_s[k], "time_flown_s": sum(dur),
                     "arrival_error_s": mine_k[-1].arrival_error_s,
                     "xtrack_rms_m": _combine([r.xtrack_rms_m for r in mine_k], dur),
                     "xtrack_max_m": max((r.xtrack_max_m for r in mine_k
                                          if math.isfinite(r.xtrack_max_m)), default=math.nan),
                     "alt_err_rms_m": _combine([r.alt_err_rms_m for r in mine_k], dur),
                     "tas_err_rms_kt": _combine([r.tas_err_rms_kt for r in mine_k], dur),
                     "tas_plan_err_rms_kt": _combine([r.tas_plan_err_rms_kt for r in mine_k],
                                                     dur),
                     "turn_excess_deg": mine_k[0].turn_excess_deg,
                     "cut": False, "_end_s": mine_k[-1].arrival_time_s})
    done = len(rows)
    if not seg.finished and done < n_legs:
        t_from = rows[-1]["_end_s"] if rows else p.start_sim_s
        t = np.array([s.time_s for s in mine])
        fuel = np.array([s.fuel_kg for s in mine])
        flown = float(np.interp(t_from, t, fuel) - np.interp(a1, t, fuel))
        planned = (planned_fuel_at(p, clock.mission_s(a1))
                   - planned_fuel_at(p, clock.mission_s(t_from)))
        # the tracking figures of the part flown, on the flight-plan leg in progress
        piece = len(pieces)  # flight-plan legs reached; the next one is in progress
        fig = partial_leg_figures(p.fp, mine, min(piece, len(p.fp.legs) - 1), from_s=t_from,
                                  to_s=a1)
        rows.append({"plan": p.index, "from": p.plan.labels[done],
                     "to": p.plan.labels[done + 1], "fuel_planned_kg": planned,
                     "fuel_flown_kg": flown, "time_planned_s": a1 - t_from,
                     "time_flown_s": a1 - t_from, "arrival_error_s": None,
                     "xtrack_rms_m": fig["xtrack_rms_m"], "xtrack_max_m": fig["xtrack_max_m"],
                     "alt_err_rms_m": fig["alt_err_rms_m"],
                     "tas_err_rms_kt": fig["tas_err_rms_kt"],
                     "tas_plan_err_rms_kt": fig["tas_plan_err_rms_kt"],
                     "turn_excess_deg": fig["turn_excess_deg"], "cut": True})
    for row in rows:
        row.pop("_end_s", None)
    return rows


def mission_planned(segs: Sequence[Segment]) -> tuple[float, float, float]:
    """Planned fuel (kg), end time (s) and exposure of the flight as flown plan by plan: each
    plan's prediction over its own segment, the last plan to its end."""
    fuel = exposure = 0.0
    for k, seg in enumerate(segs):
        p = seg.plan
        end = seg.end_s if k + 1 < len(segs) else p.ev.arrival_s[-1]
        fuel += planned_fuel_at(p, end) - planned_fuel_at(p, seg.start_s)
        exposure += planned_exposure_at(p, end) - planned_exposure_at(p, seg.start_s)
    last = segs[-1].plan
    return fuel, float(last.ev.arrival_s[-1]), exposure
