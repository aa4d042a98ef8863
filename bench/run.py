"""`bench run`: load -> plan -> verify -> fly in JSBSim through guidance -> compare -> check
-> log. One function of the scenario and the seed; all state lives in this run."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from aircraft.flight import start_trimmed
from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft
from bench.awareness import Awareness
from bench.compare import leg_rows, mission_planned, outcome, segments
from bench.flight_loop import FlightLoop
from bench.inflight import ActivePlan, InFlight
from bench.mcaplog import (
    RunLogWriter,
    Topic,
    danger_zone_features,
    geojson_message,
    location_fix,
    package_versions,
    path_features,
)
from bench.mission_build import build_mission, initial_state, origin_frame, wind_east_north_mps
from bench.replanning import flight_plan_of
from bench.scenario import Scenario
from bench.supervisor import Supervisor
from guidance.guide import GuidanceInput, Setpoints
from planner.evaluate import evaluate
from planner.search import search


def json_safe(value):
    """Replace non-finite floats (which JSON cannot carry) by None, recursively."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    return value


@dataclass(frozen=True)
class CheckResult:
    """One acceptance check: measured value against its limit."""

    name: str
    passed: bool
    value: float
    limit: float
    unit: str

    def as_dict(self) -> dict:
        return {"name": self.name, "passed": bool(self.passed), "value": float(self.value),
                "limit": float(self.limit), "unit": self.unit}


@dataclass
class RunResult:
    """Everything `bench run --json` prints."""

    scenario: str
    seed: int
    checks: list[CheckResult] = field(default_factory=list)
    legs: list[dict] = field(default_factory=list)
    fuel_planned_kg: float = math.nan
    fuel_flown_kg: float = math.nan
    duration_planned_s: float = math.nan
    duration_flown_s: float = math.nan
    realtime_factor: float = math.nan
    profit_planned: float = math.nan
    profit_achieved: float = math.nan
    expected_profit_achieved: float = math.nan
    survival_planned: float = math.nan
    survival_flown: float = math.nan
    path: list[str] = field(default_factory=list)
    events: list[dict] = field(default_factory=list)
    replans: list[dict] = field(default_factory=list)
    mcap: str = ""

    @property
    def verdict(self) -> str:
        return "pass" if self.checks and all(c.passed for c in self.checks) else "fail"

    def as_dict(self) -> dict:
        """The `bench run --json` object (non-finite numbers as null)."""
        return json_safe({
            "scenario": self.scenario, "seed": self.seed, "verdict": self.verdict,
            "checks": [c.as_dict() for c in self.checks], "path": self.path,
            "fuel_planned_kg": self.fuel_planned_kg, "fuel_flown_kg": self.fuel_flown_kg,
            "duration_planned_s": self.duration_planned_s,
            "duration_flown_s": self.duration_flown_s, "legs": self.legs,
            "profit_planned": self.profit_planned, "profit_achieved": self.profit_achieved,
            "expected_profit_achieved": self.expected_profit_achieved,
            "survival_planned": self.survival_planned, "survival_flown": self.survival_flown,
            "events": self.events, "replans": self.replans,
            "realtime_factor": self.realtime_factor, "mcap": self.mcap,
        })


def run_scenario(sc: Scenario, *, seed: int = 0, out_dir: Path = Path("logs"),
                 state_hz: float = 10.0) -> RunResult:
    """Plan, fly, compare and check one scenario; write its MCAP log to `out_dir`."""
    result = RunResult(scenario=sc.name, seed=seed)
    table = PerformanceTable()
    mission = build_mission(sc)
    state = initial_state(sc)
    search_result = search(mission, state, table, sc.algorithm, budget_nodes=sc.budget_nodes)
    plan = search_result.plan
    result.checks.append(CheckResult("plan_found", plan is not None, float(plan is not None),
                                     1.0, "bool"))
    if plan is None:
        return result
    ev = evaluate(mission, table, state, plan)
    result.checks.append(CheckResult("plan_verified", not ev.violations,
                                     float(len(ev.violations)), 0.0, "violations"))
    result.path = list(plan.node_ids)
    out_dir.mkdir(parents=True, exist_ok=True)
    mcap_path = out_dir / f"{sc.name}-seed{seed}.mcap"
    metadata = {"scenario": {"path": sc.path, "toml": sc.text},
                "versions": package_versions("jsbsim", "numpy", "scipy", "mcap", "male-bench")}
    with RunLogWriter(mcap_path, scenario=sc.name, seed=seed, metadata=metadata) as log:
        _fly_and_check(sc, seed, mission, state, table, plan, ev, search_result, log, result,
                       state_hz)
    result.mcap = str(mcap_path)
    return result


