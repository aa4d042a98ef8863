"""Landing: from the final-approach fix, a stabilised approach on the glide path, the flare,
the touchdown and the rollout to a stop; or a go-around.

`LandingController.update` is called at the control rate with the aircraft state (read by the
caller: this module never touches JSBSim) and returns direct control commands like the
take-off's: throttle, brakes, nose-wheel steering, rudder, aileron and elevator. The caller
disengages the autopilot (its pitch, roll, airspeed loops and its yaw damper, which adds to
the rudder) when it hands over at the FAF, and passes the elevator and throttle it was flying
with (`elevator_trim_norm`, `throttle_trim`) so that the hand-over causes no jump.

Phases (`phase`, logged with their start times in `phases`): "final", "flare", "touchdown",
"rollout", "stopped"; or "go_around" from final or flare. Laws (SI, angles in rad):
- Glide path: a straight line at `glide_path_rad` down to the runway at `aim_point_m` from the
  threshold, for the main wheels (their height is the centre of gravity's less the gear's
  depth below it, pitch included). The vertical speed to fly is the path's (ground speed along
  the runway x tan(angle)) plus the height error over `path_time_s`; the pitch follows from it
  (flight-path feed-forward vs/V, PI on the vertical-speed error), and the elevator from the
  pitch (PI and pitch-rate damping, the take-off's law). Speed by throttle (PI with the path's
  vertical speed fed forward), so the approach is flown on the path at Vref.
- Engine out (`engine_out`): throttle 0; the same path law by pitch, the speed floats where
  the drag balances the path's gravity component: the path must be steeper than the glide at
  the lowest usable speed (this model: 3.7 deg feathered, 5.7 deg windmilling), e.g. 5 deg
  feathered at ~42 m/s, 7 deg windmilling. Whatever the mode, below Vref less
  `min_speed_margin_mps` the pitch gives way to speed (the path is lost before the airspeed).
- Lateral: the L1 law (`guidance.lateral`) on the centreline with a short period gives the
  bank; the ground track follows the centreline so the aircraft crabs into the wind; the
  rudder coordinates (washed-out yaw rate and sideslip, as the autopilot's yaw damper).
- Flare: below `flare_height_m` of wheel height, or `flare_time_s` of the sink rate when that
  is higher (a steep dead-stick path), the vertical speed asked decays with the height,
  vs = -(h / tau) - `touchdown_sink_mps`, tau set at the flare's start so that the law starts
  at the sink rate then flown; the pitch is held below `flare_pitch_max_rad` (the tail
  touches the runway at ~7.5 deg) and may change faster; the speed asked drops by
  `flare_speed_drop_mps` only (some power to the touchdown: without flaps, a flare that bleeds
  speed would need more pitch than the tail allows). Below `decrab_height_m` the rudder
  decrabs: the heading is brought to the runway's (PI), the bank (within
  `flare_bank_limit_rad`) holds the centreline in the sideslip, with a stiffer roll loop
  (`decrab_roll_kp`) against the sideslip's dihedral effect.
- Touchdown (a main wheel carries weight): power off, the pitch is lowered at
  `derotation_rate_rad_s` until the nose wheel is down; the rudder keeps the decrab's law
  and its integral (the rudder the crosswind needs) on the heading that leads back to the
  centreline, the nose-wheel steering joins it once down.
- Rollout: brakes ramped to `brake_norm`, nose-wheel steering and rudder on the centreline
  (the take-off's law), wings level; "stopped" below `stopped_speed_mps`, brakes held.
- Go-around (from final or flare; none with the engine out): full power, speed by pitch at
  `go_around_speed_mps`, wings on the runway heading. Reasons (`go_around_reason`): not
  stabilised below `gate_height_m` (speed, sink rate, glide path or centreline outside the
  tolerances of the Flight Safety Foundation's stabilised-approach criteria, ALAR Briefing
  Note 7.1: speed Vref..Vref + 20 kt, sink rate at most 1,000 ft/min, within about one dot of
  glide path and localizer) for `unstable_for_s` in a row, a crosswind over
  `crosswind_limit_mps`, or not on the ground at the end of the touchdown zone. Deciding
  between another approach and a diversion is the supervisor's: this controller only climbs
  straight ahead.

Vref (about 1.3 x the 1-g stall at landing mass) and the go-around speed come from the
aircraft model (the caller's), as Vr and Vy do for the take-off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from guidance.control import clip, wrap_rad
from guidance.lateral import L1Gains, L1Settings, l1_track
from guidance.runway import Runway

G0_MPS2 = 9.80665


@dataclass(frozen=True)
class LandingSettings:
    """Speeds, path and gains of the landing (SI, rad)."""

    vref_mps: float
    go_around_speed_mps: float | None = None  # None: 1.1 x Vref
    glide_path_rad: float = math.radians(3.0)
    aim_point_m: float = 200.0  # where the glide path meets the runway, from the threshold
    engine_out: bool = False
    #: the demonstrated crosswind (tests/guidance/test_landing.py: 10 m/s passes every check)
    crosswind_limit_mps: float = 10.0
    # gear geometry below the centre of gravity (male.xml: mains 0.90 m below, 0.25 m aft)
    gear_below_cg_m: float = 0.90
    gear_aft_of_cg_m: float = 0.25
    # vertical
    path_time_s: float = 5.0  # a height error off the path is corrected over this
    path_vs_correction_max_mps: float = 1.5
    vs_kp: float = 0.05  # rad of pitch per m/s of vertical-speed error
    vs_ki: float = 0.01
    vs_integral_max_rad: float = math.radians(5.0)
    pitch_min_rad: float = math.radians(-10.0)
    pitch_max_rad: float = math.radians(12.0)
    pitch_rate_max_rad_s: float = math.radians(3.0)  # of the pitch command
    pitch_kp: float = 2.5  # elevator per rad of pitch error (the autopilot's own gain)
    pitch_ki: float = 1.0
    pitch_kq: float = 3.0
    pitch_integral_max: float = 1.0
    min_speed_margin_mps: float = 3.0  # below Vref less this, pitch gives way to speed
    min_speed_pitch_per_mps: float = 0.02
    # speed by throttle (powered)
    speed_kp: float = 0.08  # throttle per m/s (the autopilot's gains)
    speed_ki: float = 0.02
    throttle_per_vs: float = 0.04  # feed-forward per m/s of vertical speed asked
    throttle_min: float = 0.0
    throttle_max: float = 1.0
    # flare
    flare_height_m: float = 5.5  # at least; or `flare_time_s` of the sink rate, the higher
    flare_time_s: float = 3.0
    flare_pitch_rate_max_rad_s: float = math.radians(6.0)
    flare_speed_drop_mps: float = 1.0  # the speed asked in the flare: Vref less this
    touchdown_sink_mps: float = 0.3
    flare_pitch_max_rad: float = math.radians(6.0)
    flare_bank_limit_rad: float = math.radians(4.0)
    decrab_height_m: float = 3.0  # the decrab starts in the flare below this wheel height
    #: roll gain while decrabbing: the sideslip's dihedral effect (male.xml: Cl_beta = -0.10
    #: against Cl_da = 0.18 /rad) takes half the aileron travel at 17 deg of sideslip, which
    #: the final's gain would leave as 10 deg of bank error (an integral, tried on final, made
    #: the lateral loop oscillate with the L1 law)
    decrab_roll_kp: float = 6.0
    decrab_kp: float = 6.0  # rudder per rad of heading error against the runway's
    decrab_ki: float = 2.0
    decrab_kr: float = 4.0  # rudder per rad/s of yaw rate
    # lateral (air)
    l1_period_s: float = 14.0
    l1_damping: float = 0.8
    bank_limit_rad: float = math.radians(15.0)
    roll_kp: float = 2.5
    roll_kp_rate: float = 1.0
    yaw_damper_kr: float = 2.0  # rudder per rad/s of washed-out yaw rate
    yaw_damper_kbeta: float = 2.0  # rudder per rad of sideslip
    yaw_washout_s: float = 2.0
    # ground
    derotation_rate_rad_s: float = math.radians(2.0)
    centreline_lookahead_m: float = 60.0
    steer_gain_per_rad: float = 6.0
    steer_damping_s: float = 2.0
    brake_norm: float = 0.5
    brake_ramp_s: float = 1.0
    stopped_speed_mps: float = 0.5
    # stabilised approach (below the gate) and the other go-around triggers
    gate_height_m: float = 150.0  # 500 ft, FSF's visual-approach gate
    speed_low_mps: float = 2.5  # below Vref
    speed_high_mps: float = 10.3  # 20 kt above Vref
    sink_max_mps: float = 5.08  # 1,000 ft/min
    path_tolerance_rad: float = math.radians(0.35)  # about one dot of glide path
    path_tolerance_min_m: float = 3.0
    centreline_tolerance_rad: float = math.radians(1.25)  # about one dot of localizer
    centreline_tolerance_min_m: float = 7.5
    #: a criterion must fail this long to call the go-around: a gust is not an unstable
    #: approach
    unstable_for_s: float = 3.0

    def __post_init__(self) -> None:
        if not self.vref_mps > 0.0:
            raise ValueError(f"vref_mps must be positive, got {self.vref_mps}")
        if not math.radians(1.0) <= self.glide_path_rad <= math.radians(8.0):
            raise ValueError(f"glide_path_rad {self.glide_path_rad} outside 1..8 deg")
        if not 0.0 < self.flare_height_m < self.gate_height_m:
            raise ValueError("need 0 < flare_height_m < gate_height_m")

    @property
    def go_around_mps(self) -> float:
        """The go-around's climb speed (m/s)."""
        return self.go_around_speed_mps or 1.1 * self.vref_mps


