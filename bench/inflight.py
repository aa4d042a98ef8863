"""The mission in flight: the state that changes while flying (active plan, pending events and
replans, awareness, supervisor) around the flight loop. Physics never waits for the planner: a
replan is computed at the request from the state predicted at the end of its latency (a fixed
simulated time, so runs stay reproducible; the wall time is logged too) and takes over then."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from aircraft.sim import Aircraft
from bench.awareness import Alarm, Awareness, Estimate, Truth
from bench.events import Event
from bench.flight_loop import FlightLoop
from bench.mcaplog import (
    LogLevel,
    RunLogWriter,
    Topic,
    danger_zone_features,
    geojson_message,
    log_message,
    path_features,
)
from bench.mission_build import wind_from_to_en_mps
from bench.replanning import (
    apply_event,
    exposure_rate_per_s,
    flight_plan_of,
    plan_to_nearest_landing,
    predicted_position,
    replan,
)
from bench.scenario import Scenario
from bench.supervisor import Supervisor
from guidance.flight_plan import FlightPlan, FlightPlanError
from guidance.frames import LocalFrame
from guidance.guide import Guidance, GuidanceInput, Setpoints
from planner.changes import DegradedPerformance
from planner.evaluate import Evaluation, evaluate
from planner.geometry import distance_to_zone_edge_m
from planner.mission import Mission, NodeType
from planner.performance import PerformanceModel
from planner.plan import Plan, PlanState
from planner.replan import Measured, state_mid_leg

CLOSE_THREAT_M = 4000.0  # the paper's "close threat" distance (§2.3)


def _finite(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


@dataclass(frozen=True)
class ActivePlan:
    """A plan in force: the mission it was made in, its start state, its evaluation and the
    flight plan guidance flies; `start_sim_s` is when it took over (simulation clock)."""

    index: int
    reason: str
    mission: Mission
    state: PlanState
    plan: Plan
    ev: Evaluation
    fp: FlightPlan
    start_sim_s: float
    perf: PerformanceModel
    leg_of: tuple[int, ...]  # plan leg of each flight-plan leg (a bypass is several)

    def node_of_waypoint(self, wp: int) -> int | None:
        """Plan node index of flight-plan waypoint `wp`, None for a detour vertex."""
        if wp == 0:
            return 0
        k = self.leg_of[wp - 1]
        return k + 1 if wp == len(self.leg_of) or self.leg_of[wp] != k else None


@dataclass
class _Pending:
    """A replan computed and waiting for its start point (the end of its latency)."""

    ready_sim_s: float
    active: ActivePlan | None  # None: the plan found could not be flown (see record["status"])
    record: dict


@dataclass
class InFlight:
    """Everything that changes in flight; `run` flies the mission to its end."""

    sc: Scenario
    frame: LocalFrame
    table: PerformanceModel
    ac: Aircraft
    loop: FlightLoop
    log: RunLogWriter
    awareness: Awareness
    supervisor: Supervisor
    t0_sim: float
    active: ActivePlan
    plans: list[ActivePlan] = field(default_factory=list)
    events: list[dict] = field(default_factory=list)
    replans: list[dict] = field(default_factory=list)
    alarms: list[Alarm] = field(default_factory=list)
    failures: list[tuple[Event, float]] = field(default_factory=list)  # (event, onset mission s)
    exposure: float = 0.0  # flown Σ λ·dt inside zones
    exposure_trace: list[tuple[float, float]] = field(default_factory=list)  # (mission s, Σλdt)
    estimate: Estimate | None = None
    fallback_unsafe: bool = False
    ended: str = ""  # why the flight ended before its plan did (e.g. below the floor)
    floor_m: float = 100.0  # lowest altitude the bench flies (MSL; no terrain model)
    _mission: Mission | None = None
    _pending: _Pending | None = None
    _deferred: list[tuple[str, str]] = field(default_factory=list)
    _timeline: list[Event] = field(default_factory=list)
    _reached: dict[str, float] = field(default_factory=dict)  # waypoint -> last arrival, mission s
    _seen_arrivals: int = 0
    _last_aware_s: float = -math.inf
    _last_tick_s: float = math.nan
    _iw_count: int = 0
    _net_follows: bool = True  # the net's phase follows the active plan (not while going home)
    _degraded: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._mission = self.active.mission
        self._timeline = list(self.sc.events)
        self.plans.append(self.active)

    # ----- clock helpers -------------------------------------------------------------------
    def _t(self, sim_s: float) -> float:
        return sim_s - self.t0_sim

    def _note(self, t: float, kind: str, text: str, level: LogLevel = LogLevel.INFO,
              **extra) -> None:
        self.events.append({"time_s": t, "type": kind, "message": text, **extra})
        self.log.write(Topic.EVENTS, t, log_message(t, level, text, name=kind))

    # ----- the loop ------------------------------------------------------------------------
    def run(self, *, max_time_s: float) -> str:
        """Fly until the active plan is finished or `max_time_s` of mission time; the outcome
        of the last flight-loop call ("finished" or "timeout")."""
        guidance = Guidance(self.active.fp, envelope=self.table)
        self._leg_started(self.active, 0, self.t0_sim)
        while True:
            outcome = self.loop.fly(guidance, until_time_s=self.t0_sim + max_time_s,
                                    monitor=self._monitor, new_plan=False)
            if self.ended:
                return "ended"
            if outcome != "stopped":
                if outcome == "finished":
                    self.supervisor.landed(self._t(self.loop.time_s))
                return outcome
            guidance = self._take_over()

    def _monitor(self, s: GuidanceInput, sp: Setpoints) -> bool:
        t = self._t(s.time_s)
        dt = 0.0 if math.isnan(self._last_tick_s) else s.time_s - self._last_tick_s
        self._last_tick_s = s.time_s
        if s.alt_m < self.floor_m:
            self.ended = f"below {self.floor_m:.0f} m MSL at {t:.0f} s"
            self._note(t, "flight_ended", f"flight ended: {self.ended}", LogLevel.ERROR)
            return True
        e, n, _ = self.frame.to_enu(s.lat_deg, s.lon_deg, 0.0)
        self.exposure += exposure_rate_per_s(self._mission, e, n, s.alt_m) * dt
        self._arrivals(t, s.time_s)
        if t - self._last_aware_s >= 1.0 - 1e-9:
            self._last_aware_s = t
            self.exposure_trace.append((t, self.exposure))
            self._aware(t)
        self._trigger_events(t, s, e, n)
        if self._deferred:
            urgent = [d for d in self._deferred if d[0] == "threat_close"]
            reason, source = (urgent or self._deferred)[-1]
            if self._can_start(sp, s, reason):
                self._deferred.clear()
                self._request(t, reason, source, s, sp)
        return self._pending is not None and s.time_s >= self._pending.ready_sim_s

    def exposure_at(self, t_s: float) -> float:
        """Flown exposure by mission time t_s (1 Hz trace; the total beyond its end)."""
        if not self.exposure_trace or t_s >= self.exposure_trace[-1][0]:
            return self.exposure
        ts, es = zip(*self.exposure_trace, strict=True)
        return float(np.interp(t_s, ts, es))

    def _arrivals(self, t: float, sim_s: float) -> None:
        """Arrivals (closest approach, detected a tick later): logged at their time; the
        supervisor hears of them, and of the next leg's start, now."""
        new = self.loop.arrivals[self._seen_arrivals:]
        self._seen_arrivals = len(self.loop.arrivals)
        for plan_index, wp, when in new:
            node = self.active.node_of_waypoint(wp)
            if plan_index != self.active.index or node is None:
                continue
            nid = self.active.plan.node_ids[node]
            kind = self.active.mission.node(nid).type
            self._note(self._t(when), "waypoint_reached", f"reached {nid}", waypoint=nid)
            self._reached[nid] = self._t(when)
            if not self._net_follows:
                continue  # the net is already on its way home; the old plan only fills the gap
            self.supervisor.waypoint_reached(t, kind.value)
            if node < len(self.active.plan.node_ids) - 1:
                self._leg_started(self.active, node, sim_s)

    def _leg_started(self, active: ActivePlan, leg: int, sim_s: float) -> None:
        self._net_follows = True
        a, b = active.plan.node_ids[leg], active.plan.node_ids[leg + 1]
        m = active.mission
        self.supervisor.leg_started(self._t(sim_s), m.node(a).type.value, m.node(b).type.value)

    # ----- awareness -----------------------------------------------------------------------
    def _aware(self, t: float) -> None:
        est, raised = self.awareness.update(Truth.from_state(self.ac.state()))
        self.estimate = est
        self.log.write(Topic.AWARENESS, t, {**est.as_log(), "time_s": t})
        for alarm in raised:
            self.alarms.append(alarm)
            onset = next((o for ev, o in self.failures), None)
            delay = None if onset is None else t - onset
            self._note(t, "alarm", f"alarm {alarm.kind}: {alarm.message}", LogLevel.WARNING,
                       alarm=alarm.kind, detection_delay_s=delay)
            self._degraded = {"max_tas_factor": min(1.0, est.max_tas_factor),
                              "fuel_flow_factor": max(1.0, est.fuel_flow_factor),
                              "extra_flow_kg_s": max(0.0, est.leak_est_kg_s)}
            if alarm.kind == "engine_stop":  # no powered plan exists: the net's fallback
                self._degraded["max_tas_factor"] = 0.0  # the planner has no glide model
                self._deferred.append(("abort", alarm.kind))
            elif not any(a.kind == "engine_stop" for a in self.alarms[:-1]):
                self._deferred.append(("failure", alarm.kind))

    # ----- events --------------------------------------------------------------------------
    def _trigger_events(self, t: float, s: GuidanceInput, e: float, n: float) -> None:
        reached = self._reached
        for event in list(self._timeline):
            tr = event.trigger
            if tr.at_s is not None:
                due = t >= tr.at_s + tr.delay_s
            elif tr.after is not None:
                due = tr.after in reached and t >= reached[tr.after] + tr.delay_s
            else:
                ze, zn, _ = self.frame.to_enu(event.lat_deg, event.lon_deg, 0.0)
                due = math.hypot(e - ze, n - zn) <= tr.detect_m
            if due:
                self._timeline.remove(event)
                self._fire(t, event, s, e, n)

    def _fire(self, t: float, event: Event, s: GuidanceInput, e: float, n: float) -> None:
        self._note(t, event.type, f"event {event.id} ({event.type}, {event.trigger.describe()})",
                   LogLevel.INFO, event=event.as_dict())
        if event.is_failure:
            self.failures.append((event, t))
            if event.type == "fuel_leak":
                self.ac.set_fuel_leak(tank=event.tank, rate_kg_s=event.rate_kg_s)
            elif event.type == "power_loss":
                self.ac.set_power_fraction(event.power_fraction)
            else:
                self.ac.stop_engine()
            return
        if event.type == "wind":
            we, wn = wind_from_to_en_mps(event.wind_from_deg, event.wind_mps)
            self.ac.set_wind_ned(wn, we)
        self._mission = apply_event(self._mission, event, self.frame)
        if event.type == "threat":  # the map shows every zone known so far
            zones = [(z.id, *self.frame.to_geodetic(z.centre_m[0], z.centre_m[1], 0.0)[:2],
                      z.radius_m) for z in self._mission.zones]
            self.log.write(Topic.MAP_DANGER_ZONES, t, geojson_message(danger_zone_features(
                [(zid, float(lat), float(lon), r) for zid, lat, lon, r in zones])))
        reason = {"threat": "threat_far", "objective": "objective", "wind": "weather",
                  "time_window": "time_window", "abort": "abort"}[event.type]
        if event.type == "threat":
            ze, zn, _ = self.frame.to_enu(event.lat_deg, event.lon_deg, 0.0)
            if distance_to_zone_edge_m((ze, zn), event.radius_m, e, n) < CLOSE_THREAT_M:
                reason = "threat_close"
        self._deferred.append((reason, event.id))

    # ----- replanning ----------------------------------------------------------------------
    def _latency_s(self, mode: str) -> float:
        return self.sc.replan_latency_s if mode == "best" else self.sc.close_latency_s

    def _can_start(self, sp: Setpoints, s: GuidanceInput, reason: str) -> bool:
        """A replan starts only if the aircraft stays on its leg until the new plan takes over
        (else it waits for the next leg): the start node must be on the active leg."""
        gs = max(math.hypot(s.v_north_mps, s.v_east_mps), 1.0)
        latency = self.sc.close_latency_s if reason == "threat_close" else self.sc.replan_latency_s
        return sp.remaining_m / gs > latency + 15.0

    def _perf(self) -> PerformanceModel:
        return DegradedPerformance(self.table, **self._degraded) if self._degraded else self.table

    def _request(self, t: float, reason: str, source: str, s: GuidanceInput,
                 sp: Setpoints) -> None:
        mode = self.supervisor.replanning_request(t, reason)
        if mode == "abort":
            self._net_follows = False
        latency = self._latency_s(mode)
        est = self.estimate
        fuel_now = est.fuel_est_kg if est is not None else self.ac.fuel_kg
        burn = float(np.asarray(self._perf().fuel_flow_kg_s(
            np.array([s.tas_mps]), s.alt_m, s.mass_kg))[0])
        fuel = fuel_now - burn * latency
        mass0 = self.plans[0].state.mass_kg
        fuel0 = self.plans[0].state.fuel_kg
        measured = Measured(
            time_s=t + latency,
            position_m=predicted_position(self.frame, s.lat_deg, s.lon_deg, s.alt_m,
                                          s.v_east_mps, s.v_north_mps, latency),
            fuel_kg=fuel, mass_kg=mass0 - (fuel0 - fuel),
            p_alive=self.plans[0].state.p_alive * math.exp(-self.exposure))
        self._iw_count += 1
        iw = f"IW{self._iw_count}"
        act = self.active
        leg = act.leg_of[sp.leg]
        mission, state = state_mid_leg(self._mission, self._perf(), act.state, act.plan, leg,
                                     measured, iw_id=iw)
        self._mission = mission
        budget = self.sc.close_budget_nodes if mode == "fast" else self.sc.budget_nodes
        wall0 = time.perf_counter()
        if mode == "abort":
            mission, result = plan_to_nearest_landing(mission, state, self._perf(),
                                                      self.sc.algorithm, budget)
        else:
            result = replan(mission, state, self._perf(), self.sc.algorithm, budget)
        fell_back = False
        if result.plan is None and mode != "abort":
            mission, result = plan_to_nearest_landing(mission, state, self._perf(),
                                                      self.sc.algorithm, self.sc.budget_nodes)
            fell_back = True
        wall = time.perf_counter() - wall0
        record = {
            "request_time_s": t, "reason": reason, "source": source, "mode": mode,
            "start": {"node": iw, "time_s": state.time_s, "fuel_kg": state.fuel_kg,
                      "mass_kg": state.mass_kg, "p_alive": state.p_alive,
                      "position_m": list(measured.position_m), "after": act.plan.node_ids[leg]},
            "performance": dict(self._degraded) or {"nominal": True},
            "budget_nodes": budget, "latency_s": latency, "wall_s": wall,
            "status": result.status.value, "reason_text": result.reason,
            "fallback": fell_back or mode == "abort",
            "nodes_developed": result.stats.nodes_developed, "fw_calls": result.stats.fw_calls,
            "first_admissible_g": result.stats.first_g, "best_g": result.stats.best_g,
            "old_path": list(act.plan.labels[leg:]),
            "new_path": list(result.plan.labels) if result.plan else [],
            "g": result.plan.g if result.plan else None,
        }
        plan = result.plan
        if plan is None:  # not even a landing is admissible: head for the nearest LW anyway
            plan = _direct_to_nearest_landing(mission, state, max(s.tas_mps, 1.0))
            record["unsafe"] = True
            record["new_path"] = list(plan.labels)
        ev = evaluate(mission, self._perf(), state, plan)
        try:
            fp, leg_of = flight_plan_of(self.frame, mission, plan, ev,
                                        mission_start_sim_s=self.t0_sim)
        except FlightPlanError as exc:  # the planner gave a plan guidance rejects
            record["status"] = f"unflyable: {exc}"
            new_active = None
        else:
            new_active = ActivePlan(len(self.plans), reason, mission, state, plan, ev, fp,
                                    self.t0_sim + t + latency, self._perf(), leg_of)
            record["verified"] = not ev.violations
        if self._pending is not None:  # the latest request wins
            self._pending.record["superseded"] = True
            self.replans.append(self._pending.record)
        self._pending = _Pending(self.t0_sim + t + latency, new_active, record)
        self._note(t, "replan_request", f"replan ({reason}, {mode}) from {iw}: "
                   f"{record['status']} {' '.join(record['new_path'])}", LogLevel.INFO)

    def _take_over(self) -> Guidance:
        pend, self._pending = self._pending, None
        t = self._t(self.loop.time_s)
        pend.record["take_over_time_s"] = t
        self.replans.append(pend.record)
        found = pend.active is not None
        unsafe = bool(pend.record.get("unsafe"))
        if pend.record["mode"] != "abort":
            self.supervisor.replan_done(t, found and not pend.record["fallback"])
        self._net_follows = False if pend.record["fallback"] or unsafe else self._net_follows
        if unsafe:
            self.fallback_unsafe = True
            self._note(t, "no_safe_plan", "no admissible plan, not even to a landing waypoint: "
                       f"straight to {pend.record['new_path'][-1]}", LogLevel.ERROR)
        if not found:
            self.fallback_unsafe = True
            self._note(t, "no_safe_plan", f"no flyable plan ({pend.record['status']}): "
                       "flying on", LogLevel.ERROR)
            return Guidance(self.active.fp, envelope=self.table)
        s = self.loop.read()
        act = pend.active
        fp, leg_of = flight_plan_of(self.frame, act.mission, act.plan, act.ev,
                                    mission_start_sim_s=self.t0_sim,
                                    first=(s.lat_deg, s.lon_deg, s.alt_m))
        act = ActivePlan(act.index, act.reason, act.mission, act.state, act.plan, act.ev, fp,
                         self.loop.time_s, act.perf, leg_of)
        self.active = act
        self.plans.append(act)
        self.loop.plan_index = act.index
        self._seen_arrivals = len(self.loop.arrivals)
        self._write_plan(act, t)
        self._leg_started(act, 0, self.loop.time_s)
        return Guidance(fp, envelope=self.table)

    def _write_plan(self, act: ActivePlan, t: float) -> None:
        rec = self.replans[-1] if act.index else {}
        self.log.write(Topic.PLAN, t, {
            "time_s": t, "plan_index": act.index, "reason": act.reason,
            "algorithm": self.sc.algorithm, "status": rec.get("status", "initial"),
            "path": list(act.plan.node_ids), "durations_s": list(act.plan.durations_s),
            "speeds_mps": list(act.ev.leg_tas_mps), "fuel_kg": list(act.ev.leg_fuel_kg),
            "g": next((g for g in (act.plan.g, act.ev.g) if math.isfinite(g)), 0.0),
            "statistics": {"nodes_developed": rec.get("nodes_developed", 0),
                           "first_admissible_g": _finite(rec.get("first_admissible_g")),
                           "best_g": _finite(rec.get("best_g"))}})
        self.log.write(Topic.MAP_PLAN, t, geojson_message(path_features(
            [(w.name, w.lat_deg, w.lon_deg) for w in act.fp.waypoints])))


def _direct_to_nearest_landing(mission: Mission, state: PlanState, tas_mps: float) -> Plan:
    """The last resort when nothing is admissible: straight to the closest LW at `tas_mps`."""
    here = np.asarray(mission.node(state.node_id).pos_m[:2])
    lws = [n for n in mission.nodes if n.type is NodeType.LW]
    lw = min(lws, key=lambda n: float(np.hypot(*(np.asarray(n.pos_m[:2]) - here))))
    dist = float(np.hypot(*(np.asarray(lw.pos_m[:2]) - here)))
    return Plan((state.node_id, lw.id), (False,), (dist / tas_mps,), math.nan, 0.0)
