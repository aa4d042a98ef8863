"""The on-board system in flight: awareness -> supervisor -> replanner. It knows the world only
through the sensors (awareness), the operator's messages (events), guidance's waypoint arrivals
and its own navigation state; it owns the plan in force and the replan waiting to take over.
Physics never waits for the planner: a replan is computed at its request from the state
predicted at the end of its latency, and takes over then."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace

import numpy as np

from aircraft.sim import AircraftState
from bench.clock import MissionClock
from bench.mcaplog import LogLevel
from bench.onboard.active_plan import ActivePlan
from bench.onboard.awareness import Alarm, AlarmKind, Awareness, Estimate, Truth
from bench.onboard.awareness.estimate_band import EstimateBand, Figures, figures_of
from bench.onboard.flight_plans import flight_plan_of
from bench.onboard.glide import GlideDecision, decide_glide
from bench.onboard.operator import mission_after
from bench.onboard.planners import BUILT_IN
from bench.onboard.records import ReplanMode, ReplanReason, ReplanRequest
from bench.onboard.replanner import Replan, compute_replan
from bench.onboard.requests import RequestQueue
from bench.onboard.settings import ReplanSettings
from bench.onboard.supervisor import Supervisor
from bench.recorder import Recorder
from bench.scenario.events import Event, EventKind, ThreatEvent
from guidance.flight_plan import FlightPlanError
from guidance.frames import LocalFrame
from guidance.guide import Guidance, GuidanceInput, Setpoints
from planner.changes import DegradedPerformance
from planner.geometry import distance_to_zone_edge_m, exposure_rate_per_s
from planner.glide import GlideModel, GlideStart, LandingField
from planner.mission import Mission, NodeType
from planner.performance import PerformanceModel
from planner.replan import Measured

_EVENT_REASON = {EventKind.THREAT: ReplanReason.THREAT_FAR,
                 EventKind.OBJECTIVE: ReplanReason.OBJECTIVE, EventKind.WIND: ReplanReason.WEATHER,
                 EventKind.TIME_WINDOW: ReplanReason.TIME_WINDOW,
                 EventKind.ABORT: ReplanReason.ABORT}
"""The replan an operator event asks for (a threat may turn out close: see `operator_event`)."""


def _figures_text(f: Figures) -> str:
    """The figures in one phrase, units the reader's (kg/h)."""
    stop = (f" until {f.extra_flow_min_mass_kg:.1f} kg mass" if f.extra_flow_min_mass_kg > 0
            else "")
    return (f"leak {f.extra_flow_kg_s * 3600:.2f} kg/h{stop}, max TAS "
            f"x{f.max_tas_factor:.3f}, fuel flow x{f.fuel_flow_factor:.3f}")


@dataclass(frozen=True)
class _Pending:
    """A replan computed and waiting for its take-over (simulation clock)."""

    ready_sim_s: float
    replan: Replan


