"""Engine-out glide guidance: the turn onto the track to the field, the straight glide down the
track, then a descending orbit over the field to the approach height; speed held by pitch.

`GlideController.update` is called at the guidance rate with the aircraft state (read by the
caller through the wrapper: this module never touches JSBSim) and returns autopilot
set-points. It flies a `GlideRoute` (the planner's `planner.glide.GlidePlan` is one; guidance
reads it by attribute and does not import the planner's module).

Speed by pitch, through the autopilot's vertical-speed channel: with the engine stopped the
throttle holds nothing, so the TAS error is turned into a vertical-speed set-point,
vs = -sink_planned + kp (TAS - TAS_cmd) + ki integral, and the autopilot's 60 Hz
vertical-speed -> pitch -> elevator loops (with their alpha protection, anti-windup and
descent-rate limit) fly it. Too fast: less descent (pitch up); too slow: more. With vertical
speed as the input, the speed error decays as dV/dt = -g kp (V - V_cmd) / V: a time constant
V / (g kp), ~15 s at 37 m/s with kp = 0.25, far below the inner loop's bandwidth, and a
4 Hz guidance rate is enough (a direct elevator law would need the 20+ Hz of the inner loops).
The sink feed-forward is the plan's, so the integral only carries the model's error.

Lateral: the turn is a constant bank in the planned direction until the ground track points at
the field (less the roll-out), as the planner's turn is; the track is the L1 law
(`guidance.lateral.l1_track`) on the line from where the turn ended to the field; the orbit is
the L1 law on the circle's tangent at the closest point with the centripetal acceleration
gs^2 / R fed forward, as guidance flies fly-by turns.

The caller writes, at every update: ap/roll-setpoint-rad = bank_rad, ap/vs-setpoint-mps =
vs_mps (ap/altitude-hold = 0), ap/tas-setpoint-mps = tas_mps (the autopilot's speed
protection reads it), ap/climb-rate-max-mps and ap/descent-rate-max-mps; with ap/roll-engaged,
ap/pitch-engaged = 1, ap/heading-hold = 0 and ap/airspeed-hold = 0 (throttle idle).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import Enum
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

from guidance.frames import LocalFrame
from guidance.guide import GuidanceInput
from guidance.lateral import L1Gains, L1Settings, l1_track, unit_and_length
from planner.flight_path import G0_MPS2


@runtime_checkable
class GlideRoute(Protocol):
    """What the glide guidance reads of a plan (ENU m in the caller's frame, m MSL, m/s, rad)."""

    turn_direction: int  # +1 right, -1 left, 0 no turn
    turn_bank_rad: float
    turn_tas_mps: float
    turn_sink_mps: float
    field_en: tuple[float, float]
    approach_alt_m: float
    schedule_alt_m: Sequence[float]  # ascending
    track_tas_mps: Sequence[float]
    track_sink_mps: Sequence[float]
    orbit_alt_m: Sequence[float]  # ascending
    orbit_tas_mps: Sequence[float]
    orbit_sink_mps: Sequence[float]
    orbit_centre_en: tuple[float, float]
    orbit_radius_m: float
    orbit_direction: int  # +1 clockwise (right turns), -1 anticlockwise


class GlidePhase(Enum):
    """Where the glide is: turning onto the track, on it, orbiting, or at the approach height."""

    TURN = "turn"
    TRACK = "track"
    ORBIT = "orbit"
    DONE = "done"


@dataclass(frozen=True, kw_only=True)
class GlideLawSettings:
    """Gains and limits of the glide law (SI, rad)."""

    speed_kp: float = 0.25  # m/s of vertical speed per m/s of TAS error (tau = V / (g kp))
    speed_ki_per_s: float = 0.01  # integral of the same, per second
    speed_integral_max_mps: float = 2.0  # the model error it may absorb
    climb_rate_max_mps: float = 2.5  # a zoom converts excess speed into height
    descent_rate_max_mps: float = 8.0
    ap_limit_margin_mps: float = 1.0  # the autopilot's own limits sit this far outside
    rollout_lead_s: float = 1.5  # the turn ends this long (at its turn rate) before the aim
    aim_window_rad: float = math.radians(3.0)  # ...or up to this far past it
    l1: L1Settings = field(default_factory=L1Settings)


class GlideCommand(NamedTuple):
    """Autopilot set-points for this step and where the glide is (SI, rad)."""

    phase: GlidePhase
    bank_rad: float
    vs_mps: float
    tas_mps: float
    climb_rate_max_mps: float
    descent_rate_max_mps: float
    distance_to_field_m: float
    xtrack_m: float  # from the track or the orbit circle, positive right
    finished: bool  # at or below the approach height, over the field (DONE)


def _wrap(angle: float) -> float:
    return math.remainder(angle, 2.0 * math.pi)


class GlideController:
    """One glide along `route`, positions converted into `frame` (the plan's ENU frame)."""

    def __init__(self, route: GlideRoute, frame: LocalFrame,
                 settings: GlideLawSettings | None = None):
        if not isinstance(route, GlideRoute):
            raise TypeError(f"glide route {type(route).__name__} lacks GlideRoute's fields")
        self.route = route
        self.frame = frame
        self.settings = settings or GlideLawSettings()
        self._gains = L1Gains.of(self.settings.l1)
        self._alt = np.asarray(route.schedule_alt_m, dtype=float)
        self._track = (self._alt, np.asarray(route.track_tas_mps, float),
                       np.asarray(route.track_sink_mps, float))
        self._orbit = (np.asarray(route.orbit_alt_m, float),
                       np.asarray(route.orbit_tas_mps, float),
                       np.asarray(route.orbit_sink_mps, float))
        self._phase = GlidePhase.TURN if route.turn_direction else GlidePhase.TRACK
        self._line: tuple[float, float, float, float, float] | None = None
        self._integral_mps = 0.0
        self._last_time_s: float | None = None
        self._last_course_rad: float | None = None
        self._turned_rad = 0.0  # ground course change in the turn so far, turning way positive
        #: (time s, altitude m MSL) when the track passed abeam the field
        self.arrival: tuple[float, float] | None = None
        #: (time s, east m, north m) when the turn ended
        self.turn_end: tuple[float, float, float] | None = None

    @property
    def phase(self) -> GlidePhase:
        return self._phase

    def update(self, x: GuidanceInput) -> GlideCommand:
        e, n, ve, vn = self.frame.horizontal_state(x.lat_deg, x.lon_deg, x.v_east_mps,
                                                   x.v_north_mps)
        dt = 0.0 if self._last_time_s is None else max(0.0, x.time_s - self._last_time_s)
        self._last_time_s = x.time_s
        fe, fn = self.route.field_en
        to_field = math.hypot(fe - e, fn - n)
        if self._line is None and self._phase in (GlidePhase.TURN, GlidePhase.TRACK) and \
                to_field <= self.route.orbit_radius_m:
            self.arrival = (x.time_s, x.alt_m)  # over the field before the track: orbit
            self._phase = GlidePhase.ORBIT
        if self._phase is GlidePhase.TURN:
            bank, xtrack = self._turn(x, e, n, ve, vn)
        if self._phase is GlidePhase.TRACK:
            if self._line is None:
                self._line = (e, n, *unit_and_length(e, n, fe, fn))
            bank, xtrack, along = l1_track(e, n, ve, vn, self._line[0], self._line[1],
                                           self._line[2], self._line[3], self._gains)
            if along >= self._line[4]:
                self.arrival = (x.time_s, x.alt_m)
                self._phase = (GlidePhase.ORBIT if x.alt_m > self.route.approach_alt_m
                               else GlidePhase.DONE)
        if self._phase in (GlidePhase.ORBIT, GlidePhase.DONE):
            bank, xtrack = self._circle(e, n, ve, vn)
            if x.alt_m <= self.route.approach_alt_m:
                self._phase = GlidePhase.DONE
        tas_cmd, sink = self._speed(x.alt_m)
        vs = self._speed_by_pitch(x.tas_mps, tas_cmd, sink, dt)
        st = self.settings
        return GlideCommand(self._phase, bank, vs, tas_cmd,
                            st.climb_rate_max_mps + st.ap_limit_margin_mps,
                            st.descent_rate_max_mps + st.ap_limit_margin_mps, to_field, xtrack,
                            self._phase is GlidePhase.DONE)

    # -- lateral --
    def _turn(self, x: GuidanceInput, e: float, n: float, ve: float, vn: float
              ) -> tuple[float, float]:
        """Constant bank until the ground track points at the field (less the roll-out)."""
        r, st = self.route, self.settings
        fe, fn = r.field_en
        course = math.atan2(ve, vn)
        if self._last_course_rad is not None:
            self._turned_rad += r.turn_direction * _wrap(course - self._last_course_rad)
        self._last_course_rad = course
        aim = r.turn_direction * _wrap(math.atan2(fe - e, fn - n) - course)
        rate = G0_MPS2 * math.tan(r.turn_bank_rad) / max(x.tas_mps, 1.0)
        # a full circle without aiming (a field inside the turn's circle): take the track
        if -st.aim_window_rad <= aim <= rate * st.rollout_lead_s or \
                self._turned_rad > 2.0 * math.pi:
            self._phase = GlidePhase.TRACK
            self.turn_end = (x.time_s, e, n)
            return 0.0, 0.0
        return r.turn_direction * r.turn_bank_rad, 0.0

    def _circle(self, e: float, n: float, ve: float, vn: float) -> tuple[float, float]:
        """L1 on the orbit's tangent at the closest point, centripetal acceleration fed forward."""
        r = self.route
        ce, cn = r.orbit_centre_en
        de, dn = e - ce, n - cn
        dist = math.hypot(de, dn)
        ue, un = (de / dist, dn / dist) if dist > 1e-6 else (1.0, 0.0)
        d = r.orbit_direction
        te, tn = (un, -ue) if d > 0 else (-un, ue)  # clockwise tangent for d = +1
        pe, pn = ce + r.orbit_radius_m * ue, cn + r.orbit_radius_m * un
        gs2 = ve * ve + vn * vn
        bank, xtrack, _ = l1_track(e, n, ve, vn, pe, pn, te, tn, self._gains,
                                   d * gs2 / r.orbit_radius_m)
        return bank, xtrack

    # -- speed --
    def _speed(self, alt_m: float) -> tuple[float, float]:
        """(TAS to fly, planned sink) of the phase at this altitude."""
        if self._phase is GlidePhase.TURN:
            return self.route.turn_tas_mps, self.route.turn_sink_mps
        alt, tas, sink = self._track if self._phase is GlidePhase.TRACK else self._orbit
        return float(np.interp(alt_m, alt, tas)), float(np.interp(alt_m, alt, sink))

    def _speed_by_pitch(self, tas_mps: float, tas_cmd_mps: float, sink_mps: float, dt: float
                        ) -> float:
        """Vertical-speed set-point holding TAS: feed-forward sink, PI on the TAS error;
        conditional integration (no wind-up while the command is clipped)."""
        st = self.settings
        err = tas_mps - tas_cmd_mps  # too fast: less descent
        raw = -sink_mps + st.speed_kp * err + self._integral_mps
        vs = min(st.climb_rate_max_mps, max(-st.descent_rate_max_mps, raw))
        if vs == raw:
            self._integral_mps = min(st.speed_integral_max_mps, max(
                -st.speed_integral_max_mps, self._integral_mps + st.speed_ki_per_s * err * dt))
        return vs
