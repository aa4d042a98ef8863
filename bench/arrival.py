"""The arrival a whole flight ends with, as the on-board system plans it when the mission's
landing waypoint is reached: which runway (the LW's, or, when the known wind's crosswind there
is over the limit, another LW's that is within it: a diversion), the approach to its
final-approach fix (guidance.approach: a descending orbit, a pattern or straight in) and the
landing from the FAF to a stop (guidance.landing), with their predicted time and fuel.

Pricing: the approach's legs at their TAS (Vref) in the wind, each descending first at its
rate, then level, at the performance table's fuel flow for that climb rate; the landing from
the FAF with the calibrated table (aircraft.landing_table), from its top height on the glide
path and, above it, the steady descent on the glide path at the table's flow. SI."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from aircraft.landing_table import (
    REFERENCE_FAF_HEIGHT_M,
    LandingCost,
    LandingTable,
    landing_speed_mps,
)
from aircraft.performance import PerformanceTable
from aircraft.units import MPS_PER_KT
from bench.scenario import Scenario
from guidance.approach import Approach, ApproachSettings, plan_approach
from guidance.landing import LandingSettings, crosswind_mps, headwind_mps
from guidance.path import path_leg_lengths_m
from guidance.runway import Runway


@dataclass(frozen=True)
class Arrival:
    """The planned arrival: the LW it lands at (its runway), the approach and the landing's
    settings, the wind components on that runway (m/s; crosswind positive from the left, as
    `guidance.landing.crosswind_mps`), and the predicted time (s) and fuel (kg) from the
    decision point to the FAF and from the FAF to the stop. `diverted_from`: the LW whose
    crosswind was over the limit (None: none)."""

    lw_id: str
    runway_id: str
    runway: Runway
    approach: Approach
    landing: LandingSettings
    crosswind_mps: float
    headwind_mps: float
    approach_time_s: float
    approach_fuel_kg: float
    landing_cost: LandingCost
    diverted_from: str | None = None

    @property
    def time_s(self) -> float:
        return self.approach_time_s + self.landing_cost.time_s

    @property
    def fuel_kg(self) -> float:
        return self.approach_fuel_kg + self.landing_cost.fuel_kg


def guidance_runway(sc: Scenario, lw_id: str) -> tuple[str, Runway]:
    """The runway of a landing waypoint, as guidance flies it."""
    rw = sc.runway_of(lw_id)
    return rw.id, Runway(rw.lat_deg, rw.lon_deg, rw.elevation_m, math.radians(rw.heading_deg),
                         rw.length_m, rw.width_m)


def wind_on_runway_mps(runway: Runway, wind_en_mps: tuple[float, float]) -> tuple[float, float]:
    """(crosswind, headwind) of the air mass's velocity (east, north) on a runway (m/s), as the
    landing controller reckons them (`guidance.landing`)."""
    we, wn = wind_en_mps
    return crosswind_mps(runway, wn, we), headwind_mps(runway, wn, we)


def _price_legs(approach: Approach, tas_mps: float, mass_kg: float,
                wind_en_mps: tuple[float, float], table: PerformanceTable
                ) -> tuple[float, float]:
    """Time (s) and fuel (kg) of the approach's legs: each at its ground speed along its
    course over the fly-by path's length, descending (or climbing) first at its rate."""
    fp = approach.plan
    lengths = path_leg_lengths_m(fp, approach.turn_radius_m)
    time_s = fuel_kg = 0.0
    for (a, b), leg, length in zip(itertools.pairwise(fp.waypoints), fp.legs, lengths,
                                   strict=True):
        course = _course_rad(a, b)
        ue, un = math.sin(course), math.cos(course)
        along = wind_en_mps[0] * ue + wind_en_mps[1] * un
        cross = wind_en_mps[0] * un - wind_en_mps[1] * ue
        gs = along + math.sqrt(max(tas_mps**2 - cross**2, 1.0))
        dur = length / gs
        dz = b.alt_m - a.alt_m
        rate = leg.climb_rate_mps if dz > 0 else leg.descent_rate_mps
        vertical = min(abs(dz) / rate, dur) if dz else 0.0
        vs = math.copysign(rate, dz) if dz else 0.0
        fuel_kg += float(table.fuel_flow_kg_s(tas_mps, 0.5 * (a.alt_m + b.alt_m), mass_kg,
                                              vs)) * vertical
        fuel_kg += float(table.fuel_flow_kg_s(tas_mps, b.alt_m, mass_kg)) * (dur - vertical)
        time_s += dur
    return time_s, fuel_kg


