"""The landing phase of a flight: from the final-approach fix to a stop (or a go-around), the
landing controller (guidance.landing) flying JSBSim's ground reactions directly, the
autopilot off. The same code flies the bench's landings and the calibration of their cost
(bench.calibration.landing)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from aircraft.sim import Aircraft
from bench.sim.takeoff import DIRECT_COMMANDS, guidance_input
from guidance.guide import GuidanceInput
from guidance.landing import LandingCommand, LandingController, LandingInput, LandingSettings
from guidance.runway import Runway

MAINS, NOSE, STRUCTURE = (1, 2), 0, (3, 4, 5)  # male.xml's contact units
#: a go-around is flown this long (climbing straight ahead at full power) before the caller
#: takes over again
GO_AROUND_S = 10.0


@dataclass(frozen=True)
class LandingFlown:
    """What one landing did (simulation clock s, SI; along/xtrack in the runway's frame from
    the threshold). Touchdown is the first main-wheel contact; nan where it did not happen."""

    start_sim_s: float
    end_sim_s: float
    fuel_start_kg: float
    fuel_end_kg: float
    phases: tuple[tuple[str, float], ...]  # (phase, simulation s it began)
    go_around_reason: str | None
    touchdown_along_m: float
    touchdown_sink_mps: float
    touchdown_xtrack_m: float
    touchdown_tas_mps: float
    max_rollout_xtrack_m: float
    stop_along_m: float
    stop_xtrack_m: float
    stopped: bool
    stopped_on_runway: bool
    structure_contact: bool
    #: (height of the main wheels above the runway m, simulation s, fuel kg) at the first
    #: step at or below each of `fly_landing`'s `record_heights_m` (the calibration's samples)
    crossings: tuple[tuple[float, float, float], ...] = ()

    @property
    def time_s(self) -> float:
        """From the hand-over at the FAF to the stop (or the end of the go-around), s."""
        return self.end_sim_s - self.start_sim_s

    @property
    def fuel_kg(self) -> float:
        return self.fuel_start_kg - self.fuel_end_kg


Observer = Callable[[GuidanceInput, LandingCommand], None]


def fly_landing(ac: Aircraft, runway: Runway, settings: LandingSettings, *,
                wind_en_mps: tuple[float, float], observer: Observer | None = None,
                observe_every_steps: int = 12,
                on_phase: Callable[[str, float], None] | None = None,
                record_heights_m: tuple[float, ...] = (), max_time_s: float = 900.0
                ) -> LandingFlown:
    """Hand the aircraft, at the FAF, from the autopilot to the landing controller and fly to
    a stop, or `GO_AROUND_S` into a go-around (the controller's decision: not stabilised, the
    crosswind over its limit), or `max_time_s`. The controller runs at every JSBSim step;
    `wind_en_mps` is the wind the aircraft knows (air mass, towards east and north)."""
    if settings.engine_out:
        ac.set("fcs/throttle-cmd-norm[0]", 0.0)
    ctl = LandingController(runway, settings, ac.dt_s,
                            elevator_trim_norm=ac.get("fcs/elevator-pos-norm"),
                            throttle_trim=ac.get("fcs/throttle-pos-norm[0]"))
    for mode in ("ap/roll-engaged", "ap/pitch-engaged", "ap/airspeed-hold", "ap/yaw-damper"):
        ac.set(mode, 0)
    mains = [ac.node(f"gear/unit[{i}]/WOW") for i in MAINS]
    nose = ac.node(f"gear/unit[{NOSE}]/WOW")
    structure = [ac.node(f"contact/unit[{i}]/WOW") for i in STRUCTURE]
    writes = [(ac.node(name), field) for name, field in DIRECT_COMMANDS]
    we, wn = wind_en_mps
    s = ac.state()
    start, fuel0 = s.time_s, s.fuel_kg
    phases: list[tuple[str, float]] = []
    heights = sorted(record_heights_m, reverse=True)
    crossings: list[tuple[float, float, float]] = []
    td = None
    max_x = 0.0
    touched = False
    step = 0
    while True:
        on_mains = any(m.get_double_value() > 0 for m in mains)
        x = LandingInput(s.time_s, math.degrees(s.lat_rad), math.degrees(s.lon_rad), s.alt_m,
                         s.tas_mps, s.v_north_mps, s.v_east_mps, s.vs_mps, s.heading_rad,
                         s.pitch_rad, s.roll_rad, s.beta_rad, s.p_rad_s, s.q_rad_s, s.r_rad_s,
                         on_mains, nose.get_double_value() > 0, wn, we)
        cmd = ctl.update(x)
        if not phases or phases[-1][0] != cmd.phase:
            phases.append((cmd.phase, s.time_s))
            if on_phase is not None:
                on_phase(cmd.phase, s.time_s)
        for node, field in writes:
            node.set_double_value(getattr(cmd, field))
        touched |= any(w.get_double_value() > 0 for w in structure)
        while heights and cmd.height_m <= heights[0]:
            crossings.append((heights.pop(0), s.time_s, s.fuel_kg))
        if td is None and on_mains:
            td = (cmd.along_m, -s.vs_mps, cmd.xtrack_m, s.tas_mps)
        if td is not None:
            max_x = max(max_x, abs(cmd.xtrack_m))
        if observer is not None and step % observe_every_steps == 0:
            observer(guidance_input(s), cmd)
        if (cmd.phase == "stopped" or s.time_s - start > max_time_s
                or (cmd.phase == "go_around" and s.time_s - phases[-1][1] >= GO_AROUND_S)):
            break
        ac.step()
        step += 1
        s = ac.state()
    if td is None:
        td = (math.nan,) * 4
    stopped = cmd.phase == "stopped"
    return LandingFlown(
        start_sim_s=start, end_sim_s=s.time_s, fuel_start_kg=fuel0, fuel_end_kg=s.fuel_kg,
        phases=tuple(phases), go_around_reason=ctl.go_around_reason, touchdown_along_m=td[0],
        touchdown_sink_mps=td[1], touchdown_xtrack_m=td[2], touchdown_tas_mps=td[3],
        max_rollout_xtrack_m=max_x, stop_along_m=cmd.along_m, stop_xtrack_m=cmd.xtrack_m,
        stopped=stopped, stopped_on_runway=stopped and runway.on_runway(cmd.along_m,
                                                                        cmd.xtrack_m),
        structure_contact=touched, crossings=tuple(crossings))


@dataclass(frozen=True)
class ArrivalFlown:
    """One attempt at the arrival: what was planned (the on-board system's `Arrival`, from
    the decision point), the approach flown to the FAF (simulation s, kg) and the landing."""

    arrival: Any  # bench.arrival.Arrival (the sim layer holds it, never builds one)
    start_sim_s: float
    fuel_start_kg: float
    mass_start_kg: float
    faf_sim_s: float
    landing: LandingFlown

    @property
    def landing_mass_kg(self) -> float:
        """The mass at the end of the landing (kg)."""
        return self.mass_start_kg - (self.fuel_start_kg - self.landing.fuel_end_kg)
