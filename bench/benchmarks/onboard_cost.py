"""What the on-board system costs per call and per simulated second, on a synthetic telemetry
stream without JSBSim, against raw JSBSim stepping measured in the same run.

    python -m bench.benchmarks.onboard_cost [--scenario scenarios/smoke.toml] [--seconds 1800]

The stream is the scenario's first leg flown straight and level at the plan's speed, the fuel
burnt at the table's flow from two tanks (so every part of awareness runs: sensors, filter, tank
probes, power, alarms). `sense` is one awareness step as the flight calls it (1 Hz); a tick is
the on-board part of a guidance tick (5 Hz): navigation, arrivals, the timeline, the replan
queue and the take-over check. Per simulated second that is sense / aware_period_s plus
tick x guidance_hz, compared with 120 raw `fdm.run()` steps (`bench.benchmarks.stepping`'s
bare loop), all timed by this process's CPU time (`--clock wall` for elapsed time).
The log is a null writer: what logging costs is measured elsewhere. A benchmark, not a test:
it reports figures and asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import time
from pathlib import Path
from typing import Any

from aircraft.flight import start_trimmed
from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft, AircraftState
from bench.clock import MissionClock
from bench.onboard.active_plan import ActivePlan
from bench.onboard.awareness import Awareness
from bench.onboard.flight_plans import flight_plan_of
from bench.onboard.settings import ReplanSettings
from bench.onboard.supervisor import Supervisor
from bench.onboard.system import OnboardSystem
from bench.recorder import Recorder
from bench.run import RunSettings
from bench.scenario import load_scenario
from bench.scenario.mission import build_mission, initial_state, origin_frame, planning_performance
from bench.sim.timeline import Timeline
from guidance.guide import GuidanceInput, Setpoints
from planner.evaluate import evaluate
from planner.search import search

STEP_HZ = 120.0  # JSBSim's rate in the bench (dt 1/120 s)


class _NullLog:
    """A log that keeps nothing: the benchmark measures the on-board system, not the writer."""

    def write(self, topic: Any, t_s: float, message: Any) -> None:
        """Discard one message."""

    def write_encoded(self, topic: Any, t_s: float, data: bytes) -> None:
        """Discard one encoded message (the rate topics' path)."""

    def write_later(self, topic: Any, t_s: float, encode: Any, args: tuple) -> None:
        """Discard one message to encode later (the rate topics' path)."""


def _system(sc: Any, table: PerformanceTable) -> tuple[OnboardSystem, Timeline, Any, float]:
    """The on-board system of `sc` with its initial plan, as `bench.run` builds it, on a null
    log; its timeline, the plan's evaluation and the mission start (sim s)."""
    perf = planning_performance(sc, table)
    mission = build_mission(sc, perf)
    state = initial_state(sc)
    found = search(mission, state, perf, sc.algorithm, budget_nodes=sc.budget_nodes)
    if found.plan is None:
        raise RuntimeError(f"{sc.name}: no plan to fly")
    ev = evaluate(mission, perf, state, found.plan)
    frame, clock = origin_frame(sc), MissionClock(10.0)
    fp, leg_of = flight_plan_of(frame, mission, found.plan, ev,
                                mission_start_sim_s=clock.t0_sim_s)
    initial = ActivePlan(0, "initial", mission, state, found.plan, ev, fp, clock.t0_sim_s, perf,
                         leg_of)
    supervisor = Supervisor()
    supervisor.start(0.0)
    supervisor.plan_ready(0.0)
    recorder = Recorder(_NullLog(), algorithm=sc.algorithm, frame=frame,  # type: ignore[arg-type]
                        aircraft={})
    onboard = OnboardSystem(
        initial=initial, table=table, planning=perf, frame=frame, clock=clock,
        awareness=Awareness(table, seed=0, fuel_kg0=sc.fuel_kg), supervisor=supervisor,
        recorder=recorder, settings=ReplanSettings(
            algorithm=sc.algorithm, budget_nodes=sc.budget_nodes,
            close_budget_nodes=sc.close_budget_nodes, replan_latency_s=sc.replan_latency_s,
            close_latency_s=sc.close_latency_s))
    return onboard, Timeline(sc.events, frame), ev, clock.t0_sim_s


def _stream(sc: Any, table: PerformanceTable, ev: Any, onboard: OnboardSystem, t0_sim_s: float,
            seconds: float, guidance_hz: float) -> list[tuple]:
    """Guidance ticks of straight and level flight along the first leg: (mission s, sim s, dt,
    e, n, alt, GuidanceInput, Setpoints, AircraftState at the awareness ticks or None)."""
    mission = onboard.mission
    a, b = (mission.node(nid).pos_m for nid in onboard.active.plan.node_ids[:2])
    course = math.atan2(b[0] - a[0], b[1] - a[1])
    tas, alt = float(ev.leg_tas_mps[0]), float(a[2])
    ve, vn = tas * math.sin(course), tas * math.cos(course)
    empty_kg = initial_state(sc).mass_kg - sc.fuel_kg
    fuel = sc.fuel_kg
    dt = 1.0 / guidance_hz
    n_ticks = round(seconds * guidance_hz)
    period = onboard.settings.aware_period_s
    lat, lon, _ = onboard.frame.to_geodetic(a[0], a[1], alt)
    ticks, last_aware = [], -math.inf
    for k in range(n_ticks):
        t = k * dt
        mass = empty_kg + fuel
        flow = float(table.fuel_flow_kg_s(tas, alt, mass)[()])
        e, n = a[0] + ve * t, a[1] + vn * t
        s = GuidanceInput(time_s=t0_sim_s + t, lat_deg=lat, lon_deg=lon, alt_m=alt,
                          v_north_mps=vn, v_east_mps=ve, tas_mps=tas, mass_kg=mass)
        sp = Setpoints(bank_rad=0.0, altitude_m=alt, climb_rate_max_mps=2.5,
                       descent_rate_max_mps=2.5, tas_mps=tas, leg=0, course_rad=course,
                       xtrack_m=0.0, along_m=tas * t, remaining_m=1e5, straight_ahead_m=1e5,
                       in_turn=False, level=True, finished=False)
        truth = None
        if t - last_aware >= period - 1e-9:
            last_aware = t
            truth = AircraftState(
                time_s=t0_sim_s + t, lat_rad=math.radians(lat), lon_rad=math.radians(lon),
                alt_m=alt, tas_mps=tas, v_north_mps=vn, v_east_mps=ve, v_down_mps=0.0,
                roll_rad=0.0, pitch_rad=0.05, heading_rad=course, alpha_rad=0.05, beta_rad=0.0,
                p_rad_s=0.0, q_rad_s=0.0, r_rad_s=0.0, fuel_kg=fuel, mass_kg=mass,
                fuel_flow_kg_s=flow, throttle=float(table.throttle(tas, alt, mass)[()]),
                engine_rpm=5000.0, thrust_n=0.0, tank_fuel_kg=(fuel / 2, fuel / 2))
        ticks.append((t, t0_sim_s + t, 0.0 if k == 0 else dt, e, n, alt, s, sp, truth))
        fuel -= flow * dt
    return ticks


def _fly(onboard: OnboardSystem, timeline: Timeline, ticks: list[tuple], clock: Any
         ) -> tuple[float, float, int, int]:
    """The on-board calls of `bench.sim.flight.Flight._tick` over the stream, in two passes
    timed whole by `clock` (on a healthy stream sense asks for nothing the ticks see): seconds
    in the ticks' on-board part, seconds in sense, and their counts."""
    t0 = clock()
    for t, sim_s, dt, e, n, alt, s, sp, _ in ticks:
        onboard.navigate(dt, e, n, alt)
        onboard.arrivals(t, sim_s, ())
        for event in timeline.due(t, onboard.reached, e, n):
            onboard.operator_event(t, event, e, n)
        onboard.serve(t, s, sp)
        onboard.take_over_due(sim_s)
    t1 = clock()
    senses = [(t, truth) for t, *_, truth in ticks if truth is not None]
    t2 = clock()
    for t, truth in senses:
        onboard.sense(t, truth)
    t3 = clock()
    return t1 - t0, t3 - t2, len(ticks), len(senses)


def raw_step_us(sim_seconds: float, clock: Any) -> float:
    """µs of one bare `fdm.run()` of the MALE model at 120 Hz, autopilot engaged, in cruise
    (`bench.benchmarks.stepping`'s bare loop), by `clock`."""
    ac = Aircraft("male", dt_s=1 / STEP_HZ)
    start_trimmed(ac, lat_rad=0.75, lon_rad=0.05, alt_m=3000.0, tas_mps=42.0, heading_rad=1.0,
                  fuel_kg=300.0, payload_kg=204.0)
    ac.step(120)  # past the engagement transient
    run, n = ac._fdm.run, round(sim_seconds * STEP_HZ)
    t0 = clock()
    for _ in range(n):
        run()
    return (clock() - t0) / n * 1e6


CLOCKS = {"cpu": time.process_time, "wall": time.perf_counter}
"""`cpu`: this process's CPU time (robust on a shared machine: both sides are single-threaded
and CPU-bound); `wall`: elapsed time."""


def measure(scenario: str | Path = "scenarios/smoke.toml", *, seconds: float = 1800.0,
            repeats: int = 5, stepping_seconds: float = 120.0, clock: str = "cpu"
            ) -> dict[str, Any]:
    """Per-call costs (µs) of sense and of a tick's on-board part, their sum per simulated
    second, and its ratio to raw JSBSim stepping per simulated second, measured in this run
    (minimum over `repeats` fresh systems flying `seconds` of the stream, and over as many
    stepping runs of `stepping_seconds`)."""
    tick = CLOCKS[clock]
    sc = load_scenario(Path(scenario))
    table = PerformanceTable(payload_kg=sc.payload_kg)
    guidance_hz = RunSettings().guidance_hz
    best_sense = best_tick = best_raw = math.inf
    period = 1.0
    for _ in range(repeats):
        onboard, timeline, ev, t0 = _system(sc, table)
        period = onboard.settings.aware_period_s
        ticks = _stream(sc, table, ev, onboard, t0, seconds, guidance_hz)
        tick_s, sense_s, n_ticks, n_sense = _fly(onboard, timeline, ticks, tick)
        if onboard.alarms:
            raise RuntimeError(f"alarm on a healthy stream: {onboard.alarms[0].message}")
        best_sense = min(best_sense, sense_s / n_sense * 1e6)
        best_tick = min(best_tick, tick_s / n_ticks * 1e6)
        best_raw = min(best_raw, raw_step_us(stepping_seconds, tick))
    raw_us_per_sim_s = best_raw * STEP_HZ
    onboard_us_per_sim_s = best_sense / period + best_tick * guidance_hz
    return {"scenario": sc.name, "clock": clock, "stream_s": seconds, "repeats": repeats,
            "aware_period_s": period, "guidance_hz": guidance_hz,
            "sense_us": best_sense, "tick_onboard_us": best_tick,
            "onboard_us_per_sim_s": onboard_us_per_sim_s,
            "raw_step_us": best_raw, "raw_us_per_sim_s": raw_us_per_sim_s,
            "onboard_over_raw": onboard_us_per_sim_s / raw_us_per_sim_s}


def main() -> None:
    """Command-line entry: print the measured figures as one JSON object."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="scenarios/smoke.toml")
    parser.add_argument("--seconds", type=float, default=1800.0, help="simulated s of stream")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--stepping-seconds", type=float, default=120.0,
                        help="simulated s of raw JSBSim stepping per repeat, the reference")
    parser.add_argument("--clock", choices=sorted(CLOCKS), default="cpu")
    args = parser.parse_args()
    res = measure(args.scenario, seconds=args.seconds, repeats=args.repeats,
                  stepping_seconds=args.stepping_seconds, clock=args.clock)
    res["machine"] = f"{platform.machine()} {platform.python_version()}"
    print(json.dumps(res, sort_keys=True))


if __name__ == "__main__":
    main()