def _course_rad(a, b) -> float:
    """Initial course from waypoint a to b on the sphere (rad from north; the legs are short)."""
    la1, la2 = math.radians(a.lat_deg), math.radians(b.lat_deg)
    dlon = math.radians(b.lon_deg - a.lon_deg)
    return math.atan2(math.sin(dlon) * math.cos(la2),
                      math.cos(la1) * math.sin(la2) - math.sin(la1) * math.cos(la2)
                      * math.cos(dlon))


def _final_above_table(h_top: float, h_table: float, vref: float, gamma: float,
                       headwind: float, elevation: float, mass: float,
                       table: PerformanceTable) -> tuple[float, float]:
    """The steady descent on the glide path from `h_top` down to `h_table` (m above the
    runway) at Vref: time (s) and fuel (kg)."""
    if h_top <= h_table:
        return 0.0, 0.0
    gs = vref - headwind
    vs = -gs * math.tan(gamma)
    dur = (h_top - h_table) / -vs
    alt = elevation + 0.5 * (h_top + h_table)
    return dur, float(table.fuel_flow_kg_s(vref, alt, mass, vs)) * dur


def plan_landing(sc: Scenario, lw_id: str, *, lat_deg: float, lon_deg: float, alt_m: float,
                 course_rad: float | None, mass_kg: float, wind_en_mps: tuple[float, float],
                 table: PerformanceTable, landing_table: LandingTable,
                 diverted_from: str | None = None) -> Arrival:
    """The arrival at `lw_id`'s runway from a point (geodetic degrees, m MSL, ground track
    rad or None) at `mass_kg` in the known wind."""
    runway_id, runway = guidance_runway(sc, lw_id)
    fl = sc.flight
    vref = landing_speed_mps(table, runway.elevation_m, mass_kg)
    gamma = math.radians(fl.glide_path_deg)
    approach = plan_approach(runway, lat_deg, lon_deg, alt_m, tas_mps=vref,
                             wind_en_mps=wind_en_mps, arrival_course_rad=course_rad,
                             settings=ApproachSettings(pattern_height_m=fl.pattern_agl_m,
                                                       glide_path_rad=gamma))
    landing = LandingSettings(vref_mps=vref, glide_path_rad=gamma,
                              crosswind_limit_mps=fl.crosswind_limit_mps)
    cross, head = wind_on_runway_mps(runway, wind_en_mps)
    t_app, f_app = _price_legs(approach, vref, mass_kg, wind_en_mps, table)
    h_table = min(fl.pattern_agl_m, REFERENCE_FAF_HEIGHT_M)
    t_top, f_top = _final_above_table(fl.pattern_agl_m, h_table, vref, gamma, head,
                                      runway.elevation_m, mass_kg, table)
    c = landing_table.cost(mass_kg=mass_kg - f_app - f_top, elevation_m=runway.elevation_m,
                           headwind_mps=head, glide_path_deg=fl.glide_path_deg,
                           height_m=h_table)
    cost = LandingCost(c.time_s + t_top, c.fuel_kg + f_top, c.touchdown_along_m,
                       c.stop_along_m)
    return Arrival(lw_id, runway_id, runway, approach, landing, cross, head, t_app, f_app,
                   cost, diverted_from)