class OnboardSystem:
    """The autonomy of one flight; `plans` are the plans that took over, in order. `table` is
    the aircraft's calm performance (guidance's envelope), `planning` the model the planner is
    given (default the table; in turbulence, with its calibrated costs). After an engine stop
    it plans a glide to the best of `glide_fields` with `glide_model()` (the engine-out polar)
    in the known wind `wind_en_mps` (m/s towards east, north) instead of a powered fallback:
    `glide` holds the decision, and the flight flies it."""

    def __init__(self, *, initial: ActivePlan, table: PerformanceModel, frame: LocalFrame,
                 clock: MissionClock, awareness: Awareness, supervisor: Supervisor,
                 recorder: Recorder, settings: ReplanSettings,
                 planning: PerformanceModel | None = None,
                 glide_fields: tuple[LandingField, ...] = (),
                 glide_model: Callable[[], GlideModel] | None = None,
                 wind_en_mps: tuple[float, float] = (0.0, 0.0)):
        self.table, self.frame, self.clock = table, frame, clock
        self.planning = planning if planning is not None else table  # what replans are given
        self.awareness, self.supervisor, self.recorder = awareness, supervisor, recorder
        self.settings = settings
        self.active = initial
        self.plans: list[ActivePlan] = [initial]
        self.mission: Mission = initial.mission  # the mission as known on board now
        self.reached: dict[str, float] = {}  # waypoint -> last arrival (mission s)
        self.alarms: list[Alarm] = []
        self._alarm_kinds: set[AlarmKind] = set()  # the kinds of `alarms`
        self.alarm_times_s: list[float] = []  # mission time each alarm was raised
        self.estimate: Estimate | None = None
        self.fallback_unsafe = False  # a replan found no admissible plan, not even home
        self._queue = RequestQueue()
        self._pending: _Pending | None = None
        self._degraded: dict[str, float] = {}  # the figures a replan is given (after alarms)
        self._band = EstimateBand(awareness.settings.band)
        self._iw_count = 0
        self._net_follows = True  # the net's phase follows the active plan (not going home)
        self.exposure = 0.0  # Σ λ·dt believed flown: known zones along the navigated track
        self._assumed: tuple[ActivePlan, Figures] | None = None  # the active plan's figures
        # the engine-out glide: the fields of the mission's LWs, the feathered polar (made when
        # first needed: reading it costs ~0.7 s) and the known wind (the scenario's forecast,
        # as the replans use); without fields or model an engine stop falls back to a powered
        # plan home, as before the glide existed
        self.glide_fields, self.glide_model = glide_fields, glide_model
        self.wind_en_mps = wind_en_mps
        self.glide: GlideDecision | None = None  # decided: the flight glides from now
        self._glide_wanted = False  # an engine stop is known, the glide not yet planned

    # ----- what the on-board system hears -----------------------------------------------------
    def start(self, sim_s: float | None = None) -> None:
        """The first leg of the initial plan begins: at simulation time `sim_s` when the plan
        takes over after a take-off (it then is in force from `sim_s`), else (None) at the
        mission's start."""
        if sim_s is not None and sim_s != self.active.start_sim_s:
            self.active = self.plans[0] = replace(self.active, start_sim_s=sim_s)
        self._leg_started(self.active, 0, self.active.start_sim_s)

    def mass_estimate_kg(self) -> float:
        """The mass the on-board system believes (kg): the empty mass its plans count plus the
        awareness' fuel estimate (the first plan's mass before any estimate)."""
        if self.estimate is None:
            return self.plans[0].state.mass_kg
        return self._empty_mass_kg + self.estimate.fuel_est_kg

    def landing_step(self, t_s: float, name: str) -> None:
        """A step of the arrival begins at mission time `t_s` (the supervisor's GO2LW
        sub-phases: divert, approach, final, flare, touchdown, rollout, stopped, go_around)."""
        self.supervisor.enter_sub_phase(t_s, name)

    def takeoff_step(self, t_s: float, name: str) -> None:
        """A step of the take-off begins at mission time `t_s` (the supervisor's TO
        sub-phases: runup, roll, rotate, climb)."""
        self.supervisor.enter_sub_phase(t_s, name)

    def arrivals(self, t_s: float, sim_s: float,
                 arrivals: Iterable[tuple[int, int, float]]) -> None:
        """Guidance's new arrivals (plan index, waypoint, sim s; detected a tick late): logged
        at their time; the supervisor hears of them, and of the next leg's start, now."""
        for plan_index, wp, when in arrivals:
            node = self.active.node_of_waypoint(wp)
            if plan_index != self.active.index or node is None:
                continue
            nid = self.active.plan.node_ids[node]
            kind = self.active.mission.node(nid).type
            arrived = self.clock.mission_s(when)
            self.recorder.note(arrived, "waypoint_reached", f"reached {nid}", waypoint=nid)
            self.reached[nid] = arrived
            if not self._net_follows:
                continue  # the net is already on its way home; the old plan only fills the gap
            self.supervisor.waypoint_reached(t_s, kind.value)
            if node < len(self.active.plan.node_ids) - 1:
                self._leg_started(self.active, node, sim_s)

    def navigate(self, dt_s: float, e_m: float, n_m: float, alt_m: float) -> None:
        """The navigated position after `dt_s`: the exposure believed flown in known zones."""
        self.exposure += exposure_rate_per_s(self.mission.zones, (e_m, n_m, alt_m)) * dt_s

    def sense(self, t_s: float, truth: AircraftState) -> None:
        """One awareness step on the sensors' view of `truth`; alarms ask for replans, and so
        does a failure's estimate once it leaves the band of the plan in force."""
        est, raised = self.awareness.update(Truth.from_state(truth))
        self.estimate = est
        self.recorder.awareness(t_s, est.as_log())
        stopped = AlarmKind.ENGINE_STOP in self._alarm_kinds
        for alarm in raised:
            self.alarms.append(alarm)
            self._alarm_kinds.add(alarm.kind)
            self.alarm_times_s.append(t_s)
            self.recorder.note(t_s, "alarm", f"alarm {alarm.kind}: {alarm.message}",
                               LogLevel.WARNING, alarm=alarm.kind.value)
            self._band.restart(t_s)
            if alarm.kind is AlarmKind.ENGINE_STOP and self._can_glide:
                stopped = True  # no powered plan exists: a glide, planned at the next tick
                self._glide_wanted = True
            elif alarm.kind is AlarmKind.ENGINE_STOP:  # no glide model: the net's fallback
                stopped = True
                self._degraded = {**self._figures(est).as_dict(),
                                  "max_tas_factor": 0.0}  # the planner has no glide model
                self._queue.push(ReplanRequest(t_s, ReplanReason.ABORT, alarm.kind.value))
            elif not stopped:
                self._degraded = self._figures(est).as_dict()
                self._queue.push(ReplanRequest(t_s, ReplanReason.FAILURE, alarm.kind.value))
        if self.alarms and not stopped and not raised:
            self._follow_estimate(t_s, est)

    def _figures(self, est: Estimate) -> Figures:
        """The degraded performance after the alarms raised so far, from the estimate now."""
        return figures_of(est, self._alarm_kinds, self.awareness.settings.band,
                          empty_mass_kg=self._empty_mass_kg)

    @property
    def _empty_mass_kg(self) -> float:
        """The mass without fuel, as the replans' states count it (`_measured`), less the
        fuel's caution: a leak's stop, in fuel on board, is counted from the same fuel."""
        first = self.plans[0].state
        return first.mass_kg - first.fuel_kg - self._fuel_caution_kg()

    def _fuel_caution_kg(self) -> float:
        """After a leak alarm fuel leaves unmetered: replans plan with what the estimate can
        vouch for, its lower bound (the band's k sigma), so that a plan flown down to the
        reserve keeps it (replan_failure seeds 1, 2 landed 0.9 and 0.4 kg under it without)."""
        if self.estimate is None or AlarmKind.FUEL_LEAK not in self._alarm_kinds:
            return 0.0
        return self.awareness.settings.band.leak_k_sigma * self.estimate.fuel_std_kg

    def _follow_estimate(self, t_s: float, est: Estimate) -> None:
        """After a failure alarm every replan plans with the estimate of now; when no replan is
        waiting and the estimate has left the band of the plan in force (`estimate_band`), one
        is asked for."""
        current = self._figures(est)
        self._degraded = current.as_dict()
        if self._queue or self._pending is not None:  # that replan will plan with `current`
            self._band.restart(t_s)
            return
        if self._assumed is None or self._assumed[0] is not self.active:
            self._assumed = (self.active, Figures.of(self.active.perf))
        assumed = self._assumed[1]
        kind = self._band.check(t_s, assumed=assumed, current=current,
                                leak_std_kg_s=est.leak_std_kg_s,
                                remaining_s=self.active.ev.arrival_s[-1] - t_s,
                                mass_kg=self._empty_mass_kg + est.fuel_est_kg,
                                engine_flow_kg_s=est.engine_flow_kg_s,
                                stop_std_kg=est.leak_stop_std_kg)
        if kind is None:
            return
        self.recorder.note(t_s, "estimate_update", f"estimate update ({kind}): "
                           f"{_figures_text(assumed)} planned, now {_figures_text(current)} "
                           f"(leak sigma {est.leak_std_kg_s * 3600:.2f} kg/h)",
                           alarm=kind.value)
        self._queue.push(ReplanRequest(t_s, ReplanReason.ESTIMATE_UPDATE, kind.value))

    def operator_event(self, t_s: float, event: Event, e_m: float, n_m: float) -> None:
        """A message from the operator or the payload (threat, objective, window, wind,
        abort), the aircraft at (e, n): the mission changes and a replan is asked for."""
        changed = mission_after(self.mission, event, self.frame)
        if changed is not self.mission:
            self.recorder.mission(t_s, event.id, changed)
        self.mission = changed
        reason = _EVENT_REASON[event.kind]
        if isinstance(event, ThreatEvent):  # the map shows every zone known so far
            self.recorder.known_zones(t_s, self.mission)
            ze, zn, _ = self.frame.to_enu(event.lat_deg, event.lon_deg, 0.0)
            if (distance_to_zone_edge_m((ze, zn), event.radius_m, e_m, n_m)
                    < self.settings.close_threat_m):
                reason = ReplanReason.THREAT_CLOSE
        self._queue.push(ReplanRequest(t_s, reason, event.id))

    # ----- the engine-out glide ---------------------------------------------------------------
    @property
    def _can_glide(self) -> bool:
        return bool(self.glide_fields) and self.glide_model is not None

    def _decide_glide(self, t_s: float, s: GuidanceInput) -> None:
        """The glide after an engine stop, from the state estimate now: the mission ENU
        position and ground velocity navigated, the altitude, the mass from the fuel estimate;
        the supervisor falls back (GO2LW, FALLBACK) and enters its "glide" sub-phase."""
        first = self.plans[0].state
        fuel = self.estimate.fuel_est_kg if self.estimate is not None else first.fuel_kg
        e, n, _ = self.frame.to_enu(s.lat_deg, s.lon_deg, 0.0)
        start = GlideStart.from_ground_velocity(
            float(e), float(n), s.alt_m, first.mass_kg - (first.fuel_kg - fuel),
            s.v_east_mps, s.v_north_mps, self.wind_en_mps)
        self.glide = decide_glide(t_s, start, self.wind_en_mps, self.glide_fields,
                                  self.glide_model())
        self._glide_wanted = False
        self._queue = RequestQueue()  # no powered plan will fly any more
        if self._pending is not None:
            self._pending.replan.record.superseded = True
            self.recorder.replan(self._pending.replan.record)
            self._pending = None
        self._net_follows = False
        self.supervisor.replanning_request(t_s, ReplanReason.ABORT.value)
        g = self.glide
        self.recorder.note(t_s, "glide_reach", g.message,
                           LogLevel.INFO if g.reachable else LogLevel.ERROR,
                           field=g.option.field_id, reachable=g.reachable,
                           margin_m=round(g.option.margin_m, 1))
        self.supervisor.enter_sub_phase(t_s, "glide")

    @property
    def glide_due(self) -> bool:
        """The glide is decided: the flight feathers and flies it from now."""
        return self.glide is not None

    # ----- replanning -------------------------------------------------------------------------
    def serve(self, t_s: float, s: GuidanceInput, sp: Setpoints) -> None:
        """Start the most urgent waiting request if the aircraft flies straight on until the
        replan would take over (else it waits until the next turn is flown): the start point
        and course are predicted by straight flight. After an engine stop: plan the glide."""
        if self._glide_wanted:
            self._decide_glide(t_s, s)
            return
        request = self._queue.peek()
        if request is None:
            return
        latency = self.settings.latency_s(ReplanMode(self.supervisor.mode_for(request.reason)))
        gs = max(math.hypot(s.v_north_mps, s.v_east_mps), 1.0)
        if sp.straight_ahead_m / gs <= latency + self.settings.start_margin_s:
            return
        self._request(t_s, self._queue.take(), s, sp)

    def take_over_due(self, sim_s: float) -> bool:
        """A computed replan has reached its take-over time, or the glide is decided."""
        return self.glide is not None or (self._pending is not None
                                          and sim_s >= self._pending.ready_sim_s)

    def _perf(self) -> PerformanceModel:
        return (DegradedPerformance(self.planning, **self._degraded) if self._degraded
                else self.planning)

    def _measured(self, t_s: float, s: GuidanceInput, latency_s: float) -> Measured:
        """The state predicted at the end of the latency, from the estimates (fuel burnt at the
        present flow, straight flight at the present ground velocity)."""
        first = self.plans[0].state
        fuel_now = self.estimate.fuel_est_kg if self.estimate is not None else first.fuel_kg
        fuel_now -= self._fuel_caution_kg()
        burn = float(np.asarray(self._perf().fuel_flow_kg_s(
            np.array([s.tas_mps]), s.alt_m, s.mass_kg))[0])
        fuel = fuel_now - burn * latency_s
        return Measured(
            time_s=t_s + latency_s,
            position_m=self._dead_reckoned_m(s, latency_s),
            fuel_kg=fuel, mass_kg=first.mass_kg - (first.fuel_kg - fuel),
            p_alive=first.p_alive * math.exp(-self.exposure),
            course_rad=math.atan2(s.v_east_mps, s.v_north_mps))

    def _dead_reckoned_m(self, s: GuidanceInput, ahead_s: float) -> tuple[float, float, float]:
        """Mission ENU position `ahead_s` from now at the present ground velocity."""
        e, n, _ = self.frame.to_enu(s.lat_deg, s.lon_deg, 0.0)
        return (float(e + s.v_east_mps * ahead_s), float(n + s.v_north_mps * ahead_s),
                float(s.alt_m))

    def _request(self, t_s: float, request: ReplanRequest, s: GuidanceInput,
                 sp: Setpoints) -> None:
        mode = ReplanMode(self.supervisor.replanning_request(t_s, request.reason.value))
        if mode is ReplanMode.ABORT:
            self._net_follows = False
        latency = self.settings.latency_s(mode)
        self._iw_count += 1
        iw = f"IW{self._iw_count}"
        self.mission, replan = compute_replan(
            request, mode, mission=self.mission, active=self.active,
            leg=self.active.leg_of[sp.leg], measured=self._measured(t_s, s, latency),
            perf=self._perf(), performance_note=dict(self._degraded) or {"nominal": True},
            settings=self.settings, latency_s=latency, iw_id=iw, tas_mps=s.tas_mps)
        if self._pending is not None:  # the latest request wins
            self._pending.replan.record.superseded = True
            self.recorder.replan(self._pending.replan.record)
        self._pending = _Pending(self.clock.sim_s(t_s + latency), replan)
        rec = replan.record
        if replan.failure:  # the external planner failed or found nothing: a fall-back flies
            asked = self.settings.planner.name if self.settings.planner else BUILT_IN
            self.recorder.note(t_s, "planner_failed", f"{replan.failure}: the bench's "
                               "fall-back plans", LogLevel.ERROR, planner=asked)
        by = "" if rec.planner == BUILT_IN else f" by {rec.planner}"
        self.recorder.note(t_s, "replan_request", f"replan ({request.reason.value}, "
                           f"{mode.value}) from {iw}: {rec.status} {' '.join(rec.new_path)}{by}")

    def take_over(self, sim_s: float, s: GuidanceInput) -> Guidance | None:
        """The waiting replan takes over from the aircraft's position `s`: the guidance to fly
        from now; None when guidance cannot fly it, and the plan in force goes on where it is
        (its guidance kept by the caller, not restarted at its first leg)."""
        pend, self._pending = self._pending, None
        replan, rec = pend.replan, pend.replan.record
        t = self.clock.mission_s(sim_s)
        rec.take_over_time_s = t
        try:
            fp, leg_of = flight_plan_of(self.frame, replan.mission, replan.plan, replan.ev,
                                        mission_start_sim_s=self.clock.t0_sim_s,
                                        first=(s.lat_deg, s.lon_deg, s.alt_m),
                                        start_course_rad=math.atan2(s.v_east_mps,
                                                                    s.v_north_mps))
        except FlightPlanError as exc:  # the planner gave a plan guidance rejects
            rec.status = f"unflyable: {exc}"
            fp = None
        self.recorder.replan(rec)
        if rec.mode is not ReplanMode.ABORT:
            self.supervisor.replan_done(t, fp is not None and not rec.fallback)
        if rec.fallback or rec.unsafe:
            self._net_follows = False
        if rec.unsafe:
            self.fallback_unsafe = True
            self.recorder.note(t, "no_safe_plan", "no admissible plan, not even to a landing "
                               f"waypoint: straight to {rec.new_path[-1]}", LogLevel.ERROR)
        if fp is None:
            self.fallback_unsafe = True
            self.recorder.note(t, "no_safe_plan", f"no flyable plan ({rec.status}): flying on",
                               LogLevel.ERROR)
            return None
        act = ActivePlan(len(self.plans), rec.request.reason.value, replan.mission,
                         replan.state, replan.plan, replan.ev, fp, sim_s, replan.perf, leg_of)
        self.active = act
        self.plans.append(act)
        self.recorder.plan(t, act, status=rec.status, nodes_developed=rec.nodes_developed,
                           first_admissible_g=rec.first_admissible_g, best_g=rec.best_g,
                           planner=None if rec.planner == BUILT_IN else rec.planner)
        self._leg_started(act, 0, sim_s)
        return Guidance(fp, envelope=self.table)

    def landed(self, sim_s: float) -> None:
        """The last plan's landing waypoint is reached."""
        self.supervisor.landed(self.clock.mission_s(sim_s))

    def _leg_started(self, active: ActivePlan, leg: int, sim_s: float) -> None:
        self._net_follows = True
        a, b = active.plan.node_ids[leg], active.plan.node_ids[leg + 1]
        m = active.mission
        if m.node(b).type is NodeType.TOW:  # the departure leg: the take-off's last step
            self.supervisor.enter_sub_phase(self.clock.mission_s(sim_s), "departure")
            return
        self.supervisor.leg_started(self.clock.mission_s(sim_s), m.node(a).type.value,
                                    m.node(b).type.value)