class LandingInput(NamedTuple):
    """Aircraft state as the landing needs it (SI, geodetic degrees, rad), and the wind the
    caller knows (air-mass velocity, m/s): it decides the crosswind go-around."""

    time_s: float
    lat_deg: float
    lon_deg: float
    alt_m: float
    tas_mps: float
    v_north_mps: float
    v_east_mps: float
    vs_mps: float  # up
    heading_rad: float
    pitch_rad: float
    roll_rad: float
    beta_rad: float
    p_rad_s: float
    q_rad_s: float
    r_rad_s: float
    mains_on_ground: bool  # a main wheel carries weight
    nose_on_ground: bool
    wind_north_mps: float = 0.0
    wind_east_mps: float = 0.0


class LandingCommand(NamedTuple):
    """Controls for this step (normalised as JSBSim's commands: elevator -1 = full nose up,
    positive rudder yaws the nose left, positive steering turns it right) and where the
    aircraft is."""

    phase: str
    throttle: float
    brake_norm: float
    steer_norm: float
    rudder_norm: float
    aileron_norm: float
    elevator_norm: float
    along_m: float  # from the threshold along the runway
    xtrack_m: float  # right of the centreline, positive
    height_m: float  # of the main wheels above the runway
    path_error_m: float  # height above the glide path (positive: high)




