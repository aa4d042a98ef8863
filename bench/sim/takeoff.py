"""The take-off phase of a flight: from the run-up on the brakes to the climb-out height, the
take-off controller (guidance.takeoff) flying JSBSim's ground reactions directly, then the
hand-over to the autopilot. The same code flies the bench's take-offs and the calibration of
their cost (bench.calibration.takeoff), so what the planner is told is what is flown."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from aircraft.errors import AircraftError
from aircraft.flight import engage_autopilot_from_manual
from aircraft.sim import Aircraft
from guidance.guide import GuidanceInput
from guidance.takeoff import (
    Runway,
    TakeoffCommand,
    TakeoffController,
    TakeoffInput,
    TakeoffSettings,
)

#: JSBSim's contact units of our model (aircraft/male/male.xml): three wheels, then the wing
#: tips and the tail
WHEELS = (0, 1, 2)
STRUCTURE = (3, 4, 5)

#: the direct commands a controller writes each step: JSBSim property, command field
DIRECT_COMMANDS = (
    ("fcs/throttle-cmd-norm[0]", "throttle"), ("fcs/left-brake-cmd-norm", "brake_norm"),
    ("fcs/right-brake-cmd-norm", "brake_norm"), ("fcs/steer-cmd-norm", "steer_norm"),
    ("fcs/rudder-cmd-norm", "rudder_norm"), ("fcs/aileron-cmd-norm", "aileron_norm"),
    ("fcs/elevator-cmd-norm", "elevator_norm"))


class TakeoffFailed(AircraftError):
    """The take-off could not be completed (no lift-off, or no climb-out, in the time allowed):
    the run cannot go on (exit 3, as a diverged simulation)."""


@dataclass(frozen=True)
class TakeoffFlown:
    """What one take-off did (simulation clock s, SI). The ground roll runs from brake release
    to the last wheel leaving the runway; `end_*` is the climb-out point, where the autopilot
    took over."""

    start_sim_s: float  # the run-up began (brakes on, take-off power)
    release_sim_s: float
    liftoff_sim_s: float
    end_sim_s: float
    fuel_start_kg: float
    fuel_end_kg: float
    ground_roll_m: float
    liftoff_along_m: float  # from the runway threshold, where the last wheel left it
    liftoff_tas_mps: float
    liftoff_ground_speed_mps: float
    end_along_m: float  # from the runway threshold along its heading
    end_xtrack_m: float  # right of the centreline
    end_alt_m: float
    max_xtrack_on_ground_m: float
    structure_contact: bool  # a wing tip or the tail touched the runway
    phases: tuple[tuple[str, float], ...]  # (phase, simulation s it began)
    #: (height above the runway m, simulation s, fuel kg, along m) at the first step at or
    #: above each of `fly_takeoff`'s `record_heights_agl_m` (the calibration's samples)
    crossings: tuple[tuple[float, float, float, float], ...] = ()

    @property
    def time_s(self) -> float:
        """Run-up to the climb-out point (s)."""
        return self.end_sim_s - self.start_sim_s

    @property
    def fuel_kg(self) -> float:
        """Fuel burnt from the run-up to the climb-out point (kg)."""
        return self.fuel_start_kg - self.fuel_end_kg


Observer = Callable[[GuidanceInput, TakeoffCommand], None]


def guidance_input(s) -> GuidanceInput:
    """Guidance's view (geodetic degrees, SI) of an `Aircraft.state()` snapshot."""
    return GuidanceInput(time_s=s.time_s, lat_deg=math.degrees(s.lat_rad),
                         lon_deg=math.degrees(s.lon_rad), alt_m=s.alt_m,
                         v_north_mps=s.v_north_mps, v_east_mps=s.v_east_mps, tas_mps=s.tas_mps,
                         mass_kg=s.mass_kg)