def plan_arrival(sc: Scenario, lw_id: str, lw_ids: tuple[str, ...], **kw) -> Arrival:
    """The arrival at `lw_id`, or, when the known wind's crosswind on its runway is over the
    scenario's limit, at the nearest other LW (of `lw_ids`) whose crosswind is within it (a
    diversion, planned from the same point); with none, at `lw_id` all the same (its landing
    controller goes around: the run says why)."""
    here = plan_landing(sc, lw_id, **kw)
    limit = sc.flight.crosswind_limit_mps
    if abs(here.crosswind_mps) <= limit:
        return here
    wind = kw["wind_en_mps"]
    options = []
    for other in lw_ids:
        if other == lw_id:
            continue
        _, rw = guidance_runway(sc, other)
        cross, _ = wind_on_runway_mps(rw, wind)
        if abs(cross) <= limit:
            e, n = rw.frame.to_enu(kw["lat_deg"], kw["lon_deg"], rw.elevation_m)[:2]
            options.append((math.hypot(e, n), other))
    if not options:
        return here
    return plan_landing(sc, min(options)[1], diverted_from=lw_id, **kw)


def check_arrivals(sc: Scenario, table: PerformanceTable, landing_table: LandingTable,
                   masses_kg: tuple[float, ...]) -> None:
    """Before the flight: every LW's runway can be landed on in the known wind at each of
    `masses_kg` (the heaviest and the lightest the flight can have): its elevation and
    headwind inside the landing's calibration, an approach its geometry can fly from the LW,
    and a stop on the runway. ScenarioError naming the runway (or the wind) otherwise."""
    from bench.departure import runway_key
    from bench.errors import ScenarioError
    from bench.scenario.mission import wind_east_north_mps

    wind = wind_east_north_mps(sc)
    limits = landing_table.limits()
    for w in sc.waypoints:
        if w.type != "LW":
            continue
        rw = sc.runway_of(w.id)
        key = runway_key(rw, w.id)
        lo, hi = limits["elevation_m"]
        if not lo <= rw.elevation_m <= hi:
            raise ScenarioError(sc.path, key, f"elevation {rw.elevation_m:g} m: the landing is "
                                f"calibrated from {lo:g} to {hi:g} m")
        _, head = wind_on_runway_mps(guidance_runway(sc, w.id)[1], wind)
        lo, hi = limits["headwind_mps"]
        if not lo <= head <= hi:
            kind = "tail" if head < 0 else "head"
            raise ScenarioError(sc.path, "environment.wind_kt",
                                f"{abs(head) / MPS_PER_KT:.1f} kt of {kind}wind on {w.id}'s "
                                f"runway: the landing is calibrated from "
                                f"{-lo / MPS_PER_KT:.1f} kt of tailwind to "
                                f"{hi / MPS_PER_KT:.1f} kt of headwind")
        lo, hi = limits["mass_kg"]
        for mass in masses_kg:
            if not lo <= mass <= hi:
                raise ScenarioError(sc.path, "aircraft", f"a landing mass of {mass:.0f} kg: "
                                    f"the landing is calibrated from {lo:g} to {hi:g} kg")
            try:
                a = plan_landing(sc, w.id, lat_deg=w.lat_deg, lon_deg=w.lon_deg, alt_m=w.alt_m,
                                 course_rad=None, mass_kg=mass, wind_en_mps=wind, table=table,
                                 landing_table=landing_table)
            except ValueError as exc:
                raise ScenarioError(sc.path, key, f"no approach from {w.id} in the known "
                                    f"wind: {exc}") from None
            if a.landing_cost.stop_along_m > rw.length_m:
                raise ScenarioError(sc.path, key, f"{rw.length_m:.0f} m long: the landing "
                                    f"stops {a.landing_cost.stop_along_m:.0f} m past the "
                                    f"threshold at {mass:.0f} kg")
