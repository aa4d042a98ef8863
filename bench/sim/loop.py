"""The simulation loop: JSBSim steps at its own rate with the inner loops in XML, guidance
updates at a few Hz, and a sample is recorded at the record rate. The loop owns the clock."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum

from aircraft.sim import Aircraft
from aircraft.units import KG_PER_LB, M_PER_FT
from guidance.guide import Guidance, GuidanceInput, Setpoints
from guidance.tracking import TrackSample

_new_tuple = tuple.__new__


@dataclass(frozen=True)
class SingleFlight:
    """What `fly_plan` (one plan, no replanning) left behind: samples, waypoint arrivals, and
    how it ended."""

    samples: tuple[TrackSample, ...]
    arrivals: tuple[tuple[int, float], ...]
    finished: bool
    start_time_s: float
    end_time_s: float
    wall_s: float

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return (self.end_time_s - self.start_time_s) / max(self.wall_s, 1e-9)


class _Io:
    """Cached property nodes: the only JSBSim traffic of the loop. The reads are bound
    `get_double_value` methods (a read is one C call)."""

    def __init__(self, ac: Aircraft):
        n = ac.node
        self.t = n("simulation/sim-time-sec")
        self.lat = n("position/lat-geod-deg")
        self.lon = n("position/long-gc-deg")
        self.alt = n("position/h-sl-ft")
        self.vn = n("velocities/v-north-fps")
        self.ve = n("velocities/v-east-fps")
        self.vt = n("velocities/vtrue-fps")
        self.weight = n("inertia/weight-lbs")
        self.fuel = n("propulsion/total-fuel-lbs")
        self.roll_sp = n("ap/roll-setpoint-rad")
        self.alt_sp = n("ap/altitude-setpoint-m")
        self.climb = n("ap/climb-rate-max-mps")
        self.descent = n("ap/descent-rate-max-mps")
        self.tas_sp = n("ap/tas-setpoint-mps")
        self._reads = tuple(node.get_double_value for node in (
            self.t, self.lat, self.lon, self.alt, self.vn, self.ve, self.vt, self.weight))
        self._writes = tuple(node.set_double_value for node in (
            self.roll_sp, self.alt_sp, self.climb, self.descent, self.tas_sp))

    def read(self) -> GuidanceInput:
        t, lat, lon, alt, vn, ve, vt, weight = self._reads
        # the named tuple made as its own __new__ makes it, without that Python frame
        return _new_tuple(GuidanceInput, (t(), lat(), lon(), alt() * M_PER_FT, vn() * M_PER_FT,
                                          ve() * M_PER_FT, vt() * M_PER_FT, weight() * KG_PER_LB))

    def write(self, sp: Setpoints) -> None:
        roll, alt, climb, descent, tas = self._writes
        roll(sp.bank_rad)
        alt(sp.altitude_m)
        climb(sp.climb_rate_max_mps)
        descent(sp.descent_rate_max_mps)
        tas(sp.tas_mps)


class LoopOutcome(StrEnum):
    """Why `FlightLoop.fly` returned."""

    FINISHED = "finished"  # the plan's last waypoint was passed
    STOPPED = "stopped"  # the monitor asked to stop (an event to handle)
    TIMEOUT = "timeout"  # the clock reached the time limit


Observer = Callable[[GuidanceInput, Setpoints], None]
Monitor = Callable[[GuidanceInput, Setpoints], bool]
Progress = Callable[[float], None]  # given the simulated time flown since the loop began (s)


class FlightLoop:
    """One flight's clock and record, across any number of flight plans: `fly` flies a guidance
    until its plan is finished, `monitor` asks to stop (an event to handle), or time runs out.
    Samples and arrivals accumulate over the whole flight; arrivals are (plan index, waypoint
    index in that plan, time). `progress`, when given, is called at the first guidance tick
    at or after each `progress_period_s` of simulated time (a progress bar's low rate; one
    comparison per guidance tick when None)."""

    def __init__(self, ac: Aircraft, *, guidance_hz: float = 4.0, record_hz: float = 1.0,
                 observer: Observer | None = None, observe_hz: float = 10.0,
                 progress: Progress | None = None, progress_period_s: float = 60.0):
        self.ac = ac
        self.io = _Io(ac)
        self.observer = observer
        self.steps_per_tick = max(1, round(1.0 / (guidance_hz * ac.dt_s)))
        self.steps_per_obs = (max(1, round(1.0 / (observe_hz * ac.dt_s))) if observer
                              else self.steps_per_tick)
        self.chunk = math.gcd(self.steps_per_tick, self.steps_per_obs)
        self.ticks_per_record = max(1, round(guidance_hz / record_hz))
        self.samples: list[TrackSample] = []
        self.arrivals: list[tuple[int, int, float]] = []
        self.start_time_s = self.io.t.get_double_value()
        self.wall_s = 0.0
        self.plan_index = 0  # index of the plan being flown, as the caller numbers them
        self._steps = 0
        self._tick = 0
        self.progress = progress
        self.progress_period_s = progress_period_s
        # with no hook, never due: the tick's one comparison is all it costs
        self._next_progress_s = (self.start_time_s + progress_period_s if progress
                                 else math.inf)
        ac.set("ap/heading-hold", 0)  # guidance commands bank

    @property
    def time_s(self) -> float:
        """Simulation time (s, JSBSim clock)."""
        return self.io.t.get_double_value()

    def read(self) -> GuidanceInput:
        """The aircraft state as guidance sees it."""
        return self.io.read()

    def fly(self, guidance: Guidance, *, until_time_s: float,
            monitor: Monitor | None = None) -> LoopOutcome:
        """Fly `guidance` until its plan is finished ("finished"), `monitor` returns True at a
        guidance tick ("stopped") or the clock reaches `until_time_s` ("timeout").

        The observer and a guidance tick that fall on one step are given one read of the
        state (the observer only reads: it must not write to the aircraft)."""
        seen = len(guidance.arrivals)
        wall0 = time.perf_counter()
        io, ac = self.io, self.ac
        read, write, update = io.read, io.write, guidance.update
        sp = update(read())
        write(sp)
        observer = self.observer
        if observer and self._steps == 0:
            observer(read(), sp)
        outcome = LoopOutcome.TIMEOUT
        # the loop's constants and bound methods as locals (no attribute lookup per chunk)
        step, now, fuel = ac.step, io.t.get_double_value, io.fuel.get_double_value
        chunk, per_obs, per_tick = self.chunk, self.steps_per_obs, self.steps_per_tick
        per_record, samples, arrivals = self.ticks_per_record, self.samples, self.arrivals
        flown = guidance.arrivals
        steps = self._steps
        try:
            while now() < until_time_s:
                if sp.finished:
                    outcome = LoopOutcome.FINISHED
                    break
                step(chunk)
                steps += chunk
                self._steps = steps
                s = None
                if observer and steps % per_obs == 0:
                    s = read()
                    observer(s, sp)
                if steps % per_tick:
                    continue
                if s is None:
                    s = read()
                sp = update(s)
                write(sp)
                if self._tick % per_record == 0:
                    samples.append(TrackSample(
                        time_s=s.time_s, leg=sp.leg, xtrack_m=sp.xtrack_m, in_turn=sp.in_turn,
                        level=sp.level, alt_m=s.alt_m, alt_cmd_m=sp.altitude_m,
                        tas_mps=s.tas_mps, tas_cmd_mps=sp.tas_mps,
                        fuel_kg=fuel() * KG_PER_LB, lat_deg=s.lat_deg,
                        lon_deg=s.lon_deg, track_rad=math.atan2(s.v_east_mps, s.v_north_mps)))
                self._tick += 1
                if len(flown) > seen:
                    for wp, t in flown[seen:]:
                        arrivals.append((self.plan_index, wp, t))
                    seen = len(flown)
                if s.time_s >= self._next_progress_s:
                    self._next_progress_s += self.progress_period_s
                    self.progress(s.time_s - self.start_time_s)
                if monitor is not None and monitor(s, sp):
                    outcome = LoopOutcome.STOPPED
                    break
            else:
                outcome = LoopOutcome.FINISHED if sp.finished else LoopOutcome.TIMEOUT
        finally:
            for wp, t in guidance.arrivals[seen:]:
                self.arrivals.append((self.plan_index, wp, t))
            self.wall_s += time.perf_counter() - wall0
        return outcome

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second, over the whole flight so far."""
        return (self.time_s - self.start_time_s) / max(self.wall_s, 1e-9)


def fly_plan(ac: Aircraft, guidance: Guidance, *, guidance_hz: float = 4.0,
             record_hz: float = 1.0, max_time_s: float = 36 * 3600.0,
             observer: Observer | None = None, observe_hz: float = 10.0) -> SingleFlight:
    """Fly `guidance`'s plan from the aircraft's current (airborne, autopilot-engaged) state
    until the last waypoint is passed or `max_time_s` of simulated time have gone.
    `observer` (e.g. the run log) sees the state and the latest set-points at `observe_hz`."""
    loop = FlightLoop(ac, guidance_hz=guidance_hz, record_hz=record_hz, observer=observer,
                      observe_hz=observe_hz)
    outcome = loop.fly(guidance, until_time_s=loop.start_time_s + max_time_s)
    return SingleFlight(samples=tuple(loop.samples),
                        arrivals=tuple((wp, t) for _, wp, t in loop.arrivals),
                        finished=outcome is LoopOutcome.FINISHED, start_time_s=loop.start_time_s,
                        end_time_s=loop.time_s, wall_s=loop.wall_s)