def _fly_and_check(sc, seed, mission, state, table, plan, ev, search_result, log, result,
                   state_hz):
    by_id = {w.id: w for w in sc.waypoints}
    tow, nxt = by_id[plan.node_ids[0]], by_id[plan.node_ids[1]]
    frame = origin_frame(sc)
    e0, n0, _ = frame.to_enu(tow.lat_deg, tow.lon_deg, 0.0)
    e1, n1, _ = frame.to_enu(nxt.lat_deg, nxt.lon_deg, 0.0)
    ac = Aircraft()
    start_trimmed(ac, lat_rad=math.radians(tow.lat_deg), lon_rad=math.radians(tow.lon_deg),
                  alt_m=tow.alt_m, tas_mps=ev.leg_tas_mps[0],
                  heading_rad=math.atan2(e1 - e0, n1 - n0), fuel_kg=sc.fuel_kg,
                  payload_kg=sc.payload_kg)
    we, wn = wind_east_north_mps(sc)
    ac.set_wind_ned(wn, we)
    if sc.turbulence:
        ac.set_turbulence(severity=sc.turbulence, wind_20ft_mps=15.0, seed=seed)
    t0 = ac.time_s
    fp, leg_of = flight_plan_of(frame, mission, plan, ev, mission_start_sim_s=t0)
    stats = search_result.stats
    log.write(Topic.PLAN, 0.0, {
        "time_s": 0.0, "plan_index": 0, "reason": "initial", "algorithm": sc.algorithm,
        "status": search_result.status.value, "path": list(plan.node_ids),
        "durations_s": list(plan.durations_s), "speeds_mps": list(ev.leg_tas_mps),
        "fuel_kg": list(ev.leg_fuel_kg), "g": plan.g,
        "statistics": {"nodes_developed": stats.nodes_developed,
                       "first_admissible_g": stats.first_g, "best_g": stats.best_g}})
    log.write(Topic.MAP_PLAN, 0.0, geojson_message(path_features(
        [(w.name, w.lat_deg, w.lon_deg) for w in fp.waypoints])))
    if sc.zones:
        log.write(Topic.MAP_DANGER_ZONES, 0.0, geojson_message(danger_zone_features(
            [(z.id, z.lat_deg, z.lon_deg, z.radius_m) for z in sc.zones])))

    def observe(s: GuidanceInput, sp: Setpoints) -> None:
        t = s.time_s - t0
        st = ac.state()
        log.write(Topic.STATE, t, {
            "time_s": t, "lat_deg": s.lat_deg, "lon_deg": s.lon_deg, "alt_m": s.alt_m,
            "tas_mps": s.tas_mps, "gs_mps": math.hypot(s.v_north_mps, s.v_east_mps),
            "heading_rad": st.heading_rad, "roll_rad": st.roll_rad, "pitch_rad": st.pitch_rad,
            "vs_mps": st.vs_mps, "fuel_kg": st.fuel_kg, "fuel_flow_kg_s": st.fuel_flow_kg_s,
            "throttle": st.throttle, "rpm": st.engine_rpm})
        log.write(Topic.TRACK, t, location_fix(t, s.lat_deg, s.lon_deg, s.alt_m,
                                               heading_rad=st.heading_rad))
        wps = flight.active.fp.waypoints
        log.write(Topic.SETPOINTS, t, {
            "time_s": t, "leg_from": wps[sp.leg].name, "leg_to": wps[sp.leg + 1].name,
            "tas_mps": sp.tas_mps, "alt_m": sp.altitude_m, "course_rad": sp.course_rad,
            "roll_rad": sp.bank_rad, "xtrack_m": sp.xtrack_m})

    def on_change(t: float, marking: dict, fired: str | None, phase: str) -> None:
        log.write(Topic.SUPERVISOR, max(t, 0.0), {"time_s": max(t, 0.0), "marking": marking,
                                                 "fired": fired, "phase": phase})

    supervisor = Supervisor(on_change=on_change)
    supervisor.start(0.0)
    supervisor.plan_ready(0.0)
    loop = FlightLoop(ac, guidance_hz=5.0, observer=observe, observe_hz=state_hz)
    loop.plan_index = 0
    active = ActivePlan(0, "initial", mission, state, plan, ev, fp, t0, table, leg_of)
    flight = InFlight(sc=sc, frame=frame, table=table, ac=ac, loop=loop, log=log,
                      awareness=Awareness(table, seed=seed, fuel_kg0=sc.fuel_kg),
                      supervisor=supervisor, t0_sim=t0, active=active)
    max_time = 1.5 * ev.duration_s + 600.0
    outcome = flight.run(max_time_s=max_time)
    result.realtime_factor = loop.realtime_factor
    result.events = flight.events
    result.replans = flight.replans
    result.path = list(flight.active.plan.labels)
    _compare_and_check(sc, flight, loop, outcome == "finished", log, result)