def fly_takeoff(ac: Aircraft, runway: Runway, settings: TakeoffSettings, *,
                climb_out_agl_m: float, observer: Observer | None = None,
                observe_every_steps: int = 12, on_phase: Callable[[str, float], None] | None = None,
                record_heights_agl_m: tuple[float, ...] = (),
                max_time_s: float = 900.0) -> TakeoffFlown:
    """Fly a take-off from the aircraft at rest on `runway` (aircraft.flight.start_on_runway)
    to `climb_out_agl_m` above the runway, then engage the autopilot holding the climb-out
    speed and climb rate, wings level. The controller runs at every JSBSim step (its laws
    were tuned so); `observer` sees the state every `observe_every_steps` steps and
    `on_phase(name, sim_s)` each phase as it begins; the crossing of each height of
    `record_heights_agl_m` (ascending, at most `climb_out_agl_m`) in the climb is recorded.
    TakeoffFailed when the climb-out height is not reached within `max_time_s`."""
    ctl = TakeoffController(runway, settings, ac.dt_s)
    wheels = [ac.node(f"gear/unit[{i}]/WOW") for i in WHEELS]
    structure = [ac.node(f"contact/unit[{i}]/WOW") for i in STRUCTURE]
    writes = [(ac.node(name), field) for name, field in DIRECT_COMMANDS]
    s = ac.state()
    start_s, fuel_start = s.time_s, s.fuel_kg
    phases: list[tuple[str, float]] = []
    release_along = liftoff = None
    max_xtrack = 0.0
    touched = False
    step = 0
    heights = list(record_heights_agl_m)
    crossings: list[tuple[float, float, float, float]] = []
    while True:
        on_ground = any(w.get_double_value() > 0 for w in wheels)
        touched |= any(w.get_double_value() > 0 for w in structure)
        cmd = ctl.update(TakeoffInput(s.time_s, math.degrees(s.lat_rad), math.degrees(s.lon_rad),
                                      s.alt_m, s.tas_mps, s.heading_rad, s.pitch_rad, s.roll_rad,
                                      s.p_rad_s, s.q_rad_s, s.r_rad_s, on_ground))
        if not phases or phases[-1][0] != cmd.phase:
            phases.append((cmd.phase, s.time_s))
            if on_phase is not None:
                on_phase(cmd.phase, s.time_s)
        for node, field in writes:
            node.set_double_value(getattr(cmd, field))
        if release_along is None and ctl.release_time_s is not None:
            release_along = cmd.along_m
        if on_ground:
            max_xtrack = max(max_xtrack, abs(cmd.xtrack_m))
            liftoff = None
        elif liftoff is None and release_along is not None:
            liftoff = (s.time_s, cmd.along_m, s.tas_mps, s.ground_speed_mps)
        if observer is not None and step % observe_every_steps == 0:
            observer(guidance_input(s), cmd)
        agl = s.alt_m - runway.elevation_m
        while heights and cmd.phase == "climb" and agl >= heights[0]:
            crossings.append((heights.pop(0), s.time_s, s.fuel_kg, cmd.along_m))
        if cmd.phase == "climb" and agl >= climb_out_agl_m:
            break
        if s.time_s - start_s > max_time_s:
            raise TakeoffFailed(f"no climb-out to {climb_out_agl_m:.0f} m above the runway "
                                f"in {max_time_s:.0f} s (phase {cmd.phase}, "
                                f"{s.alt_m - runway.elevation_m:.1f} m, {s.tas_mps:.1f} m/s)")
        ac.step()
        step += 1
        s = ac.state()
    engage_autopilot_from_manual(ac)
    assert liftoff is not None and release_along is not None  # climbing implies both
    return TakeoffFlown(
        start_sim_s=start_s, release_sim_s=ctl.release_time_s, liftoff_sim_s=liftoff[0],
        end_sim_s=s.time_s, fuel_start_kg=fuel_start, fuel_end_kg=s.fuel_kg,
        ground_roll_m=liftoff[1] - release_along, liftoff_along_m=liftoff[1],
        liftoff_tas_mps=liftoff[2],
        liftoff_ground_speed_mps=liftoff[3], end_along_m=cmd.along_m, end_xtrack_m=cmd.xtrack_m,
        end_alt_m=s.alt_m, max_xtrack_on_ground_m=max_xtrack, structure_contact=touched,
        phases=tuple(phases), crossings=tuple(crossings))


def weight_on_wheels(ac: Aircraft) -> bool:
    """Any wheel carries weight."""
    return any(ac.get(f"gear/unit[{i}]/WOW") > 0 for i in WHEELS)

