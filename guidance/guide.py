"""Guidance for a whole flight plan: which leg is active, and the autopilot set-points.

`Guidance.update` is called at the guidance rate with the aircraft state (read by the bench
through the wrapper; guidance never touches JSBSim) and returns bank, altitude, climb/descent
limits and TAS set-points, plus where the aircraft is on its leg. Its state is the active
leg, whether a fly-by turn is under way, and the filtered TAS command. Fly-by turns start where
the wind-drifted constant-bank arc (guidance.turns) ends on the next leg, are flown at that
bank until the ground track is within a few degrees of the leg (`TurnSettings`), and the L1 law
then holds the leg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from guidance.flight_plan import Envelope, FlightPlan
from guidance.frames import LocalFrame
from guidance.lateral import L1Settings, l1_command
from guidance.settings import NoEnvelopeBand, TurnSettings
from guidance.speed import RtaSettings, rta_tas_command
from guidance.turns import fly_by_turn, plan_wind_en_mps
from guidance.vertical import vertical_command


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
    remaining_m: float
    in_turn: bool
    level: bool
    finished: bool


@dataclass(frozen=True)
class _Leg:
    frame: LocalFrame
    end_en: np.ndarray
    lead_m: float  # along-track distance before the end at which to turn onto the next leg
    lead_in_m: float  # the same for the turn onto this leg, at its start
    half_arc_m: float  # ground path from the turn start to the closest approach (the arrival)
    turn_in: float = 0.0  # the turn onto this leg: +1 right, -1 left, 0 none
    turn_in_s: float = 0.0  # its planned duration


class Guidance:
    """Flies `plan` leg by leg; one instance per flight.

    Turns are anticipated for the wind: `wind_en_mps` (east, north air-mass velocity, m/s) when
    the caller knows it, else the wind the plan's arrival times imply (`plan_wind_en_mps`), calm
    when they imply none. `turn_speed_mps` overrides the TAS used for the turn geometry."""

    def __init__(self, plan: FlightPlan, *, l1: L1Settings | None = None,
                 rta: RtaSettings | None = None, envelope: Envelope | None = None,
                 turn_speed_mps: float | None = None,
                 wind_en_mps: tuple[float, float] | None = None,
                 turns: TurnSettings | None = None, no_envelope: NoEnvelopeBand | None = None):
        self.plan = plan
        self.l1 = l1 or L1Settings()
        self.rta = rta or RtaSettings()
        self.turns = turns or TurnSettings()
        self.no_envelope = no_envelope or NoEnvelopeBand()
        self.envelope = envelope
        wps = plan.waypoints
        frames = [LocalFrame(w.lat_deg, w.lon_deg, 0.0) for w in wps[:-1]]
        ends = [f.to_enu(wps[i + 1].lat_deg, wps[i + 1].lon_deg, 0.0) for i, f in
                enumerate(frames)]
        courses_out = [math.atan2(e[0], e[1]) for e in ends]
        # course of leg i at its end, seen in the frame of leg i+1
        courses_in = []
        for i in range(len(frames) - 1):
            start_i = frames[i + 1].to_enu(wps[i].lat_deg, wps[i].lon_deg, 0.0)
            courses_in.append(math.atan2(-start_i[0], -start_i[1]))
        self.wind_en_mps = (wind_en_mps if wind_en_mps is not None
                            else _implied_wind(plan, ends, courses_out, courses_in))
        self.turn_bank_rad = self.l1.bank_limit_rad * self.turns.bank_fraction  # fly-by bank
        legs, turn_in, turn_in_s = [], 0.0, 0.0
        for i, (frame, end) in enumerate(zip(frames, ends, strict=True)):
            lead = half_arc = turn_s = 0.0
            if i + 1 < len(frames):
                speed = turn_speed_mps or max(plan.legs[i].tas_mps, plan.legs[i + 1].tas_mps)
                turn = fly_by_turn(speed, courses_in[i], courses_out[i + 1], self.wind_en_mps,
                                   self.turn_bank_rad)
                lead, half_arc, turn_s = turn.lead_m, turn.half_arc_m, turn.duration_s
            lead_in = legs[-1].lead_m if legs else 0.0
            legs.append(_Leg(frame, end, lead, lead_in, half_arc, turn_in, turn_in_s))
            if i + 1 < len(frames):
                dchi = courses_out[i + 1] - courses_in[i]
                turn_in = math.copysign(1.0, math.sin(dchi)) if lead > 0 else 0.0
                turn_in_s = turn_s
        self._legs = tuple(legs)
        self.leg = 0
        self.finished = False
        self._tas_cmd = plan.legs[0].tas_mps
        self._last_time: float | None = None
        self._passing: int | None = None  # waypoint just turned at, until closest approach
        self._passing_d = math.inf
        self._last_remaining = math.inf
        self.arrivals: list[tuple[int, float]] = []  # (waypoint index, time of arrival)
        self._captured_leg = (-1, False)  # (leg, its altitude reached)
        self._turn_until_s: float | None = None  # in a fly-by turn, at the latest until then

    def update(self, s: GuidanceInput) -> Setpoints:
        """Set-points for the state `s`; switches legs at the turn-anticipation point."""
        reached = None
        cmd, leg, track = self._track(s)
        if self._passing is not None:
            # closest approach to the waypoint just turned at: the origin of this leg's frame
            d = math.hypot(cmd.along_m, cmd.xtrack_m)
            if d > self._passing_d:
                reached = self._passing
                self.arrivals.append((reached, self._last_time))
                self._passing = None
            else:
                self._passing_d = d
        if not self.finished and self.leg + 1 < len(self._legs) and cmd.remaining_m <= leg.lead_m:
            if self._passing is not None:  # a very short leg: close the pending arrival now
                self.arrivals.append((self._passing, s.time_s))
            self.leg += 1
            self._passing, self._passing_d = self.leg, math.inf
            cmd, leg, track = self._track(s)
            if leg.turn_in:
                ts = self.turns
                self._turn_until_s = s.time_s + ts.timeout_factor * leg.turn_in_s \
                    + ts.timeout_margin_s
            self._last_remaining = cmd.remaining_m
        elif not self.finished and self.leg + 1 == len(self._legs) and cmd.remaining_m <= 0.0:
            # last waypoint: interpolate the instant the along-track distance reached zero
            t0 = self._last_time if self._last_time is not None else s.time_s
            frac = self._last_remaining / max(self._last_remaining - cmd.remaining_m, 1e-9)
            reached = self.leg + 1
            self.arrivals.append((reached, t0 + frac * (s.time_s - t0)))
            self.finished = True
        self._last_remaining = cmd.remaining_m
        bank = cmd.bank_rad
        if self._turn_until_s is not None:
            # the fly-by turn is flown at the bank its lead was computed for, until the ground
            # track is within a few degrees of the leg: the L1 law then takes a small offset
            # (left to the L1 law from the turn start, a capture from lead * sin(dchi) off the
            # leg overshoots by about the bank-limit radius less the L1 distance)
            course = math.atan2(leg.end_en[0], leg.end_en[1])
            to_turn = leg.turn_in * math.atan2(math.sin(course - track), math.cos(course - track))
            if to_turn < math.radians(self.turns.end_within_deg) \
                    or s.time_s > self._turn_until_s:
                self._turn_until_s = None
            else:
                bank = leg.turn_in * self.turn_bank_rad
        target = self.plan.legs[self.leg]
        end_wp = self.plan.waypoints[self.leg + 1]
        if self.leg != self._captured_leg[0]:
            self._captured_leg = (self.leg, False)
        vert = vertical_command(target, end_wp, s.alt_m, captured=self._captured_leg[1])
        self._captured_leg = (self.leg, vert.captured)
        dt = 0.0 if self._last_time is None else s.time_s - self._last_time
        self._last_time = s.time_s
        limits = (self.envelope.tas_limits_mps(s.alt_m, s.mass_kg) if self.envelope
                  else (self.no_envelope.low_frac * target.tas_mps,
                        self.no_envelope.high_frac * target.tas_mps))
        gs = math.hypot(s.v_north_mps, s.v_east_mps)
        # a fly-by waypoint is passed at the middle of its turn: the distance to go is along
        # the leg to the turn start, then half the arc
        to_go = max(cmd.remaining_m - leg.lead_m, 0.0) + leg.half_arc_m
        self._tas_cmd = rta_tas_command(
            planned_tas_mps=target.tas_mps, arrival_time_s=target.arrival_time_s,
            now_s=s.time_s, remaining_m=to_go, tas_mps=s.tas_mps,
            ground_speed_mps=gs, previous_cmd_mps=self._tas_cmd, dt_s=dt, limits_mps=limits,
            settings=self.rta)
        in_turn = (cmd.remaining_m < leg.lead_m
                   or cmd.along_m < self.turns.in_turn_lead_factor * leg.lead_in_m)
        return Setpoints(
            bank_rad=bank, altitude_m=vert.altitude_m,
            climb_rate_max_mps=vert.climb_rate_max_mps,
            descent_rate_max_mps=vert.descent_rate_max_mps, tas_mps=self._tas_cmd,
            leg=self.leg, course_rad=math.atan2(leg.end_en[0], leg.end_en[1]),
            xtrack_m=cmd.xtrack_m, along_m=cmd.along_m,
            remaining_m=cmd.remaining_m, in_turn=in_turn, level=vert.captured,
            finished=self.finished)

    def _track(self, s: GuidanceInput):
        leg = self._legs[self.leg]
        pos = leg.frame.to_enu(s.lat_deg, s.lon_deg, 0.0)
        vel = leg.frame.vector_to_enu(s.v_east_mps, s.v_north_mps, 0.0, at_lat_deg=s.lat_deg,
                                      at_lon_deg=s.lon_deg)
        track = math.atan2(float(vel[0]), float(vel[1]))  # ground track in the leg frame
        return l1_command(pos, vel, np.zeros(3), leg.end_en, self.l1), leg, track


def _implied_wind(plan: FlightPlan, ends, courses_out, courses_in) -> tuple[float, float]:
    """The wind of the plan's timed legs (those with both end times), from their ground speeds,
    mean courses and TAS."""
    courses, speeds, tas = [], [], []
    for i in range(1, len(plan.legs)):
        t0, t1 = plan.legs[i - 1].arrival_time_s, plan.legs[i].arrival_time_s
        if t0 is None or t1 is None:
            continue
        c_end = courses_in[i] if i < len(courses_in) else courses_out[i]
        courses.append(math.atan2(math.sin(courses_out[i]) + math.sin(c_end),
                                  math.cos(courses_out[i]) + math.cos(c_end)))
        speeds.append(float(np.hypot(ends[i][0], ends[i][1])) / (t1 - t0))
        tas.append(plan.legs[i].tas_mps)
    return plan_wind_en_mps(courses, speeds, tas)