def _compare_and_check(sc, flight: InFlight, loop: FlightLoop, finished: bool, log,
                       result) -> None:
    t0 = flight.t0_sim
    samples = loop.samples
    times = [s.time_s for s in samples]
    fuel_t = [s.fuel_kg for s in samples]
    last_plan = flight.active
    last_wp = len(last_plan.fp.waypoints) - 1
    end_arrival = [t for k, wp, t in loop.arrivals if k == last_plan.index and wp == last_wp]
    landed = finished and bool(end_arrival)
    end_t = end_arrival[0] if end_arrival else loop.time_s
    segs = segments(flight.plans, t0, end_t, landed)
    for seg in segs:
        for row in leg_rows(seg, samples, loop.arrivals, t0):
            result.legs.append(row)
            log.write(Topic.COMPARISON, seg.end_s, {"time_s": seg.end_s, "leg_index":
                      len(result.legs) - 1, **{key: (0.0 if v is None or (isinstance(v, float)
                                                   and not math.isfinite(v)) else v)
                                             for key, v in row.items()
                                             if key not in ("plan", "cut")}})
    fuel_planned, end_planned, expo_planned = mission_planned(segs)
    result.fuel_planned_kg = fuel_planned
    result.fuel_flown_kg = samples[0].fuel_kg - float(np.interp(end_t, times, fuel_t))
    result.duration_planned_s = end_planned
    result.duration_flown_s = end_t - t0
    checks = sc.checks
    fuel_min = min(fuel_t)
    worst_window = 0.0
    for k, wp, t in loop.arrivals:
        p = flight.plans[k]
        node = p.node_of_waypoint(wp)
        if node is None:
            continue
        lo, hi = p.mission.windows_s[p.mission.index[p.plan.node_ids[node]]]
        worst_window = max(worst_window, lo - (t - t0), (t - t0) - hi)
    expo_flown = flight.exposure
    out = outcome(flight.plans, loop.arrivals, t0, flight.exposure_at,
                  flight.plans[0].state.p_alive * math.exp(-expo_planned),
                  window_tol_s=checks.window_tol_s)
    result.profit_planned = out.profit_planned
    result.profit_achieved = out.profit_achieved
    result.expected_profit_achieved = out.expected_profit_achieved
    result.survival_planned = out.survival_planned
    result.survival_flown = out.survival_flown
    fuel_err = abs(result.fuel_flown_kg - fuel_planned) / fuel_planned * 100.0
    time_err = abs(result.duration_flown_s - end_planned) / end_planned * 100.0
    expo_limit = expo_planned * (1 + checks.exposure_rel_tol) + checks.exposure_abs_tol
    result.checks.extend([
        CheckResult("landing_reached", landed, float(landed), 1.0, "bool"),
        CheckResult("fuel_reserve", fuel_min >= sc.reserve_kg, fuel_min, sc.reserve_kg, "kg"),
        CheckResult("time_windows", worst_window <= checks.window_tol_s, worst_window,
                    checks.window_tol_s, "s"),
        CheckResult("danger_exposure", expo_flown <= expo_limit, expo_flown, expo_limit,
                    "lambda*s"),
        CheckResult("mission_fuel_error", fuel_err <= 100 * checks.fuel_rel_tol, fuel_err,
                    100 * checks.fuel_rel_tol, "%"),
        CheckResult("mission_time_error", time_err <= 100 * checks.time_rel_tol, time_err,
                    100 * checks.time_rel_tol, "%"),
    ])
    if sc.events:
        n = sum(1 for r in flight.replans if not r.get("superseded"))
        exp = sc.expect
        result.checks.append(CheckResult("replan_count", exp.replans_min <= n <= exp.replans_max,
                                         float(n), float(exp.replans_max), "replans"))
        result.checks.append(CheckResult("safe_plan_held", not flight.fallback_unsafe,
                                         float(not flight.fallback_unsafe), 1.0, "bool"))
    for event, onset in flight.failures:
        alarm_t = [e["time_s"] for e in flight.events if e["type"] == "alarm"
                   and e["time_s"] >= onset]
        delay = (alarm_t[0] - onset) if alarm_t else math.inf
        result.checks.append(CheckResult(f"detection_delay[{event.id}]",
                                         delay <= sc.expect.detection_delay_max_s, delay,
                                         sc.expect.detection_delay_max_s, "s"))
    t_end = end_t - t0
    for c in result.checks:
        log.write(Topic.CHECKS, t_end, {"time_s": t_end, **c.as_dict()})