def crosswind_mps(runway: Runway, wind_north_mps: float, wind_east_mps: float) -> float:
    """Component of the wind (air-mass velocity) across the runway, positive blowing to the
    right of the landing direction (a wind from the left), m/s."""
    s, c = runway.unit_en
    return wind_east_mps * c - wind_north_mps * s


def headwind_mps(runway: Runway, wind_north_mps: float, wind_east_mps: float) -> float:
    """Component of the wind against the landing direction (positive: a headwind), m/s."""
    s, c = runway.unit_en
    return -(wind_east_mps * s + wind_north_mps * c)


class LandingController:
    """One landing on `runway` from the FAF; `update` once per control step of `dt_s` s."""

    def __init__(self, runway: Runway, settings: LandingSettings, dt_s: float, *,
                 elevator_trim_norm: float = 0.0, throttle_trim: float = 0.5):
        if not dt_s > 0.0:
            raise ValueError(f"dt_s must be positive, got {dt_s}")
        self.runway = runway
        self.settings = settings
        self.dt_s = dt_s
        st = settings
        self._gains = L1Gains.of(L1Settings(period_s=st.l1_period_s, damping=st.l1_damping,
                                            bank_limit_rad=st.bank_limit_rad))
        self._tan_gp = math.tan(st.glide_path_rad)
        self._phase = "final"
        self.phases: list[tuple[float, str]] = []  # (start time, phase)
        self.go_around_reason: str | None = None
        self.touchdown_time_s: float | None = None
        self._unstable_since_s: float | None = None
        self._pitch_integral = -elevator_trim_norm  # the elevator at hand-over, held
        self._throttle_integral = 0.0 if st.engine_out else throttle_trim
        self._vs_integral = 0.0
        self._pitch_base: float | None = None  # pitch less flight path at hand-over
        self._pitch_cmd: float | None = None
        self._flare_tau_s = 1.0
        self._washout = 0.0  # state of the yaw-rate washout
        self._decrab_integral = 0.0
        self._decrabbing = False
        self._ground_pitch_cmd = 0.0
        self._brake_start_s: float | None = None

    @property
    def phase(self) -> str:
        return self._phase

    # -- geometry --
    def wheel_height_m(self, alt_m: float, pitch_rad: float) -> float:
        """Height of the main wheels above the runway (m), from the CG's altitude."""
        st = self.settings
        return (alt_m - self.runway.elevation_m - st.gear_below_cg_m * math.cos(pitch_rad)
                - st.gear_aft_of_cg_m * math.sin(pitch_rad))

    def path_height_m(self, along_m: float) -> float:
        """Height of the glide path above the runway at `along_m` from the threshold (m);
        zero past the aim point."""
        return max(0.0, (self.settings.aim_point_m - along_m) * self._tan_gp)

    # -- the step --
    def update(self, x: LandingInput) -> LandingCommand:
        st = self.settings
        east, north, _ = self.runway.frame.to_enu(x.lat_deg, x.lon_deg, self.runway.elevation_m)
        along, xtrack = self.runway.along_xtrack_of_en(float(east), float(north))
        ue, un = self.runway.unit_en
        gs_along = x.v_east_mps * ue + x.v_north_mps * un
        height = self.wheel_height_m(x.alt_m, x.pitch_rad)
        path_error = height - self.path_height_m(along)
        if self._pitch_base is None:
            self._pitch_base = x.pitch_rad - x.vs_mps / max(x.tas_mps, 15.0)
            self._pitch_cmd = x.pitch_rad
            self.phases.append((x.time_s, self._phase))
        self._advance_phase(x, along, xtrack, height, path_error, gs_along)
        self._washout += (x.r_rad_s - self._washout) * min(1.0, self.dt_s / st.yaw_washout_s)
        phase = self._phase
        if phase in ("final", "flare", "go_around"):
            cmd = self._airborne(x, float(east), float(north), gs_along, height, path_error)
        else:
            cmd = self._on_ground(x, xtrack)
        throttle, brake, steer, rudder, aileron, elevator = cmd
        return LandingCommand(phase, throttle, brake, steer, rudder, aileron, elevator, along,
                              xtrack, height, path_error)

    # -- phases --
    def _set_phase(self, phase: str, time_s: float) -> None:
        self._phase = phase
        self.phases.append((time_s, phase))

    def _advance_phase(self, x: LandingInput, along: float, xtrack: float, height: float,
                       path_error: float, gs_along: float) -> None:
        st = self.settings
        if self._phase in ("final", "flare") and not st.engine_out:
            reason = self._go_around_reason(x, along, xtrack, height, path_error)
            if reason is not None:
                self.go_around_reason = reason
                self._set_phase("go_around", x.time_s)
                self._vs_integral = 0.0
                return
        elif self._phase in ("final", "flare") and self.go_around_reason is None:
            # engine out: no go-around is possible; the reason is still told
            self.go_around_reason = self._go_around_reason(x, along, xtrack, height,
                                                           path_error)
        sink = max(-x.vs_mps, 0.0)
        if self._phase == "final" and height <= max(st.flare_height_m, st.flare_time_s * sink):
            self._flare_tau_s = height / max(sink - st.touchdown_sink_mps, 0.3)
            self._set_phase("flare", x.time_s)
        if self._phase in ("final", "flare") and x.mains_on_ground:
            self.touchdown_time_s = x.time_s
            self._ground_pitch_cmd = x.pitch_rad
            self._set_phase("touchdown", x.time_s)
        if self._phase == "touchdown" and x.nose_on_ground:
            self._brake_start_s = x.time_s
            self._set_phase("rollout", x.time_s)
        if self._phase == "rollout" and math.hypot(x.v_north_mps, x.v_east_mps) \
                < st.stopped_speed_mps:
            self._set_phase("stopped", x.time_s)

    def _go_around_reason(self, x: LandingInput, along: float, xtrack: float, height: float,
                          path_error: float) -> str | None:
        """Why this approach must be abandoned now, or None."""
        st = self.settings
        cross = crosswind_mps(self.runway, x.wind_north_mps, x.wind_east_mps)
        if abs(cross) > st.crosswind_limit_mps:
            return (f"crosswind {abs(cross):.1f} m/s over the limit "
                    f"{st.crosswind_limit_mps:.1f} m/s")
        if self._phase == "flare" and along > self.runway.touchdown_zone_m()[1]:
            return (f"long landing: still airborne {along:.0f} m past the threshold, beyond the "
                    f"touchdown zone")
        unstable = self._unstable_reason(x, along, xtrack, height, path_error)
        if unstable is None:
            self._unstable_since_s = None
            return None
        if self._unstable_since_s is None:
            self._unstable_since_s = x.time_s
        if x.time_s - self._unstable_since_s + 1e-9 >= st.unstable_for_s:
            return unstable
        return None

    def _unstable_reason(self, x: LandingInput, along: float, xtrack: float, height: float,
                         path_error: float) -> str | None:
        """Which stabilised-approach criterion is not met now (below the gate, on final)."""
        st = self.settings
        if self._phase != "final" or height > st.gate_height_m:
            return None
        if x.tas_mps < st.vref_mps - st.speed_low_mps:
            return f"not stabilised: {x.tas_mps:.1f} m/s below Vref {st.vref_mps:.1f} m/s"
        if x.tas_mps > st.vref_mps + st.speed_high_mps:
            return f"not stabilised: {x.tas_mps:.1f} m/s over Vref {st.vref_mps:.1f} m/s"
        if -x.vs_mps > st.sink_max_mps:
            return f"not stabilised: sink rate {-x.vs_mps:.1f} m/s"
        to_aim = max(st.aim_point_m - along, 0.0)
        path_tol = max(st.path_tolerance_min_m, to_aim * math.tan(st.path_tolerance_rad))
        if abs(path_error) > path_tol:
            return f"not stabilised: {path_error:+.1f} m off the glide path"
        to_end = max(self.runway.length_m - along, 0.0)
        line_tol = max(st.centreline_tolerance_min_m,
                       to_end * math.tan(st.centreline_tolerance_rad))
        if abs(xtrack) > line_tol:
            return f"not stabilised: {xtrack:+.1f} m off the centreline"
        return None

    # -- airborne laws --
    def _airborne(self, x: LandingInput, east: float, north: float, gs_along: float,
                  height: float, path_error: float) -> tuple[float, ...]:
        st = self.settings
        phase = self._phase
        # lateral: L1 on the centreline (or straight ahead on the go-around)
        bank, _, _ = l1_track(east, north, x.v_east_mps, x.v_north_mps, 0.0, 0.0,
                              *self.runway.unit_en, self._gains)
        if phase == "flare":
            bank = clip(bank, -st.flare_bank_limit_rad, st.flare_bank_limit_rad)
        if phase == "flare" and (self._decrabbing or height < st.decrab_height_m):
            self._decrabbing = True
            rudder = self._heading_rudder(wrap_rad(self.runway.heading_rad - x.heading_rad), x)
        else:
            rudder = clip(st.yaw_damper_kr * (x.r_rad_s - self._washout)
                           - st.yaw_damper_kbeta * x.beta_rad)
        if phase == "go_around":
            course = math.atan2(x.v_east_mps, x.v_north_mps)
            bank = clip(1.0 * wrap_rad(self.runway.heading_rad - course), -st.bank_limit_rad,
                         st.bank_limit_rad)
        aileron = self._roll_law(bank, x, st.decrab_roll_kp if self._decrabbing else st.roll_kp)
        # vertical
        if phase == "go_around":
            pitch_target = self._go_around_pitch(x)
            throttle = st.throttle_max
        else:
            if phase == "flare":
                vs_cmd = -(max(height, 0.0) / self._flare_tau_s) - st.touchdown_sink_mps
                pitch_hi = st.flare_pitch_max_rad
            else:
                correction = clip(-path_error / st.path_time_s, -st.path_vs_correction_max_mps,
                                   st.path_vs_correction_max_mps)
                vs_cmd = -max(gs_along, 0.0) * self._tan_gp + correction
                pitch_hi = st.pitch_max_rad
            pitch_target = self._path_pitch(x, vs_cmd, pitch_hi)
            throttle = self._throttle(x, vs_cmd)
        step = (st.flare_pitch_rate_max_rad_s if phase == "flare"
                else st.pitch_rate_max_rad_s) * self.dt_s
        self._pitch_cmd = clip(pitch_target, self._pitch_cmd - step, self._pitch_cmd + step)
        elevator = self._pitch_law(self._pitch_cmd, x)
        return throttle, 0.0, 0.0, rudder, aileron, elevator

    def _roll_law(self, bank_cmd: float, x: LandingInput, kp: float | None = None) -> float:
        """Aileron for `bank_cmd`: proportional on the bank error with roll-rate damping."""
        st = self.settings
        gain = st.roll_kp if kp is None else kp
        return clip(gain * (bank_cmd - x.roll_rad) - st.roll_kp_rate * x.p_rad_s)

    def _heading_rudder(self, heading_err: float, x: LandingInput) -> float:
        """Rudder bringing the heading to the runway's (PI with yaw-rate damping); the flare's
        decrab, and the rudder on the ground."""
        st = self.settings
        raw = -(st.decrab_kp * heading_err + self._decrab_integral) + st.decrab_kr * x.r_rad_s
        if -1.0 < raw < 1.0:
            self._decrab_integral = clip(self._decrab_integral
                                          + st.decrab_ki * heading_err * self.dt_s)
        return clip(raw)

    def _path_pitch(self, x: LandingInput, vs_cmd: float, pitch_hi: float) -> float:
        """Pitch for the vertical speed `vs_cmd` (flight-path feed-forward and PI), giving way
        to speed below the minimum."""
        st = self.settings
        tas = max(x.tas_mps, 15.0)
        err = vs_cmd - x.vs_mps
        cmd = self._pitch_base + vs_cmd / tas + st.vs_kp * err + self._vs_integral
        slow = st.vref_mps - st.min_speed_margin_mps - x.tas_mps
        if slow > 0.0:
            cmd -= st.min_speed_pitch_per_mps * slow
        if st.pitch_min_rad < cmd < pitch_hi and slow <= 0.0:
            self._vs_integral = clip(self._vs_integral + st.vs_ki * err * self.dt_s,
                                      -st.vs_integral_max_rad, st.vs_integral_max_rad)
        return clip(cmd, st.pitch_min_rad, pitch_hi)

    def _throttle(self, x: LandingInput, vs_cmd: float) -> float:
        st = self.settings
        if st.engine_out:
            return 0.0
        target = st.vref_mps - (st.flare_speed_drop_mps if self._phase == "flare" else 0.0)
        err = target - x.tas_mps
        raw = st.speed_kp * err + st.throttle_per_vs * vs_cmd + self._throttle_integral
        if st.throttle_min < raw < st.throttle_max or (raw >= st.throttle_max) != (err > 0):
            self._throttle_integral = clip(self._throttle_integral + st.speed_ki * err
                                            * self.dt_s, 0.0, 1.0)
        return clip(raw, st.throttle_min, st.throttle_max)

    def _go_around_pitch(self, x: LandingInput) -> float:
        """Speed by pitch at the go-around speed: too fast, pitch up (rad)."""
        st = self.settings
        err = x.tas_mps - st.go_around_mps
        cmd = self._pitch_base + math.radians(5.0) + 0.03 * err + self._vs_integral
        if 0.0 < cmd < st.pitch_max_rad:
            self._vs_integral = clip(self._vs_integral + 0.006 * err * self.dt_s,
                                      -st.vs_integral_max_rad, st.vs_integral_max_rad)
        return clip(cmd, 0.0, st.pitch_max_rad)

    def _pitch_law(self, pitch_cmd: float, x: LandingInput) -> float:
        """Elevator for `pitch_cmd`: PI on the pitch error with pitch-rate damping."""
        st = self.settings
        err = pitch_cmd - x.pitch_rad
        raw = -(st.pitch_kp * err + self._pitch_integral) + st.pitch_kq * x.q_rad_s
        if -1.0 < raw < 1.0:  # conditional integration: no wind-up against the stops
            self._pitch_integral = clip(self._pitch_integral + st.pitch_ki * err * self.dt_s,
                                         -st.pitch_integral_max, st.pitch_integral_max)
        return clip(raw)

    # -- ground laws --
    def _on_ground(self, x: LandingInput, xtrack: float) -> tuple[float, ...]:
        st = self.settings
        heading_cmd = self.runway.heading_rad - math.atan2(xtrack, st.centreline_lookahead_m)
        heading_err = wrap_rad(heading_cmd - x.heading_rad)
        # positive steer: nose right; positive rudder: nose left. The rudder keeps the flare's
        # heading law and its integral (the rudder the crosswind needs), the steering takes
        # over as the rudder loses its authority with speed
        steer = clip(st.steer_gain_per_rad * (heading_err - st.steer_damping_s * x.r_rad_s))
        rudder = self._heading_rudder(heading_err, x)
        aileron = self._roll_law(0.0, x)
        if self._phase == "touchdown":
            self._ground_pitch_cmd = max(0.0, self._ground_pitch_cmd
                                         - st.derotation_rate_rad_s * self.dt_s)
            elevator = self._pitch_law(self._ground_pitch_cmd, x)
            return 0.0, 0.0, 0.0, rudder, aileron, elevator
        if self._phase == "stopped":
            return 0.0, 1.0, steer, rudder, aileron, 0.0
        ramp = (x.time_s - self._brake_start_s) / st.brake_ramp_s
        brake = st.brake_norm * clip(ramp, 0.0, 1.0)
        return 0.0, brake, steer, rudder, aileron, 0.0
