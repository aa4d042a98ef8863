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
from dataclasses import dataclass

import numpy as np

from guidance.flight_plan import Envelope, FlightPlan
from guidance.lateral import L1Settings, LateralCommand, l1_command
from guidance.path import plan_path
from guidance.settings import NoEnvelopeBand, TurnSettings
from guidance.speed import RtaSettings, rta_tas_command
from guidance.turns import plan_wind_en_mps
from guidance.vertical import vertical_command
from planner.flight_path import arc_position, turn_radius_m


@dataclass(frozen=True)
class GuidanceInput:
    """Aircraft state as guidance needs it (SI, geodetic degrees)."""

    time_s: float
    lat_deg: float
    lon_deg: float
    alt_m: float
    v_north_mps: float
    v_east_mps: float
    tas_mps: float
    mass_kg: float


@dataclass(frozen=True)
class Setpoints:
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


def fly_by_bank_rad(l1: L1Settings | None = None, turns: TurnSettings | None = None) -> float:
    """The bank fly-by turns are sized for (rad): a fraction of the L1 bank limit, the rest
    left to correct gusts and wind error in the turn."""
    return (l1 or L1Settings()).bank_limit_rad * (turns or TurnSettings()).bank_fraction


class Guidance:
    """Flies `plan` leg by leg; one instance per flight.

    The turn radius is the plan's (`FlightPlan.turn_radius_m`, the one the planner priced);
    a plan without one is flown at the radius of its fastest TAS plus the wind at the fly-by
    bank: `wind_en_mps` (east, north air-mass velocity, m/s) when the caller knows it, else the
    wind the plan's arrival times imply (`plan_wind_en_mps`), calm when they imply none."""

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
        self._captured_leg = (-1, False)  # (leg, its altitude reached)

    def update(self, s: GuidanceInput) -> Setpoints:
        """Set-points for the state `s`; moves along the path and switches legs at arrivals."""
        self._straight_ahead_m = 0.0  # set by the line piece when one is flown
        cmd, to_go = self._follow(s)
        target = self.plan.legs[self.leg]
        end_wp = self.plan.waypoints[self.leg + 1]
        if self.leg != self._captured_leg[0]:
            self._captured_leg = (self.leg, False)
        vert = vertical_command(target, end_wp, s.alt_m, captured=self._captured_leg[1])
        self._captured_leg = (self.leg, vert.captured)
        dt = 0.0 if self._last_time is None else s.time_s - self._last_time
        self._last_time = s.time_s
        start_wp = self.plan.waypoints[self.leg]
        vertical = (target.vertical_tas_mps is not None and not vert.captured
                    and start_wp.alt_m != end_wp.alt_m)
        # a split leg's climb or descent: its own TAS, no time-keeping (the level phase keeps
        # the leg's arrival time); a descent may keep the top's maximum speed (less power)
        planned = target.vertical_tas_mps if vertical else target.tas_mps
        if self.envelope:
            limits = self.envelope.tas_limits_mps(s.alt_m, s.mass_kg)
            if vertical and end_wp.alt_m < start_wp.alt_m:
                limits = (limits[0], max(limits[1], self.envelope.tas_limits_mps(
                    start_wp.alt_m, s.mass_kg)[1]))
        else:
            limits = (self.no_envelope.low_frac * planned, self.no_envelope.high_frac * planned)
        gs = math.hypot(s.v_north_mps, s.v_east_mps)
        self._tas_cmd = rta_tas_command(
            planned_tas_mps=planned, arrival_time_s=None if vertical else target.arrival_time_s,
            now_s=s.time_s, remaining_m=to_go, tas_mps=s.tas_mps,
            ground_speed_mps=gs, previous_cmd_mps=self._tas_cmd, dt_s=dt, limits_mps=limits,
            settings=self.rta)
        leg = self.path[self.leg]
        return Setpoints(
            bank_rad=cmd.bank_rad, altitude_m=vert.altitude_m,
            climb_rate_max_mps=vert.climb_rate_max_mps,
            descent_rate_max_mps=vert.descent_rate_max_mps, tas_mps=self._tas_cmd,
            leg=self.leg, course_rad=leg.course_rad,
            xtrack_m=cmd.xtrack_m, along_m=leg.length_m - to_go,
            remaining_m=to_go, straight_ahead_m=self._straight_ahead_m,
            in_turn=self._in_arc or self._entering, level=vert.captured,
            finished=self.finished)

    def _arrive(self, waypoint: int, time_s: float) -> None:
        self.arrivals.append((waypoint, time_s))
        if waypoint + 1 < len(self.plan.waypoints):
            self.leg = waypoint
        else:
            self.finished = True

    def _follow(self, s: GuidanceInput) -> tuple[LateralCommand, float]:
        """Lateral command on the piece of path flown (a line or a turn, switching pieces as
        they end) and the path distance left to the active leg's arrival (m)."""
        while True:  # a piece can end within one step: go on to the next one
            if self._entering:
                done, out = self._on_entry(s)
            else:
                done, out = self._on_arc(s) if self._in_arc else self._on_line(s)
            if not done:
                return out

    def _on_line(self, s: GuidanceInput) -> tuple[bool, tuple[LateralCommand, float]]:
        i = self._line
        leg = self.path[i]
        pos, vel = self._local(leg, s)
        cmd = l1_command(pos, vel, leg.line_start_en, leg.end_en, self.l1)
        last = i + 1 == len(self.path)
        if self.finished:
            return False, (cmd, 0.0)
        to_turn = cmd.remaining_m - leg.turn_out.lead_m  # to the turn's start (m)
        if leg.arc_out is not None and to_turn <= 0.0:
            self._in_arc, self._past_middle = True, False
            self._last_to_go = math.inf
            return True, (cmd, 0.0)
        self._straight_ahead_m = max(to_turn if leg.arc_out is not None
                                     else cmd.remaining_m, 0.0)
        to_go = to_turn + 0.5 * leg.turn_out.arc_m
        if leg.arc_out is None and cmd.remaining_m <= 0.0:
            # straight through (or the last waypoint): reached where the along-track distance
            # is zero, interpolated between guidance steps
            self._arrive(i + 1, self._crossing_time(s.time_s, -cmd.remaining_m))
            if last:
                return False, (cmd, 0.0)
            self._line = i + 1
            self._last_to_go = math.inf
            return True, (cmd, 0.0)
        self._last_to_go = cmd.remaining_m
        return False, (cmd, to_go)

    def _on_entry(self, s: GuidanceInput) -> tuple[bool, tuple[LateralCommand, float]]:
        leg = self.path[0]
        arc = leg.entry.arc
        pos, vel = self._local(leg, s)
        where = arc_position(arc, float(pos[0]), float(pos[1]))
        if where.along_m >= arc.length_m:
            self._entering = False
            return True, (None, 0.0)
        cmd = self._on_circle(arc, where, pos, vel)
        to_go = (arc.length_m - where.along_m) + leg.line_m + 0.5 * leg.turn_out.arc_m
        return False, (cmd, to_go)

    def _on_circle(self, arc, where, pos: np.ndarray, vel: np.ndarray) -> LateralCommand:
        """The L1 law on the circle's tangent at the closest point, plus the turn's
        centripetal acceleration over the ground."""
        foot = np.array([float(pos[0]) - where.xtrack_m * math.cos(where.course_rad),
                         float(pos[1]) + where.xtrack_m * math.sin(where.course_rad), 0.0])
        ahead = foot + 1000.0 * np.array([math.sin(where.course_rad),
                                          math.cos(where.course_rad), 0.0])
        gs = math.hypot(float(vel[0]), float(vel[1]))
        cmd = l1_command(pos, vel, foot, ahead, self.l1,
                         right_accel_mps2=arc.direction * gs * gs / arc.radius_m)
        return LateralCommand(cmd.bank_rad, where.xtrack_m, where.along_m,
                              arc.length_m - where.along_m)

    def _on_arc(self, s: GuidanceInput) -> tuple[bool, tuple[LateralCommand, float]]:
        i = self._line  # the turn at waypoint i+1, in the frame of leg i+1
        nxt = self.path[i + 1]
        arc = self.path[i].arc_out
        pos, vel = self._local(nxt, s)
        where = arc_position(arc, float(pos[0]), float(pos[1]))
        half = 0.5 * arc.length_m
        if not self._past_middle and where.along_m >= half:
            self._past_middle = True
            self._arrive(i + 1, self._crossing_time(s.time_s, where.along_m - half))
        if where.along_m >= arc.length_m:
            self._in_arc = False
            self._line = i + 1
            return True, (None, 0.0)
        self._last_to_go = half - where.along_m
        cmd = self._on_circle(arc, where, pos, vel)
        if self._past_middle:
            to_go = (arc.length_m - where.along_m) + nxt.line_m + 0.5 * nxt.turn_out.arc_m
        else:
            to_go = half - where.along_m
        return False, (cmd, to_go)

    def _crossing_time(self, now_s: float, beyond_m: float) -> float:
        """When the point now `beyond_m` behind was passed, interpolated from the last step."""
        if self._last_time is None or not math.isfinite(self._last_to_go):
            return now_s
        step = self._last_to_go + beyond_m
        frac = self._last_to_go / step if step > 1e-9 else 1.0
        return self._last_time + min(max(frac, 0.0), 1.0) * (now_s - self._last_time)

    def _local(self, leg, s: GuidanceInput) -> tuple[np.ndarray, np.ndarray]:
        pos = leg.frame.to_enu(s.lat_deg, s.lon_deg, 0.0)
        vel = leg.frame.vector_to_enu(s.v_east_mps, s.v_north_mps, 0.0, at_lat_deg=s.lat_deg,
                                      at_lon_deg=s.lon_deg)
        return pos, vel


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
