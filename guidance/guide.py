"""Guidance for a whole flight plan: where the aircraft is on the plan's path, and the
autopilot set-points.

`Guidance.update` is called at the guidance rate with the aircraft state (read by the bench
through the wrapper; guidance never touches JSBSim) and returns bank, altitude, climb/descent
limits and TAS set-points, plus where the aircraft is on its leg. The path is the planner's
(`guidance.path`, from `planner.flight_path`): straight legs joined by circular fly-by turns.
The L1 law follows the straight lines and, with the turn's centripetal acceleration fed
forward, the circles. A waypoint is reached at the middle of its turn: the active leg, its
TAS, altitude and arrival time change there. Guidance's state is the piece of path flown
(a line or a turn), the active leg and the filtered TAS command.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from guidance.flight_plan import Envelope, FlightPlan
from guidance.lateral import L1Gains, L1Settings, l1_track, unit_and_length
from guidance.leg_track import LegTrack
from guidance.path import plan_path
from guidance.settings import NoEnvelopeBand, TurnSettings
from guidance.speed import RtaSettings, rta_tas_command
from guidance.turns import plan_wind_en_mps
from guidance.vertical import level_reached
from planner.flight_path import ArcPosition, TurnArc, arc_position, turn_radius_m

_new_tuple = tuple.__new__

#: distance ahead of the closest point of a turn to the tangent line's second point (m): any
#: length gives the same line
TANGENT_M = 1000.0


class GuidanceInput(NamedTuple):
    """Aircraft state as guidance needs it (SI, geodetic degrees); a named tuple: built at
    every guidance step, immutable and cheap."""

    time_s: float
    lat_deg: float
    lon_deg: float
    alt_m: float
    v_north_mps: float
    v_east_mps: float
    tas_mps: float
    mass_kg: float


class Setpoints(NamedTuple):
    """Autopilot set-points for this guidance step, and the tracking state behind them."""

    bank_rad: float
    altitude_m: float
    climb_rate_max_mps: float
    descent_rate_max_mps: float
    tas_mps: float
    leg: int
    course_rad: float  # course of the active leg at its start, from true north
    xtrack_m: float
    along_m: float
    remaining_m: float  # path distance left to the active leg's arrival (its turn's middle)
    straight_ahead_m: float  # straight flight left before the next turn starts (0 in a turn)
    in_turn: bool
    level: bool
    finished: bool


#: what a piece of path (a line or a turn) gives for a step: (bank_rad, xtrack_m, path distance
#: left to the active leg's arrival in m), or None when the piece has ended (go on to the next)
_Follow = tuple[float, float, float] | None


def fly_by_bank_rad(l1: L1Settings | None = None, turns: TurnSettings | None = None) -> float:
    """The bank fly-by turns are sized for (rad): a fraction of the L1 bank limit, the rest
    left to correct gusts and wind error in the turn."""
    return (l1 or L1Settings()).bank_limit_rad * (turns or TurnSettings()).bank_fraction


class Guidance:
    """Flies `plan` leg by leg; one instance per flight.

    The turn radius is the plan's (`FlightPlan.turn_radius_m`, the one the planner priced);
    a plan without one is flown at the radius of its fastest TAS plus the wind at the fly-by
    bank: `wind_en_mps` (east, north air-mass velocity, m/s) when the caller knows it, else the
    wind the plan's arrival times imply (`plan_wind_en_mps`), calm when they imply none.

    Everything that changes only from leg to leg is worked out once (`LegTrack`); a step is
    scalar arithmetic on floats."""

    def __init__(self, plan: FlightPlan, *, l1: L1Settings | None = None,
                 rta: RtaSettings | None = None, envelope: Envelope | None = None,
                 wind_en_mps: tuple[float, float] | None = None,
                 turns: TurnSettings | None = None, no_envelope: NoEnvelopeBand | None = None):
        self.plan = plan
        self.l1 = l1 or L1Settings()
        self.rta = rta or RtaSettings()
        self.turns = turns or TurnSettings()
        self.no_envelope = no_envelope or NoEnvelopeBand()
        self.envelope = envelope
        self.turn_bank_rad = fly_by_bank_rad(self.l1, self.turns)
        radius = plan.turn_radius_m
        if radius is None:
            wind = (wind_en_mps if wind_en_mps is not None
                    else _implied_wind(plan, self.turn_bank_rad))
            fastest = max(leg.tas_mps for leg in plan.legs) + math.hypot(*wind)
            radius = turn_radius_m(fastest, self.turn_bank_rad)
        self.turn_radius_m = radius
        self.path = plan_path(plan, radius)
        self._tracks = tuple(LegTrack.of(leg) for leg in self.path)
        self._gains = L1Gains.of(self.l1)
        self.leg = 0  # the leg whose arrival comes next
        self._line = 0  # the line flown, or the leg before the turn flown
        self._in_arc = False
        self._past_middle = False
        self._entering = self.path[0].entry is not None  # the plan's start turn
        self._straight_ahead_m = 0.0
        self.finished = False
        self._tas_cmd = plan.legs[0].tas_mps
        self._last_time: float | None = None
        self._last_to_go = math.inf
        self.arrivals: list[tuple[int, float]] = []  # (waypoint index, time of arrival)
        self._level_leg, self._level = -1, False  # the leg whose altitude was reached, if so

    def update(self, s: GuidanceInput) -> Setpoints:
        """Set-points for the state `s`; moves along the path and switches legs at arrivals."""
        self._straight_ahead_m = 0.0  # set by the line piece when one is flown
        bank, xtrack, to_go = self._follow(s)
        i = self.leg
        target = self.plan.legs[i]
        start_alt, end_alt = self.plan.waypoints[i].alt_m, self.plan.waypoints[i + 1].alt_m
        if i != self._level_leg:
            self._level_leg, self._level = i, False
        self._level = level = level_reached(s.alt_m, end_alt, captured=self._level)
        dt = 0.0 if self._last_time is None else s.time_s - self._last_time
        self._last_time = s.time_s
        vertical = target.vertical_tas_mps is not None and not level and start_alt != end_alt
        # a split leg's climb or descent: its own TAS, no time-keeping (the level phase keeps
        # the leg's arrival time); a descent may keep the top's maximum speed (less power)
        planned = target.vertical_tas_mps if vertical else target.tas_mps
        self._tas_cmd = rta_tas_command(
            planned_tas_mps=planned, arrival_time_s=None if vertical else target.arrival_time_s,
            now_s=s.time_s, remaining_m=to_go, tas_mps=s.tas_mps,
            ground_speed_mps=math.hypot(s.v_north_mps, s.v_east_mps),
            previous_cmd_mps=self._tas_cmd, dt_s=dt,
            limits_mps=self._tas_limits_mps(s, planned, vertical and end_alt < start_alt,
                                            start_alt),
            settings=self.rta)
        track = self._tracks[i]
        # the named tuple made as its own __new__ makes it, without that Python frame
        return _new_tuple(Setpoints, (
            bank, end_alt, target.climb_rate_mps, target.descent_rate_mps, self._tas_cmd, i,
            track.course_rad, xtrack, track.length_m - to_go, to_go, self._straight_ahead_m,
            self._in_arc or self._entering, level, self.finished))

    def _tas_limits_mps(self, s: GuidanceInput, planned_mps: float, descending_split: bool,
                        start_alt_m: float) -> tuple[float, float]:
        """The TAS band of this step (m/s): the envelope's at the aircraft's altitude and mass
        (a split descent may keep the top's maximum), else `no_envelope`'s around the plan."""
        if not self.envelope:
            band = self.no_envelope
            return band.low_frac * planned_mps, band.high_frac * planned_mps
        limits = self.envelope.tas_limits_mps(s.alt_m, s.mass_kg)
        if descending_split:
            limits = (limits[0], max(limits[1], self.envelope.tas_limits_mps(
                start_alt_m, s.mass_kg)[1]))
        return limits

    def _arrive(self, waypoint: int, time_s: float) -> None:
        self.arrivals.append((waypoint, time_s))
        if waypoint + 1 < len(self.plan.waypoints):
            self.leg = waypoint
        else:
            self.finished = True

    def _follow(self, s: GuidanceInput) -> tuple[float, float, float]:
        """Bank and cross-track on the piece of path flown (a line or a turn, switching pieces
        as they end) and the path distance left to the active leg's arrival (m)."""
        while True:  # a piece can end within one step: go on to the next one
            if self._entering:
                out = self._on_entry(s)
            else:
                out = self._on_arc(s) if self._in_arc else self._on_line(s)
            if out is not None:
                return out

    def _on_line(self, s: GuidanceInput) -> _Follow:
        i = self._line
        t = self._tracks[i]
        e, n, ve, vn = t.horizontal_state(s.lat_deg, s.lon_deg, s.v_east_mps, s.v_north_mps)
        bank, xtrack, along = l1_track(e, n, ve, vn, t.start_e_m, t.start_n_m, t.unit_e,
                                       t.unit_n, self._gains)
        remaining = t.line_length_m - along  # to waypoint i+1, along the line
        if self.finished:
            return bank, xtrack, 0.0
        to_turn = remaining - t.lead_out_m  # to the turn's start (m)
        turning = t.arc_out is not None
        if turning and to_turn <= 0.0:
            self._in_arc, self._past_middle = True, False
            self._last_to_go = math.inf
            return None
        self._straight_ahead_m = max(to_turn if turning else remaining, 0.0)
        if not turning and remaining <= 0.0:
            # straight through (or the last waypoint): reached where the along-track distance
            # is zero, interpolated between guidance steps
            self._arrive(i + 1, self._crossing_time(s.time_s, -remaining))
            if i + 1 == len(self._tracks):
                return bank, xtrack, 0.0
            self._line = i + 1
            self._last_to_go = math.inf
            return None
        self._last_to_go = remaining
        return bank, xtrack, to_turn + t.half_turn_out_m

    def _on_entry(self, s: GuidanceInput) -> _Follow:
        t = self._tracks[0]
        arc = t.entry.arc
        e, n, ve, vn = t.horizontal_state(s.lat_deg, s.lon_deg, s.v_east_mps, s.v_north_mps)
        where = arc_position(arc, e, n)
        if where.along_m >= t.entry_arc_m:
            self._entering = False
            return None
        bank = self._on_circle(arc, where, e, n, ve, vn)
        return bank, where.xtrack_m, ((t.entry_arc_m - where.along_m) + t.line_m
                                      + t.half_turn_out_m)

    def _on_circle(self, arc: TurnArc, where: ArcPosition, east_m: float, north_m: float,
                   v_east_mps: float, v_north_mps: float) -> float:
        """Bank of the L1 law on the circle's tangent at the closest point, plus the turn's
        centripetal acceleration over the ground (rad)."""
        sin_c, cos_c = math.sin(where.course_rad), math.cos(where.course_rad)
        foot_e = east_m - where.xtrack_m * cos_c
        foot_n = north_m + where.xtrack_m * sin_c
        ux, uy, _ = unit_and_length(foot_e, foot_n, foot_e + TANGENT_M * sin_c,
                                    foot_n + TANGENT_M * cos_c)
        gs = math.hypot(v_east_mps, v_north_mps)
        return l1_track(east_m, north_m, v_east_mps, v_north_mps, foot_e, foot_n, ux, uy,
                        self._gains, arc.direction * gs * gs / arc.radius_m)[0]

    def _on_arc(self, s: GuidanceInput) -> _Follow:
        i = self._line  # the turn at waypoint i+1, in the frame of leg i+1
        nxt, t = self._tracks[i + 1], self._tracks[i]
        arc, arc_m = t.arc_out, t.arc_out_m
        e, n, ve, vn = nxt.horizontal_state(s.lat_deg, s.lon_deg, s.v_east_mps, s.v_north_mps)
        where = arc_position(arc, e, n)
        half = 0.5 * arc_m
        if not self._past_middle and where.along_m >= half:
            self._past_middle = True
            self._arrive(i + 1, self._crossing_time(s.time_s, where.along_m - half))
        if where.along_m >= arc_m:
            self._in_arc = False
            self._line = i + 1
            return None
        self._last_to_go = half - where.along_m
        bank = self._on_circle(arc, where, e, n, ve, vn)
        if self._past_middle:
            to_go = (arc_m - where.along_m) + nxt.line_m + nxt.half_turn_out_m
        else:
            to_go = half - where.along_m
        return bank, where.xtrack_m, to_go

    def _crossing_time(self, now_s: float, beyond_m: float) -> float:
        """When the point now `beyond_m` behind was passed, interpolated from the last step."""
        if self._last_time is None or not math.isfinite(self._last_to_go):
            return now_s
        step = self._last_to_go + beyond_m
        frac = self._last_to_go / step if step > 1e-9 else 1.0
        return self._last_time + min(max(frac, 0.0), 1.0) * (now_s - self._last_time)


def _implied_wind(plan: FlightPlan, bank_rad: float) -> tuple[float, float]:
    """The wind of the plan's timed legs (those with both end times), from their ground speeds
    along the fly-by path, courses and TAS. The path depends on the radius and so on the wind:
    a few fixed-point passes from calm air."""
    fastest = max(leg.tas_mps for leg in plan.legs)
    wind = (0.0, 0.0)
    for _ in range(3):
        legs = plan_path(plan, turn_radius_m(fastest + math.hypot(*wind), bank_rad))
        courses, speeds, tas = [], [], []
        for i in range(1, len(plan.legs)):
            t0, t1 = plan.legs[i - 1].arrival_time_s, plan.legs[i].arrival_time_s
            if t0 is None or t1 is None:
                continue
            courses.append(legs[i].course_rad)
            speeds.append(legs[i].length_m / (t1 - t0))
            tas.append(plan.legs[i].tas_mps)
        wind = plan_wind_en_mps(courses, speeds, tas)
    return wind
