"""One flight: the loop steps the world (JSBSim) and, at each guidance tick, accounts for the
truth (floor, exposure), hands guidance's arrivals, the sensors, the due events and the queued
replans to the on-board system, and switches guidance when a replan takes over. After an
engine stop, when the on-board system has decided its glide, the flight feathers the propeller
(the on-board system never touches the aircraft) and flies the glide to its end."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from enum import StrEnum
from typing import Any

import numpy as np

from aircraft.flight import engage_autopilot_from_manual
from aircraft.units import M_PER_FT, MPS_PER_KT
from bench.clock import MissionClock
from bench.mcaplog import LogLevel
from bench.onboard.system import OnboardSystem
from bench.recorder import Recorder
from bench.scenario.events import ThreatEvent, WindEvent
from bench.scenario.mission import threat_zone, wind_from_to_en_mps
from bench.sim.landing import ArrivalFlown, LandingFlown, fly_landing
from bench.sim.loop import FlightLoop, LoopOutcome
from bench.sim.takeoff import TakeoffFlown, fly_takeoff
from bench.sim.timeline import Timeline
from bench.sim.world import World
from guidance.deadstick import DeadstickPattern, PatternPhase
from guidance.glide import GlideCommand, GlideController, GlidePhase
from guidance.guide import Guidance, GuidanceInput, Setpoints
from guidance.takeoff import Runway, TakeoffSettings
from planner.performance import PerformanceModel


class FlightEnd(StrEnum):
    """How a flight ended."""

    FINISHED = "finished"  # the last plan's last waypoint was reached
    TIMEOUT = "timeout"  # the time limit came first
    ENDED = "ended"  # the world stopped it (below the floor)
    GLIDED = "glided"  # after an engine stop, the glide ended over its field


#: the height above the runway the base turn is sized at (m): about where it is flown
BASE_HEIGHT_M = 150.0

#: the dead-stick pattern is given up this low above the runway before it reaches the final
PATTERN_FLOOR_M = 15.0

#: the autopilot's altitude hold asks 0.1 m/s of vertical speed per metre of altitude error
#: (aircraft/male/Systems/autopilot.xml, "ap/vs-from-altitude-mps")
ALTITUDE_HOLD_GAIN_PER_S = 0.1


class GlideGuidance:
    """The glide controller as the flight loop's guidance: its vertical-speed set-point is
    expressed through the altitude hold the loop writes (altitude set-point = altitude +
    vs / 0.1 /s, the hold's own law, plus the half tick the altitude moves before the next
    update), its rate limits written outside the command so that the hold never clips it.
    One code path for the loop (samples, observer, monitor), no second set of autopilot
    modes; `leg` is the powered plan's last leg (the glide's samples are no plan's). Measured
    against the glide helper's direct vertical speed on its two cases
    (tests/bench/bench_glide_adapter.py): +6.9 and +4.6 m over the field against +6.9 and
    +4.4 m."""

    def __init__(self, controller: GlideController, *, leg: int, tick_s: float,
                 pattern: DeadstickPattern | None = None):
        self.controller, self.pattern = controller, pattern
        self.leg, self.tick_s = leg, tick_s
        self.arrivals: list[tuple[int, float]] = []  # a glide reaches no plan's waypoint
        self.last: GlideCommand | None = None

    def update(self, x: GuidanceInput) -> Setpoints:
        c = self.controller.update(x)
        if self.pattern is not None:  # after the orbit: the pattern's bank, the glide's speed
            c = self.pattern.update(x, c)
        self.last = c
        lead_m = 0.5 * self.tick_s * c.vs_mps  # the altitude lost before the next update
        alt_sp = x.alt_m + lead_m + c.vs_mps / ALTITUDE_HOLD_GAIN_PER_S
        return Setpoints(bank_rad=c.bank_rad, altitude_m=alt_sp,
                         climb_rate_max_mps=c.climb_rate_max_mps,
                         descent_rate_max_mps=c.descent_rate_max_mps, tas_mps=c.tas_mps,
                         leg=self.leg, course_rad=math.atan2(x.v_east_mps, x.v_north_mps),
                         xtrack_m=c.xtrack_m, along_m=0.0, remaining_m=c.distance_to_field_m,
                         straight_ahead_m=0.0,
                         in_turn=c.phase in (GlidePhase.TURN, GlidePhase.ORBIT), level=False,
                         finished=c.finished)


@dataclass(frozen=True)
class GlideFlown:
    """The glide flown (simulation s, m MSL, m): when it took over and ended, where it was
    when the track passed abeam the field (None: never), how it ended (at the approach height
    over the field, or the world's floor), and its distance to the field and phase then."""

    start_sim_s: float
    end_sim_s: float
    start_alt_m: float
    arrival_sim_s: float | None
    arrival_alt_m: float | None
    end_alt_m: float
    end_distance_m: float
    end_phase: str
    finished: bool  # over the field at the approach height (the controller's DONE)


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


#: at most this many approaches (the first, and one after a go-around) before the run ends
MAX_APPROACHES = 2
#: an arrival may last this many times its planned duration, plus the margin (s)
ARRIVAL_TIME_FACTOR = 1.5
ARRIVAL_TIME_MARGIN_S = 600.0
#: the world's floor in the approach: this far below the runway (m), i.e. in the ground
FLOOR_BELOW_RUNWAY_M = 5.0


class ArrivalImpossible(ValueError):
    """No arrival can be planned (a wind or a runway outside what the landing is calibrated
    for, or an approach geometry the wind makes unflyable): the run says why and ends."""

#: plans an arrival: (LW id; keywords lat_deg, lon_deg, alt_m, course_rad, mass_kg (the
#: on-board estimate), wind_en_mps (the known wind)) -> bench.arrival.Arrival; raises
#: ArrivalImpossible when none can be planned
PlanArrival = Callable[..., Any]


class Flight:
    """Runs the loop over the world and the on-board system; the loop owns the clock. With
    `plan_arrival`, the flight goes on after the last plan's landing waypoint: the approach
    (guidance and the autopilot) and the landing (direct control) to a stop."""

    def __init__(self, *, world: World, onboard: OnboardSystem, timeline: Timeline,
                 recorder: Recorder, loop: FlightLoop, clock: MissionClock,
                 envelope: PerformanceModel, plan_arrival: PlanArrival | None = None,
                 wind_en_mps: tuple[float, float] = (0.0, 0.0), state_hz: float = 10.0):
        self.world, self.onboard, self.timeline = world, onboard, timeline
        self.recorder, self.loop, self.clock = recorder, loop, clock
        self.envelope = envelope
        self.plan_arrival = plan_arrival
        self.wind_en_mps = wind_en_mps  # the wind known on board (the forecast)
        self.state_hz = state_hz
        self.arrivals: list[ArrivalFlown] = []
        self.glide: GlideFlown | None = None  # the engine-out glide, when one was flown
        self.waypoints = onboard.active.fp.waypoints  # of the flight plan guidance flies now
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
            if outcome is LoopOutcome.STOPPED and self.onboard.glide_due:
                return self._glide(until)
            if outcome is not LoopOutcome.STOPPED:
                if outcome is LoopOutcome.FINISHED:
                    if self.plan_arrival is not None:
                        return self._arrive(until)
                    self.onboard.landed(self.loop.time_s)
                return FlightEnd(outcome.value)
            new = self.onboard.take_over(self.loop.time_s, self.loop.read())
            if new is None:  # the replan cannot be flown: the plan in force goes on from here
                continue
            guidance = new
            self.waypoints = self.onboard.active.fp.waypoints
            self.loop.plan_index = self.onboard.active.index
            self._seen_arrivals = len(self.loop.arrivals)

    def _arrive(self, until_sim_s: float) -> FlightEnd:
        """From the last plan's landing waypoint: plan the arrival (a diversion when the
        crosswind there is over the limit), fly the approach to the FAF and land; after a
        go-around, plan again from where it ended, up to `MAX_APPROACHES` approaches. Events,
        awareness and replans are not served once the mission's LW is reached."""
        act = self.onboard.active
        lw_id = act.plan.node_ids[-1]
        for _ in range(MAX_APPROACHES):
            s = self.loop.read()
            t = self.clock.mission_s(s.time_s)
            try:
                arrival = self.plan_arrival(
                    lw_id, lat_deg=s.lat_deg, lon_deg=s.lon_deg, alt_m=s.alt_m,
                    course_rad=math.atan2(s.v_east_mps, s.v_north_mps),
                    mass_kg=self.onboard.mass_estimate_kg(), wind_en_mps=self.wind_en_mps)
            except ArrivalImpossible as exc:
                self.recorder.note(t, "landing_failed", f"no arrival at {lw_id}: {exc}",
                                   LogLevel.ERROR)
                self.world.ended = f"no arrival at {lw_id}: {exc}"
                return FlightEnd.ENDED
            # the arrival's own time limit: it is planned now (a high LW's orbit, a diversion)
            until_sim_s = max(until_sim_s, s.time_s + ARRIVAL_TIME_FACTOR * arrival.time_s
                              + ARRIVAL_TIME_MARGIN_S)
            if arrival.diverted_from is not None:
                self.recorder.note(t, "diversion", f"crosswind on {arrival.diverted_from}'s "
                                   f"runway over the limit: diverting to {arrival.lw_id}",
                                   LogLevel.WARNING, to=arrival.lw_id)
                self.onboard.landing_step(t, "divert")
            lw_id = arrival.lw_id
            self.recorder.note(t, "approach", f"approach to {arrival.runway_id} "
                               f"({arrival.approach.kind}, {arrival.approach.orbit_sides} orbit "
                               f"sides): {arrival.time_s:.0f} s and {arrival.fuel_kg:.2f} kg "
                               f"planned to the stop", LogLevel.INFO)
            self.onboard.landing_step(t, "approach")
            self.world.ac.set("position/terrain-elevation-asl-ft",
                              arrival.runway.elevation_m / M_PER_FT)
            fuel0 = self.world.state().fuel_kg
            self.waypoints = arrival.approach.plan.waypoints
            seen = len(self.loop.arrivals)
            # below the runway is below the ground: the world's floor for the approach
            self.world.settings = replace(self.world.settings,
                                          floor_m=arrival.runway.elevation_m - FLOOR_BELOW_RUNWAY_M)
            outcome = self.loop.fly(Guidance(arrival.approach.plan, envelope=self.envelope),
                                    until_time_s=until_sim_s, monitor=self._approach_tick)
            del self.loop.arrivals[seen:]  # the approach's waypoints are no plan's
            if self.world.ended:
                return FlightEnd.ENDED
            if outcome is not LoopOutcome.FINISHED:
                self.recorder.note(self.clock.mission_s(self.loop.time_s), "landing_failed",
                                   f"the approach to {arrival.runway_id} timed out",
                                   LogLevel.ERROR)
                return FlightEnd(outcome.value)
            faf_s = self.loop.time_s
            flown = self._land(arrival)
            self.arrivals.append(ArrivalFlown(arrival, s.time_s, fuel0, s.mass_kg, faf_s,
                                              flown))
            if flown.stopped:
                self.onboard.landed(flown.end_sim_s)
                return FlightEnd.FINISHED
            if flown.go_around_reason is None:  # out of time on the runway
                return FlightEnd.TIMEOUT
        self.recorder.note(self.clock.mission_s(self.loop.time_s), "landing_failed",
                           f"no landing after {MAX_APPROACHES} approaches", LogLevel.ERROR)
        return FlightEnd.ENDED

    def _glide(self, until_sim_s: float) -> FlightEnd:
        """The engine-out glide the on-board system decided: the propeller feathered, the
        throttle closed and the airspeed hold off (the glide holds speed by pitch), the glide
        controller flown by the loop until it is over the field at the approach height or the
        world's floor is reached. Only the world (floor, exposure) and the awareness are run
        meanwhile: no event, arrival or replan is served once the aircraft glides. With the
        landing flown (`plan_arrival`) and the field reached, the dead-stick pattern and landing
        follow (`_deadstick`); else the flight ends over the field."""
        ac = self.world.ac
        decision = self.onboard.glide
        ac.set("fcs/feather-cmd-norm", 1.0)
        ac.set("fcs/throttle-cmd-norm[0]", 0.0)
        ac.set("ap/airspeed-hold", 0)
        ac.set("ap/altitude-hold", 1)
        s0 = self.loop.read()
        t0 = self.clock.mission_s(s0.time_s)
        leg = self.loop.samples[-1].leg if self.loop.samples else 0
        ctl = GlideController(decision.option.plan, self.world.frame)
        guidance = GlideGuidance(ctl, leg=leg,
                                 tick_s=self.loop.steps_per_tick * ac.dt_s)
        self.recorder.note(t0, "glide", f"propeller feathered: gliding to "
                           f"{decision.option.field_id}", LogLevel.INFO)
        outcome = self.loop.fly(guidance, until_time_s=until_sim_s, monitor=self._glide_tick)
        s = self.loop.read()
        c = guidance.last
        arrival = ctl.arrival
        self.glide = GlideFlown(
            start_sim_s=s0.time_s, end_sim_s=s.time_s, start_alt_m=s0.alt_m,
            arrival_sim_s=None if arrival is None else arrival[0],
            arrival_alt_m=None if arrival is None else arrival[1], end_alt_m=s.alt_m,
            end_distance_m=c.distance_to_field_m if c is not None else math.nan,
            end_phase=(c.phase.value if c is not None else GlidePhase.TURN.value),
            finished=outcome is LoopOutcome.FINISHED)
        t = self.clock.mission_s(s.time_s)
        fld = decision.field
        if self.glide.finished:
            self.recorder.note(t, "glide_done", f"glided to {fld.id}: over its field at "
                               f"{s.alt_m - fld.elevation_m:.0f} m above it", LogLevel.INFO)
            if self.plan_arrival is not None:  # over the field, even if below the planned
                # approach height: the pattern's base decision uses the height there is
                return self._deadstick(fld.id, ctl, guidance.leg, until_sim_s)
            return FlightEnd.GLIDED
        if self.world.ended:
            return FlightEnd.ENDED
        return FlightEnd(outcome.value)

    def _deadstick(self, field_id: str, ctl: GlideController, leg: int,
                   until_sim_s: float) -> FlightEnd:
        """From the glide's end over the field: the engine-out pattern (downwind, base) to the
        runway's centreline, then the landing, engine out, on a 5 deg path."""
        ac = self.world.ac
        s = self.loop.read()
        t = self.clock.mission_s(s.time_s)
        try:
            arrival = self.plan_arrival(field_id, lat_deg=s.lat_deg, lon_deg=s.lon_deg,
                                        alt_m=s.alt_m,
                                        course_rad=math.atan2(s.v_east_mps, s.v_north_mps),
                                        mass_kg=self.onboard.mass_estimate_kg(),
                                        wind_en_mps=self.wind_en_mps)
        except ArrivalImpossible as exc:
            self.recorder.note(t, "landing_failed", f"no arrival at {field_id}: {exc}",
                               LogLevel.ERROR)
            return FlightEnd.GLIDED
        if arrival.lw_id != field_id:  # over the crosswind limit: no diversion without power
            return FlightEnd.GLIDED
        arrival = replace(arrival, landing=replace(arrival.landing, engine_out=True,
                                                   glide_path_rad=math.radians(5.0)))
        ac.set("position/terrain-elevation-asl-ft", arrival.runway.elevation_m / M_PER_FT)
        # below the runway is below the ground: the world's floor for the pattern
        self.world.settings = replace(self.world.settings,
                                      floor_m=arrival.runway.elevation_m - FLOOR_BELOW_RUNWAY_M)
        self.onboard.landing_step(t, "approach")
        # the turn's radius at the speed the glide law flies at the base's height (its orbit
        # schedule), not at today's: the TAS falls with the altitude
        plan = ctl.route
        base_tas = float(np.interp(arrival.runway.elevation_m + BASE_HEIGHT_M,
                                   plan.orbit_alt_m, plan.orbit_tas_mps))
        pattern = DeadstickPattern(arrival.runway, self.wind_en_mps, base_tas)
        guidance = GlideGuidance(ctl, leg=leg, tick_s=self.loop.steps_per_tick * ac.dt_s,
                                 pattern=pattern)
        fuel0 = self.world.state().fuel_kg
        elevation = arrival.runway.elevation_m

        def monitor(x: GuidanceInput, sp: Setpoints) -> bool:
            return self._glide_tick(x, sp) or x.alt_m - elevation < PATTERN_FLOOR_M

        outcome = self.loop.fly(guidance, until_time_s=until_sim_s, monitor=monitor)
        if outcome is not LoopOutcome.FINISHED or pattern.phase is not PatternPhase.FINAL:
            low = self.loop.read()
            self.recorder.note(self.clock.mission_s(low.time_s), "deadstick_failed",
                               f"the dead-stick pattern ended {low.alt_m - elevation:.0f} m "
                               f"above the runway in its {pattern.phase.value} leg",
                               LogLevel.ERROR)
            return FlightEnd.TIMEOUT if outcome is LoopOutcome.TIMEOUT else FlightEnd.ENDED
        faf = self.loop.read()
        along, xtrack = arrival.runway.along_xtrack_m(faf.lat_deg, faf.lon_deg)
        self.recorder.note(self.clock.mission_s(faf.time_s), "deadstick_final",
                           f"on final {-along:.0f} m before the threshold, "
                           f"{xtrack:+.0f} m off the centreline, "
                           f"{faf.alt_m - arrival.runway.elevation_m:.0f} m above the runway "
                           f"(path {pattern.path_height_m(along):.0f} m)", LogLevel.INFO)
        flown = self._land(arrival)
        self.arrivals.append(ArrivalFlown(arrival, s.time_s, fuel0, s.mass_kg, faf.time_s,
                                          flown))
        if flown.stopped:
            self.onboard.landed(flown.end_sim_s)
            return FlightEnd.FINISHED
        return FlightEnd.ENDED

    def _glide_tick(self, s: GuidanceInput, _sp: Setpoints) -> bool:
        """One guidance tick of the glide: the world's floor and exposure, the navigated
        exposure and the awareness; True when the world ends the flight."""
        truth = self._advance_world(s)
        if truth is None:
            return True
        t, dt, e, n = truth
        self.onboard.navigate(dt, e, n, s.alt_m)
        if t - self._last_aware_s >= self.onboard.settings.aware_period_s - 1e-9:
            self._last_aware_s = t
            self.world.sample_exposure(t)
            self.onboard.sense(t, self.world.state())
        return False

    def _approach_tick(self, s: GuidanceInput, sp: Setpoints) -> bool:
        """A guidance tick of the approach: the world's truth (floor, exposure, gusts) goes on;
        nothing on board is served (the mission is over). True: the flight ended."""
        truth = self._advance_world(s)
        if truth is None:
            return True
        t = truth[0]
        if t - self._last_aware_s >= self.onboard.settings.aware_period_s - 1e-9:
            self._last_aware_s = t
            self.world.sample_exposure(t)
        return False

    def _land(self, arrival) -> LandingFlown:
        """The landing from the FAF (the loop's autopilot handed over), logged like the
        take-off: the state at `state_hz`, each phase as a GO2LW sub-phase; a go-around is
        flown for `GO_AROUND_S`, then the autopilot takes it over again."""
        ac = self.world.ac
        logged = ac.logged_state
        clock, recorder = self.clock, self.recorder

        def observe(s: GuidanceInput, _cmd) -> None:
            recorder.aircraft_state(clock.mission_s(s.time_s), s, logged())

        def step(name: str, sim_s: float) -> None:
            t = clock.mission_s(sim_s)
            recorder.note(t, "landing_phase", f"landing: {name}", LogLevel.INFO, phase=name)
            self.onboard.landing_step(t, name)

        flown = fly_landing(ac, arrival.runway, arrival.landing, wind_en_mps=self.wind_en_mps,
                            observer=observe,
                            observe_every_steps=max(1, round(1.0 / (self.state_hz * ac.dt_s))),
                            on_phase=step)
        t = clock.mission_s(flown.end_sim_s)
        if flown.stopped:
            recorder.note(t, "landed", f"stopped on {arrival.runway_id}: touchdown "
                          f"{flown.touchdown_along_m:.0f} m past the threshold at "
                          f"{flown.touchdown_sink_mps:.2f} m/s sink, "
                          f"{flown.touchdown_xtrack_m:+.1f} m off the centreline", LogLevel.INFO)
        elif flown.go_around_reason is not None:
            recorder.note(t, "go_around", f"go-around: {flown.go_around_reason}",
                          LogLevel.WARNING)
            engage_autopilot_from_manual(ac)
        return flown

    def _advance_world(self, s: GuidanceInput) -> tuple[float, float, float, float] | None:
        """The truth at a guidance tick: the world accounts for the time flown since the last
        tick (floor, exposure, gusts); (mission s, dt s, east m, north m), or None when the
        world ended the flight (logged)."""
        sim_s = s.time_s
        t = self.clock.mission_s(sim_s)
        last = self._last_tick_s
        dt = 0.0 if last != last else sim_s - last  # NaN: the first tick
        self._last_tick_s = sim_s
        world = self.world
        e, n = world.frame.to_en_m(s.lat_deg, s.lon_deg, 0.0)
        if not world.advance(t, dt, e, n, s.alt_m):
            self.recorder.note(t, "flight_ended", f"flight ended: {self.world.ended}",
                               LogLevel.ERROR)
            return None
        return t, dt, e, n

    def _tick(self, s: GuidanceInput, sp: Setpoints) -> bool:
        """One guidance tick; True stops the loop (flight over, or a replan takes over)."""
        truth = self._advance_world(s)
        if truth is None:
            return True
        t, dt, e, n = truth
        onboard = self.onboard
        onboard.navigate(dt, e, n, s.alt_m)
        flown = self.loop.arrivals
        if len(flown) != self._seen_arrivals:  # none new: nothing to tell
            new = flown[self._seen_arrivals:]
            self._seen_arrivals = len(flown)
            onboard.arrivals(t, s.time_s, new)
        if t - self._last_aware_s >= onboard.settings.aware_period_s - 1e-9:
            self._last_aware_s = t
            self.world.sample_exposure(t)
            onboard.sense(t, self.world.state())
        for event in self.timeline.due(t, onboard.reached, e, n):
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
                self.wind_en_mps = wind_from_to_en_mps(event.wind_from_deg, event.wind_mps)
            elif isinstance(event, ThreatEvent):
                self.world.add_zone(threat_zone(event, self.world.frame))
            self.onboard.operator_event(t, event, e, n)
        self.onboard.serve(t, s, sp)
        return self.onboard.take_over_due(s.time_s)
