"""One flight: the loop steps the world (JSBSim) and, at each guidance tick, accounts for the
truth (floor, exposure), hands guidance's arrivals, the sensors, the due events and the queued
replans to the on-board system, and switches guidance when a replan takes over."""

from __future__ import annotations

import math
from enum import StrEnum

from aircraft.units import MPS_PER_KT
from bench.clock import MissionClock
from bench.mcaplog import LogLevel
from bench.onboard.system import OnboardSystem
from bench.recorder import Recorder
from bench.scenario.events import ThreatEvent, WindEvent
from bench.scenario.mission import threat_zone
from bench.sim.loop import FlightLoop, LoopOutcome
from bench.sim.takeoff import TakeoffFlown, fly_takeoff
from bench.sim.timeline import Timeline
from bench.sim.world import World
from guidance.guide import Guidance, GuidanceInput, Setpoints
from guidance.takeoff import Runway, TakeoffSettings
from planner.performance import PerformanceModel


class FlightEnd(StrEnum):
    """How a flight ended."""

    FINISHED = "finished"  # the last plan's last waypoint was reached
    TIMEOUT = "timeout"  # the time limit came first
    ENDED = "ended"  # the world stopped it (below the floor)


def take_off(world: World, onboard: OnboardSystem, recorder: Recorder, clock: MissionClock, *,
             runway: Runway, vr_mps: float, vy_mps: float, climb_out_agl_m: float,
             state_hz: float) -> TakeoffFlown:
    """The take-off phase, before any guidance flies: brake release to the climb-out height
    under the take-off controller, each of its steps told to the on-board system (the
    supervisor's TO sub-phases) and the state logged at `state_hz`; then the autopilot holds
    the climb-out until the flight loop's guidance takes over. The world's floor, exposure and
    the awareness are not run on the runway (the take-off is direct control; awareness
    begins with the plan's first leg)."""
    ac = world.ac
    logged = ac.logged_state

    def observe(s: GuidanceInput, _cmd) -> None:
        recorder.aircraft_state(clock.mission_s(s.time_s), s, logged())

    def step(name: str, sim_s: float) -> None:
        t = clock.mission_s(sim_s)
        recorder.note(t, "takeoff_phase", f"take-off: {name}", LogLevel.INFO, phase=name)
        onboard.takeoff_step(t, name)

    flown = fly_takeoff(ac, runway, TakeoffSettings(vr_mps=vr_mps, vy_mps=vy_mps),
                        climb_out_agl_m=climb_out_agl_m, observer=observe,
                        observe_every_steps=max(1, round(1.0 / (state_hz * ac.dt_s))),
                        on_phase=step)
    recorder.note(clock.mission_s(flown.end_sim_s), "takeoff_done",
                  f"climb-out at {flown.end_alt_m - runway.elevation_m:.0f} m above the runway: "
                  f"ground roll {flown.ground_roll_m:.0f} m, lift-off at "
                  f"{flown.liftoff_tas_mps / MPS_PER_KT:.1f} kt TAS, {flown.time_s:.1f} s and "
                  f"{flown.fuel_kg:.3f} kg from the run-up", LogLevel.INFO)
    return flown


class Flight:
    """Runs the loop over the world and the on-board system; the loop owns the clock."""

    def __init__(self, *, world: World, onboard: OnboardSystem, timeline: Timeline,
                 recorder: Recorder, loop: FlightLoop, clock: MissionClock,
                 envelope: PerformanceModel):
        self.world, self.onboard, self.timeline = world, onboard, timeline
        self.recorder, self.loop, self.clock = recorder, loop, clock
        self.envelope = envelope
        self._seen_arrivals = 0
        self._last_aware_s = -math.inf
        self._last_tick_s = math.nan

    def fly(self, *, max_time_s: float) -> FlightEnd:
        """Fly until the plan in force is finished or `max_time_s` of mission time."""
        guidance = Guidance(self.onboard.active.fp, envelope=self.envelope)
        self.onboard.start(self.loop.time_s)
        until = self.clock.sim_s(max_time_s)
        while True:
            outcome = self.loop.fly(guidance, until_time_s=until, monitor=self._tick)
            if self.world.ended:
                return FlightEnd.ENDED
            if outcome is not LoopOutcome.STOPPED:
                if outcome is LoopOutcome.FINISHED:
                    self.onboard.landed(self.loop.time_s)
                return FlightEnd(outcome.value)
            guidance = self.onboard.take_over(self.loop.time_s, self.loop.read())
            self.loop.plan_index = self.onboard.active.index
            self._seen_arrivals = len(self.loop.arrivals)

    def _tick(self, s: GuidanceInput, sp: Setpoints) -> bool:
        """One guidance tick; True stops the loop (flight over, or a replan takes over)."""
        t = self.clock.mission_s(s.time_s)
        dt = 0.0 if math.isnan(self._last_tick_s) else s.time_s - self._last_tick_s
        self._last_tick_s = s.time_s
        e, n, _ = self.world.frame.to_enu(s.lat_deg, s.lon_deg, 0.0)
        if not self.world.advance(t, dt, e, n, s.alt_m):
            self.recorder.note(t, "flight_ended", f"flight ended: {self.world.ended}",
                               LogLevel.ERROR)
            return True
        self.onboard.navigate(dt, e, n, s.alt_m)
        new = self.loop.arrivals[self._seen_arrivals:]
        self._seen_arrivals = len(self.loop.arrivals)
        self.onboard.arrivals(t, s.time_s, new)
        if t - self._last_aware_s >= self.onboard.settings.aware_period_s - 1e-9:
            self._last_aware_s = t
            self.world.sample_exposure(t)
            self.onboard.sense(t, self.world.state())
        for event in self.timeline.due(t, self.onboard.reached, e, n):
            self.recorder.note(t, event.type, f"event {event.id} ({event.type}, "
                               f"{event.trigger.describe()})", LogLevel.INFO,
                               event=event.as_dict())
            if event.is_failure:
                self.world.inject_failure(t, event)
                continue
            if isinstance(event, WindEvent):
                self.world.set_wind(event.wind_from_deg, event.wind_mps)
                if not event.forecast:
                    continue  # the truth changes; nobody on board is told
            elif isinstance(event, ThreatEvent):
                self.world.add_zone(threat_zone(event, self.world.frame))
            self.onboard.operator_event(t, event, e, n)
        self.onboard.serve(t, s, sp)
        return self.onboard.take_over_due(s.time_s)
