"""Take-off: run-up on the brakes, ground roll on the centreline, rotation at Vr, climb-out at Vy.

`TakeoffController.update` is called at the control rate with the aircraft state (read by the
caller through the wrapper: this module never touches JSBSim) and returns direct control
commands: throttle, brakes, nose-wheel steering, rudder, aileron and elevator. The autopilot
is not engaged during the take-off (it has no airspeed-through-pitch mode, which the climb at
Vy needs); the caller hands over to it after the climb-out.

Laws (SI, angles in rad):
- Centreline: the runway is a line through its threshold along its heading; the heading to
  hold is the runway's less atan(xtrack / lookahead), so the aircraft converges on the line
  with a lookahead of `centreline_lookahead_m`; nose-wheel steering and rudder (same sign) are
  proportional to the heading error with yaw-rate damping. On the ground the wings are held
  level by the aileron.
- Rotation: at Vr the elevator pitches the aircraft to `rotation_pitch_rad` (below the tail's
  ground-contact angle) with a PI law on pitch and pitch-rate damping, and holds it to lift-off.
- Climb-out: airborne, the pitch to hold comes from the airspeed error against Vy (speed by
  pitch, PI), bounded; the wings follow the runway heading through a bank command.

Vr and Vy come from the aircraft model (the caller derives them: Vr ~ 1.1 x the 1-g stall at
take-off mass, Vy the speed of the best climb rate), not from here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from guidance.control import clip, wrap_rad
from guidance.frames import LocalFrame
from guidance.runway import Runway  # its home; `from guidance.takeoff import Runway` works


@dataclass(frozen=True)
class TakeoffSettings:
    """Speeds and gains of the take-off (SI, rad)."""

    vr_mps: float
    vy_mps: float
    throttle: float = 1.0  # take-off boost (the model's 5-minute rating)
    runup_s: float = 3.0  # on the brakes at take-off power before release
    rotation_pitch_rad: float = math.radians(5.0)  # the tail touches at ~7.5 deg
    climb_pitch_max_rad: float = math.radians(15.0)
    climb_pitch_min_rad: float = 0.0
    centreline_lookahead_m: float = 60.0
    steer_gain_per_rad: float = 6.0  # full nose-wheel deflection at ~10 deg heading error
    steer_damping_s: float = 2.0
    rotation_rate_rad_s: float = math.radians(3.0)  # pitch command ramp at rotation
    rotation_elevator: float = -0.6  # feed-forward nose-up elevator while rotating
    # Pitching on the main wheels is unstable (lift acts ahead of them: ~15 kN m/rad at lift-off
    # against ~3 kN m of full elevator): the rotation needs a stiffer pitch loop than the climb.
    rotation_pitch_kp: float = 12.0
    pitch_kp: float = 2.5  # elevator per rad of pitch error (the autopilot's own gain)
    pitch_ki: float = 1.0
    pitch_kq: float = 3.0
    pitch_integral_max: float = 1.0
    speed_kp: float = 0.03  # rad of pitch per m/s of airspeed error
    speed_ki: float = 0.006
    roll_kp: float = 2.5
    roll_kp_rate: float = 1.0
    heading_to_bank: float = 1.0  # bank per rad of heading error in the climb
    bank_limit_rad: float = math.radians(10.0)
    airborne_after_s: float = 1.0  # off the ground this long: the climb-out begins


class TakeoffInput(NamedTuple):
    """Aircraft state as the take-off needs it (SI, geodetic degrees, rad)."""

    time_s: float
    lat_deg: float
    lon_deg: float
    alt_m: float
    tas_mps: float
    heading_rad: float
    pitch_rad: float
    roll_rad: float
    p_rad_s: float
    q_rad_s: float
    r_rad_s: float
    on_ground: bool  # any wheel carries weight


class TakeoffCommand(NamedTuple):
    """Controls for this step (normalised as JSBSim's commands: elevator -1 = full nose up)
    and where the aircraft is."""

    phase: str  # "runup", "roll", "rotate", "climb"
    throttle: float
    brake_norm: float
    steer_norm: float
    rudder_norm: float
    aileron_norm: float
    elevator_norm: float
    along_m: float  # from the threshold along the runway
    xtrack_m: float  # right of the centreline, positive




class TakeoffController:
    """One take-off from `runway`; `update` once per control step of `dt_s` seconds."""

    def __init__(self, runway: Runway, settings: TakeoffSettings, dt_s: float):
        if not (0.0 < settings.vr_mps < settings.vy_mps):
            raise ValueError(f"need 0 < Vr < Vy, got Vr {settings.vr_mps} Vy {settings.vy_mps}")
        self.runway = runway
        self.settings = settings
        self.dt_s = dt_s
        self._frame = LocalFrame(runway.threshold_lat_deg, runway.threshold_lon_deg,
                                 runway.elevation_m)
        self._start_s: float | None = None
        self._phase = "runup"
        self._pitch_integral = 0.0
        self._speed_integral = 0.0
        self._off_ground_s = 0.0
        self._rotation_start = (0.0, 0.0)  # (time, pitch) when Vr was reached
        self.release_time_s: float | None = None  # when the brakes came off
        self.liftoff_time_s: float | None = None  # last touch of the ground before the climb

    @property
    def phase(self) -> str:
        return self._phase

    def runway_position(self, lat_deg: float, lon_deg: float, alt_m: float) -> tuple[float, float]:
        """(along, right of the centreline) of a point, metres."""
        e, n, _ = self._frame.to_enu(lat_deg, lon_deg, alt_m)
        s, c = math.sin(self.runway.heading_rad), math.cos(self.runway.heading_rad)
        return float(e * s + n * c), float(e * c - n * s)

    def update(self, x: TakeoffInput) -> TakeoffCommand:
        st = self.settings
        if self._start_s is None:
            self._start_s = x.time_s
        along, xtrack = self.runway_position(x.lat_deg, x.lon_deg, x.alt_m)
        self._advance_phase(x)
        heading_cmd = self.runway.heading_rad - math.atan2(xtrack, st.centreline_lookahead_m)
        heading_err = wrap_rad(heading_cmd - x.heading_rad)
        brake = 1.0 if self._phase == "runup" else 0.0
        if self._phase in ("runup", "roll", "rotate"):
            yaw = clip(st.steer_gain_per_rad * heading_err - st.steer_damping_s * x.r_rad_s
                        * st.steer_gain_per_rad)
            # JSBSim: positive steer turns the nose right; positive rudder yaws the nose left
            steer, rudder = yaw, -yaw
            aileron = self._roll_law(0.0, x)
        else:
            steer = 0.0
            rudder = clip(-0.5 * heading_err)  # keeps the nose on the track while banking
            bank = clip(st.heading_to_bank * heading_err, -st.bank_limit_rad, st.bank_limit_rad)
            aileron = self._roll_law(bank, x)
        pitch_cmd = self._pitch_command(x)
        elevator = self._pitch_law(pitch_cmd, x)
        return TakeoffCommand(self._phase, st.throttle, brake, steer, rudder, aileron, elevator,
                              along, xtrack)

    # -- phases --
    def _advance_phase(self, x: TakeoffInput) -> None:
        st = self.settings
        if self._phase == "runup" and x.time_s - self._start_s >= st.runup_s:
            self._phase = "roll"
            self.release_time_s = x.time_s
        if self._phase == "roll" and x.tas_mps >= st.vr_mps:
            self._phase = "rotate"
            self._rotation_start = (x.time_s, x.pitch_rad)
        if self._phase == "rotate":
            if x.on_ground:
                self._off_ground_s = 0.0
                self.liftoff_time_s = None
            else:
                if self.liftoff_time_s is None:
                    self.liftoff_time_s = x.time_s
                self._off_ground_s += self.dt_s
                if self._off_ground_s >= st.airborne_after_s:
                    self._phase = "climb"
                    self._speed_integral = 0.0
                    # the feed-forward goes into the integral: no elevator step at the switch
                    self._pitch_integral -= st.rotation_elevator

    # -- laws --
    def _pitch_command(self, x: TakeoffInput) -> float:
        st = self.settings
        if self._phase in ("runup", "roll"):
            return 0.0
        if self._phase == "rotate":
            t0, pitch0 = self._rotation_start
            return min(st.rotation_pitch_rad, pitch0 + st.rotation_rate_rad_s * (x.time_s - t0))
        err = x.tas_mps - st.vy_mps  # too fast: pitch up
        cmd = st.rotation_pitch_rad + st.speed_kp * err + self._speed_integral
        if st.climb_pitch_min_rad < cmd < st.climb_pitch_max_rad:
            self._speed_integral += st.speed_ki * err * self.dt_s
        return clip(cmd, st.climb_pitch_min_rad, st.climb_pitch_max_rad)

    def _pitch_law(self, pitch_cmd: float, x: TakeoffInput) -> float:
        st = self.settings
        if self._phase in ("runup", "roll"):
            self._pitch_integral = 0.0
            return 0.0  # nose wheel on the ground: elevator neutral
        err = pitch_cmd - x.pitch_rad
        ff = st.rotation_elevator if self._phase == "rotate" else 0.0
        kp = st.rotation_pitch_kp if self._phase == "rotate" else st.pitch_kp
        raw = ff - (kp * err + self._pitch_integral) + st.pitch_kq * x.q_rad_s
        if -1.0 < raw < 1.0:  # conditional integration: no wind-up against the stops
            self._pitch_integral = clip(self._pitch_integral + st.pitch_ki * err * self.dt_s,
                                         -st.pitch_integral_max, st.pitch_integral_max)
        return clip(raw)

    def _roll_law(self, bank_cmd: float, x: TakeoffInput) -> float:
        st = self.settings
        return clip(st.roll_kp * (bank_cmd - x.roll_rad) - st.roll_kp_rate * x.p_rad_s)
