"""`bench run`: load -> plan -> verify -> fly in JSBSim through guidance -> compare -> check
-> log. Orchestration only: the world (`bench.sim`), the on-board system (`bench.onboard`), the
recorder (`bench.recorder`) and the evaluation (`bench.evaluation`) do the work."""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from aircraft.calibrate import EMPTY_MASS_KG
from aircraft.errors import PerformanceTableError
from aircraft.glide import GlidePolar
from aircraft.landing_table import LandingTable
from aircraft.performance import PerformanceTable
from aircraft.units import MPS_PER_KT
from bench.arrival import Arrival, plan_arrival
from bench.clock import MissionClock
from bench.departure import Departure, planning_start
from bench.errors import InputError
from bench.evaluation.checks import CheckResult, flight_checks, plan_checks
from bench.evaluation.flown import judge_flight
from bench.evaluation.record import (
    FlightRecord,
    GlideRecord,
    TakeoffRecord,
    detection_delays_s,
)
from bench.mcaplog import LogWriteError, RunLogWriter, log_path, package_versions
from bench.onboard.active_plan import ActivePlan
from bench.onboard.awareness import Awareness
from bench.onboard.flight_plans import flight_plan_of
from bench.onboard.glide import FieldSource, landing_fields
from bench.onboard.planners import BUILT_IN, LoadedPlanner, initial_plan, load_planner
from bench.onboard.settings import ReplanSettings
from bench.onboard.supervisor import Supervisor
from bench.onboard.system import OnboardSystem
from bench.planfile import BoundPlan, bind_plan, load_plan_file
from bench.progress import PROGRESS_PERIOD_S
from bench.recorder import Recorder, aircraft_card, finite_or_none
from bench.scenario import Scenario
from bench.scenario.draw import realise
from bench.scenario.mission import (
    origin_frame,
    planning_performance,
    wind_east_north_mps,
)
from bench.sim.flight import ArrivalImpossible, Flight, FlightEnd, GlideFlown, take_off
from bench.sim.landing import ArrivalFlown
from bench.sim.loop import FlightLoop
from bench.sim.timeline import Timeline, event_summaries
from bench.sim.world import World, WorldSettings
from guidance.flight_plan import FlightPlan
from guidance.frames import LocalFrame
from guidance.guide import GuidanceInput, Setpoints
from planner.evaluate import Evaluation, evaluate
from planner.mission import Mission, NodeType
from planner.performance import PerformanceModel
from planner.plan import Plan, PlanState

#: inside the table's level band by this fraction when a plan's first TAS is outside it: the
#: trim at the band's very top needs a hair more than max continuous power
START_TAS_MARGIN = 0.005
PLAN_FILE = "plan file"  # `planner` of a `bench fly` run: the initial plan came from its file


@dataclass(frozen=True, kw_only=True)
class RunSettings:
    """Rates and limits of a run, with their units and reasons."""

    state_hz: float = 10.0  # /state log rate; /setpoints at each new guidance output
    track_hz: float = 1.0  # /track (the map's trace: 45 m apart at cruise; /state has 10 Hz)
    guidance_hz: float = 5.0  # guidance (lateral, vertical, speed) update rate
    time_limit_factor: float = 1.5  # the flight may last this many times the planned duration
    time_limit_margin_s: float = 600.0  # ... plus this, before it is stopped as a timeout


def json_safe(value):
    """Replace non-finite floats (which JSON cannot carry) by None, recursively."""
    if isinstance(value, float):
        return finite_or_none(value)
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    return value


#: The log's metadata record of the mission totals (`RunResult.mission_figures`).
MISSION_METADATA = "mission_result"
MISSION_KEYS = ("fuel_planned_kg", "fuel_flown_kg", "fuel_gust_kg", "duration_planned_s",
                "duration_flown_s", "profit_planned", "profit_achieved",
                "expected_profit_achieved", "survival_planned", "survival_flown")


@dataclass
class RunResult:
    """Everything `bench run --json` prints."""

    scenario: str
    seed: int
    checks: list[CheckResult] = field(default_factory=list)
    legs: list[dict] = field(default_factory=list)
    fuel_planned_kg: float = math.nan
    fuel_flown_kg: float = math.nan
    fuel_gust_kg: float = 0.0  # of the flown fuel, what the vertical gusts' work cost (world)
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
    unfired_events: list[dict] = field(default_factory=list)  # {id, type, trigger}: not fired
    mcap: str = ""
    drawn: dict[str, float] = field(default_factory=dict)  # the seed's draw of the ranges
    takeoff: dict | None = None  # `takeoff_figures` of a flight that began on a runway
    landing: dict | None = None  # `landing_figures` of a flight that landed (or tried)
    glide: dict | None = None  # `glide_figures` of a flight that ended gliding (engine stop)
    planner: str = BUILT_IN  # who made the initial plan (each replan says its own)

    def mission_figures(self) -> dict[str, str]:
        """The mission's totals and unfired events as the `mission_result` metadata record of
        the log (each value JSON text, null when not measured): the JSON's numbers, which
        `bench report` prints."""
        out = {k: json.dumps(finite_or_none(float(getattr(self, k)))) for k in MISSION_KEYS}
        return out | {"unfired_events": json.dumps(self.unfired_events)}

    @property
    def verdict(self) -> str:
        return "pass" if self.checks and all(c.passed for c in self.checks) else "fail"

    def as_dict(self) -> dict:
        """The `bench run --json` object (non-finite numbers as null)."""
        return json_safe({
            "scenario": self.scenario, "seed": self.seed, "verdict": self.verdict,
            "checks": [c.as_dict() for c in self.checks], "path": self.path,
            "fuel_planned_kg": self.fuel_planned_kg, "fuel_flown_kg": self.fuel_flown_kg,
            "fuel_gust_kg": self.fuel_gust_kg,
            "duration_planned_s": self.duration_planned_s,
            "duration_flown_s": self.duration_flown_s, "legs": self.legs,
            "profit_planned": self.profit_planned, "profit_achieved": self.profit_achieved,
            "expected_profit_achieved": self.expected_profit_achieved,
            "survival_planned": self.survival_planned, "survival_flown": self.survival_flown,
            "events": self.events, "replans": self.replans,
            "unfired_events": self.unfired_events,
            "realtime_factor": self.realtime_factor, "mcap": self.mcap, "drawn": self.drawn,
            "planner": self.planner, "takeoff": self.takeoff, "landing": self.landing,
            "glide": self.glide,
        })


def scenario_seed(sc: Scenario, seed: int | None) -> int:
    """The run's seed: `seed`, or None for the scenario's own (`Scenario.seed`, else 0)."""
    if seed is None:
        seed = 0 if sc.seed is None else sc.seed
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"seed {seed!r}: must be an integer >= 0")
    return seed


@dataclass(frozen=True)
class InitialPlan:
    """A plan that exists, as the run flies and judges it: the mission it is made in (with any
    waypoints it added), the start state, the plan, `ev` (what the flight is compared with and
    guidance is given: the planner's evaluation, or a plan file's claims), the number of
    violations the independent re-check found, the planner's status and statistics, and
    `flight_plan(frame, mission_start_sim_s)`, guidance's plan (None: `flight_plan_of`)."""

    mission: Mission
    state: PlanState
    plan: Plan
    ev: Evaluation
    violations: int
    status: str
    nodes_developed: int = 0
    first_admissible_g: float = math.nan
    best_g: float = math.nan
    flight_plan: Callable[[LocalFrame, float], tuple[FlightPlan, tuple[int, ...]]] | None = None
    #: the scenario's external planner (None: the built-in search), which replans; and
    #: whether it made this plan (not so for a plan file's)
    external: LoadedPlanner | None = None
    by_external: bool = False
    #: the take-off the plan starts after (None: the flight starts airborne over the TOW)
    departure: Departure | None = None


def run_scenario(sc: Scenario, *, seed: int | None = None, out_dir: Path = Path("logs"),
                 settings: RunSettings | None = None,
                 progress: Callable[[float, float], None] | None = None) -> RunResult:
    """Plan, fly, compare and check one scenario; write its MCAP log to `out_dir`. `seed`
    None: the scenario's own (`Scenario.seed`), else 0. `progress(flown_s, planned_s)`, when
    given, is told every `bench.progress.PROGRESS_PERIOD_S` of simulated time how long the
    flight has flown against the initial plan's duration (s)."""
    seed = scenario_seed(sc, seed)
    sc = realise(sc, seed)  # the scenario's ranges drawn for this seed (none: unchanged)
    result = RunResult(scenario=sc.name, seed=seed, drawn=dict(sc.drawn))
    table = PerformanceTable(payload_kg=sc.payload_kg)
    perf = planning_performance(sc, table)  # the planner's model: in turbulence, its costs
    mission, state, departure = planning_start(sc, perf, table)
    external = load_planner(sc.planner_module, sc.path)  # None: the built-in search
    found = initial_plan(external, mission, state, perf, sc.algorithm,
                         budget_nodes=sc.budget_nodes)
    result.planner = found.planner
    plan = found.plan
    if plan is None:
        result.checks.extend(plan_checks(False, None))
        result.unfired_events = event_summaries(sc.events)  # nothing was flown
        return result
    ev = evaluate(mission, perf, state, plan)
    stats = found.stats
    initial = InitialPlan(mission, state, plan, ev, len(ev.violations), found.status,
                          stats.nodes_developed, stats.first_g, stats.best_g,
                          external=external, by_external=external is not None,
                          departure=departure)
    return fly_initial_plan(sc, initial, result, seed=seed, table=table, perf=perf,
                            out_dir=out_dir, settings=settings, progress=progress)


def fly_initial_plan(sc: Scenario, initial: InitialPlan, result: RunResult, *, seed: int,
                     table: PerformanceTable, perf: PerformanceModel,
                     out_dir: Path = Path("logs"), settings: RunSettings | None = None,
                     progress: Callable[[float, float], None] | None = None) -> RunResult:
    """Everything after "a plan exists", for `bench run` and `bench fly` alike: the plan's
    checks, the log, the world, the on-board system (replans by the bench's planner), the
    flight, the comparison with `initial.ev` and the checks; fills and returns `result`."""
    settings = settings or RunSettings()
    mission, state, plan, ev = initial.mission, initial.state, initial.plan, initial.ev
    result.checks.extend(plan_checks(True, initial.violations))
    result.path = list(plan.node_ids)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:  # a file, below a file, read-only: one line naming the folder
        raise LogWriteError(f"{out_dir}: cannot create the log folder: "
                            f"{exc.strerror or exc}") from None
    mcap_path = log_path(out_dir, sc.name, seed)  # a safe name inside out_dir
    metadata = {"scenario": {"path": sc.path, "toml": sc.text},
                "scenario_sources": dict(sc.sources),
                "versions": package_versions("jsbsim", "numpy", "scipy", "mcap", "foxglove-sdk",
                                             "male-bench"),
                # what the seed drew for the scenario's ranges (key -> JSON number; none: {})
                "drawn": {k: json.dumps(v) for k, v in sorted(sc.drawn)}}
    with RunLogWriter(mcap_path, scenario=sc.name, seed=seed, metadata=metadata) as log:
        frame = origin_frame(sc)
        recorder = Recorder(log, algorithm=sc.algorithm, frame=frame, aircraft=aircraft_card(
            table, mission, model="male", empty_kg=EMPTY_MASS_KG, payload_kg=sc.payload_kg,
            fuel_kg=sc.fuel_kg), track_period_s=1.0 / settings.track_hz)
        recorder.mission(0.0, "initial", mission)
        departure = initial.departure
        world = (_start_world(sc, seed, mission, plan, ev.leg_tas_mps[0], frame, table)
                 if departure is None else _runway_world(sc, seed, mission, departure, frame,
                                                         table))
        clock = MissionClock(world.ac.time_s)
        if initial.flight_plan is None:
            fp, leg_of = flight_plan_of(frame, mission, plan, ev,
                                        mission_start_sim_s=clock.t0_sim_s)
        else:
            fp, leg_of = initial.flight_plan(frame, clock.t0_sim_s)
        active = ActivePlan(0, "initial", mission, state, plan, ev, fp, clock.t0_sim_s, perf,
                            leg_of)
        external = initial.external
        recorder.plan(0.0, active, status=initial.status,
                      nodes_developed=initial.nodes_developed,
                      first_admissible_g=initial.first_admissible_g, best_g=initial.best_g,
                      planner=None if external is None or not initial.by_external
                      else external.name)
        if sc.zones:
            recorder.danger_zones(0.0, [(z.id, z.lat_deg, z.lon_deg, z.radius_m)
                                        for z in sc.zones])
        onboard = _onboard_system(sc, seed, table, perf, frame, clock, active, recorder,
                                  external)
        takeoff = None
        if departure is not None:
            flown = take_off(world, onboard, recorder, clock, runway=departure.runway,
                             vr_mps=departure.vr_mps, vy_mps=departure.vy_mps,
                             climb_out_agl_m=departure.climb_out_agl_m,
                             state_hz=settings.state_hz)
            takeoff = TakeoffRecord(departure.runway_id, departure.runway.length_m,
                                    plan.node_ids[0],
                                    departure.cost.time_s, departure.cost.fuel_kg, flown)
        timeline = Timeline(sc.events, frame)
        hook = None if progress is None else (lambda t: progress(t, ev.duration_s))
        record, realtime_factor = _fly(sc, settings, world, onboard, recorder, clock, timeline,
                                       max_time_s=ev.arrival_s[0]
                                       + settings.time_limit_factor * ev.duration_s
                                       + settings.time_limit_margin_s, progress=hook,
                                       takeoff=takeoff)
        result.fuel_gust_kg = world.gust_fuel_kg
        _alarm_delays(recorder.events, record)
        result.realtime_factor = realtime_factor
        result.events = recorder.events
        result.replans = [r.as_dict() for r in recorder.replans]
        result.unfired_events = timeline.unfired_events()
        result.path = list(onboard.active.plan.labels)
        if takeoff is not None:
            result.takeoff = takeoff_figures(takeoff, departure)
        if record.landings:
            result.landing = landing_figures(record.landings)
        if record.glide is not None:
            result.glide = glide_figures(record.glide, record.clock, bool(record.landings),
                                         sc.flight.landing)
        _judge(sc, record, recorder, result)
        log.add_metadata(MISSION_METADATA, result.mission_figures())
    result.mcap = str(log.path)  # the name the file got (NAME-2.mcap, ... if NAME.mcap exists)
    return result


def _start_world(sc: Scenario, seed: int, mission: Mission, plan: Plan, tas_mps: float,
                 frame: LocalFrame, table: PerformanceTable) -> World:
    """The aircraft trimmed over the take-off waypoint, heading for the plan's first leg, at
    the leg's TAS kept inside the level band at the start (a plan's TAS outside it, an external
    planner's or a file's, is the re-check's violation: flown and judged, never a failed
    trim)."""
    tow, nxt = (mission.node(nid).pos_m for nid in plan.node_ids[:2])
    w0 = next(w for w in sc.waypoints if w.id == plan.node_ids[0])
    lo, hi = table.tas_limits_mps(w0.alt_m, EMPTY_MASS_KG + sc.payload_kg + sc.fuel_kg)
    lo, hi = lo * (1 + START_TAS_MARGIN), hi * (1 - START_TAS_MARGIN)
    tas_mps = min(max(tas_mps, lo), hi) if math.isfinite(tas_mps) else lo
    return World.start(
        frame=frame, zones=mission.zones, lat_deg=w0.lat_deg, lon_deg=w0.lon_deg,
        alt_m=w0.alt_m, tas_mps=tas_mps,
        heading_rad=math.atan2(nxt[0] - tow[0], nxt[1] - tow[1]), fuel_kg=sc.fuel_kg,
        payload_kg=sc.payload_kg, wind_en_mps=wind_east_north_mps(sc), turbulence=sc.turbulence,
        seed=seed, table=table,
        settings=WorldSettings(turbulence_wind_20ft_mps=sc.turbulence_wind_20ft_mps,
                               floor_m=world_floor_m(sc)))


def world_floor_m(sc: Scenario) -> float:
    """The world's floor in flight (m MSL; the approach lowers it to the runway's): the
    default (no terrain model below it), or, for a whole flight, half the climb-out height
    above the highest runway in use, the ground the scenario knows (every waypoint is at least
    the climb-out height above it)."""
    fl = sc.flight
    if not (fl.takeoff or fl.landing):
        return WorldSettings.floor_m
    used = [w.id for w in sc.waypoints
            if (w.type == "TOW" and fl.takeoff) or (w.type == "LW" and fl.landing)]
    return max(sc.runway_of(i).elevation_m for i in used) + 0.5 * fl.climb_out_agl_m


def _runway_world(sc: Scenario, seed: int, mission: Mission, departure: Departure,
                  frame: LocalFrame, table: PerformanceTable) -> World:
    """The aircraft at rest at the start of the departure's runway, before brake release."""
    rw = departure.runway
    return World.on_runway(
        frame=frame, zones=mission.zones, lat_deg=rw.threshold_lat_deg,
        lon_deg=rw.threshold_lon_deg, elevation_m=rw.elevation_m, heading_rad=rw.heading_rad,
        fuel_kg=sc.fuel_kg, payload_kg=sc.payload_kg, wind_en_mps=wind_east_north_mps(sc),
        turbulence=sc.turbulence, seed=seed, table=table,
        settings=WorldSettings(turbulence_wind_20ft_mps=sc.turbulence_wind_20ft_mps,
                               floor_m=world_floor_m(sc)))


def takeoff_figures(to: TakeoffRecord, departure: Departure) -> dict:
    """The `takeoff` object of `bench run --json`: the ground roll and lift-off speed flown,
    the take-off's time and fuel planned and flown (run-up to climb-out), and how far from the
    planned climb-out point (the plan's TOW) the take-off ended (m)."""
    f = to.flown
    c = departure.cost
    return {"runway": to.runway_id, "ground_roll_m": f.ground_roll_m,
            "ground_roll_planned_m": c.ground_roll_m,
            "liftoff_kt": f.liftoff_tas_mps / MPS_PER_KT,
            "liftoff_planned_kt": c.liftoff_tas_mps / MPS_PER_KT,
            "vr_kt": departure.vr_mps / MPS_PER_KT, "vy_kt": departure.vy_mps / MPS_PER_KT,
            "time_planned_s": c.time_s, "time_flown_s": f.time_s,
            "fuel_planned_kg": c.fuel_kg, "fuel_flown_kg": f.fuel_kg,
            "liftoff_from_threshold_m": f.liftoff_along_m,
            "runway_length_m": to.runway_length_m,
            "climb_out_along_error_m": f.end_along_m - c.along_m,
            "climb_out_xtrack_m": f.end_xtrack_m,
            "centreline_max_m": f.max_xtrack_on_ground_m,
            "structure_contact": f.structure_contact,
            "phases": [{"phase": p, "time_s": t - f.start_sim_s} for p, t in f.phases]}


def landing_figures(attempts: tuple[ArrivalFlown, ...]) -> dict:
    """The `landing` object of `bench run --json`: the last attempt's touchdown (distance from
    the threshold, sink rate, centreline offset) and stop, its planned and flown time and fuel
    from the decision point, the approach flown, and every attempt's outcome."""
    a = attempts[-1]
    f, arr = a.landing, a.arrival
    return {
        "lw": arr.lw_id, "runway": arr.runway_id, "diverted_from": arr.diverted_from,
        "approach": arr.approach.kind, "orbit_sides": arr.approach.orbit_sides,
        "touchdown_from_threshold_m": f.touchdown_along_m,
        "touchdown_zone_m": list(arr.runway.touchdown_zone_m()),
        "sink_rate_mps": f.touchdown_sink_mps, "centreline_m": f.touchdown_xtrack_m,
        "rollout_centreline_max_m": f.max_rollout_xtrack_m,
        "touchdown_kt": f.touchdown_tas_mps / MPS_PER_KT, "vref_kt": arr.landing.vref_mps
        / MPS_PER_KT, "stop_from_threshold_m": f.stop_along_m,
        "stop_planned_from_threshold_m": arr.landing_cost.stop_along_m, "stopped": f.stopped,
        "stopped_on_runway": f.stopped_on_runway, "structure_contact": f.structure_contact,
        "crosswind_kt": arr.crosswind_mps / MPS_PER_KT,
        "headwind_kt": arr.headwind_mps / MPS_PER_KT,
        "time_planned_s": arr.time_s, "time_flown_s": f.end_sim_s - a.start_sim_s,
        "fuel_planned_kg": arr.fuel_kg, "fuel_flown_kg": a.fuel_start_kg - f.fuel_end_kg,
        "approach_time_planned_s": arr.approach_time_s,
        "approach_time_flown_s": a.faf_sim_s - a.start_sim_s,
        "approach_fuel_planned_kg": arr.approach_fuel_kg,
        "approach_fuel_flown_kg": a.fuel_start_kg - f.fuel_start_kg,
        "landing_time_planned_s": arr.landing_cost.time_s, "landing_time_flown_s": f.time_s,
        "landing_fuel_planned_kg": arr.landing_cost.fuel_kg, "landing_fuel_flown_kg": f.fuel_kg,
        "attempts": [{"runway": x.arrival.runway_id, "go_around": x.landing.go_around_reason,
                      "stopped": x.landing.stopped,
                      "phases": [p for p, _ in x.landing.phases]} for x in attempts]}


def glide_figures(g: GlideRecord, clock: MissionClock, landing_flown: bool,
                  landing_wanted: bool) -> dict:
    """The `glide` object of `bench run --json`: the field glided to, whether the on-board
    system predicted it within reach, the predicted and flown heights over it (m above its
    elevation; flown null when the glide never got abeam it), the predicted margin above the
    approach height, the straight glide's distance, the on-board verdict, how the glide ended
    and what followed: the dead-stick landing (the `landing` object), or why none was flown."""
    def height(alt_m: float | None) -> float | None:
        return None if alt_m is None else alt_m - g.field_elevation_m

    if g.finished:
        ended = (f"glided to {g.field_id}: over its field at "
                 f"{g.end_alt_m - g.field_elevation_m:.0f} m above it")
    else:
        ended = (f"the glide ended {g.end_distance_m / 1000.0:.1f} km from {g.field_id} at "
                 f"{g.end_alt_m:.0f} m MSL")
    if landing_flown:
        landing = "dead-stick: see the run's landing object"
    elif not landing_wanted:
        landing = None  # [flight] landing off: the run ends over the field
    elif g.finished:
        landing = ("not flown: the crosswind over the limit, or the pattern did not reach "
                   "the final (see the events)")
    else:
        landing = "not flown: the field was not reached"
    return {"field": g.field_id, "reachable": g.reachable,
            "predicted_arrival_height_m": height(g.predicted_arrival_alt_m),
            "flown_arrival_height_m": height(g.arrival_alt_m),
            "approach_height_m": g.approach_alt_m - g.field_elevation_m,
            "margin_m": g.margin_m, "distance_m": g.distance_m, "message": g.message,
            "decided_s": g.decided_s, "time_flown_s": g.end_sim_s - g.start_sim_s,
            "start_s": clock.mission_s(g.start_sim_s),
            "end_alt_m": g.end_alt_m, "end_distance_m": g.end_distance_m,
            "end_phase": g.end_phase, "finished": g.finished, "ended": ended,
            "landing": landing}


def _glide_record(flight: Flight, onboard: OnboardSystem) -> GlideRecord | None:
    """The glide as the evaluation sees it: the on-board decision and the flight's glide."""
    f: GlideFlown | None = flight.glide
    d = onboard.glide
    if f is None or d is None:
        return None
    o, fld = d.option, d.field
    return GlideRecord(
        field_id=o.field_id, reachable=d.reachable, message=d.message, decided_s=d.time_s,
        field_elevation_m=fld.elevation_m, approach_alt_m=o.plan.approach_alt_m,
        predicted_arrival_alt_m=o.arrival_alt_m, margin_m=o.margin_m, distance_m=o.distance_m,
        reach_m=o.reach_m, start_sim_s=f.start_sim_s, end_sim_s=f.end_sim_s,
        arrival_alt_m=f.arrival_alt_m, end_alt_m=f.end_alt_m, end_distance_m=f.end_distance_m,
        end_phase=f.end_phase, finished=f.finished)


@functools.cache
def feathered_polar() -> GlidePolar:
    """The engine-out polar the on-board glide plans with (propeller feathered, as the flight
    flies it), read once per process when an engine stop first needs it."""
    return GlidePolar(propeller="feathered")


def glide_fields_of(sc: Scenario, mission: Mission):
    """The engine-out glide's field of every LW of the mission (`bench.onboard.glide`): its
    runway's threshold when the scenario has one for it, else the LW at `[flight]
    field_elevation_m`; the approach height above it is `[flight] pattern_agl_m`."""
    lws = [(n.id, float(n.pos_m[0]), float(n.pos_m[1])) for n in mission.nodes
           if n.type is NodeType.LW]
    sources = {}
    for lw_id, _, _ in lws:
        rw = sc.runway_of(lw_id)
        if rw is not None:
            sources[lw_id] = FieldSource(lw_id, (rw.east_m, rw.north_m), rw.elevation_m)
    return landing_fields(lws, sources, field_elevation_m=sc.flight.field_elevation_m,
                          approach_height_m=sc.flight.pattern_agl_m)


def _onboard_system(sc: Scenario, seed: int, table: PerformanceTable, perf: PerformanceModel,
                    frame: LocalFrame, clock: MissionClock, initial: ActivePlan,
                    recorder: Recorder, external: LoadedPlanner | None = None) -> OnboardSystem:
    """The on-board system with the initial plan accepted by the supervisor: `table` is the
    aircraft's calm performance (guidance's envelope, awareness' healthy engine), `perf` what
    the planner is given (`planning_performance`)."""
    supervisor = Supervisor(on_change=recorder.supervisor)
    supervisor.start(0.0)
    supervisor.plan_ready(0.0)
    return OnboardSystem(
        initial=initial, table=table, planning=perf, frame=frame, clock=clock,
        awareness=Awareness(table, seed=seed, fuel_kg0=initial.state.fuel_kg),
        supervisor=supervisor,
        recorder=recorder, settings=ReplanSettings(
            algorithm=sc.algorithm, budget_nodes=sc.budget_nodes,
            close_budget_nodes=sc.close_budget_nodes, replan_latency_s=sc.replan_latency_s,
            close_latency_s=sc.close_latency_s, planner=external),
        glide_fields=glide_fields_of(sc, initial.mission),
        glide_model=feathered_polar, wind_en_mps=wind_east_north_mps(sc))


def _fly(sc: Scenario, settings: RunSettings, world: World, onboard: OnboardSystem,
         recorder: Recorder, clock: MissionClock, timeline: Timeline, *,
         max_time_s: float, progress: Callable[[float], None] | None = None,
         takeoff: TakeoffRecord | None = None) -> tuple[FlightRecord, float]:
    """Fly to the end; the flight record and the loop's realtime factor."""
    logged_state, t0_sim_s = world.ac.logged_state, clock.t0_sim_s

    def observe(s: GuidanceInput, sp: Setpoints) -> None:
        recorder.state(s.time_s - t0_sim_s, s, logged_state(), sp, flight.waypoints)

    loop = FlightLoop(world.ac, guidance_hz=settings.guidance_hz, observer=observe,
                      observe_hz=settings.state_hz, progress=progress,
                      progress_period_s=PROGRESS_PERIOD_S)
    wind = wind_east_north_mps(sc)
    arrive = None
    if sc.flight.landing:
        lw_ids = tuple(n.id for n in onboard.active.mission.nodes if n.type is NodeType.LW)
        landing_table = LandingTable()

        def arrive(lw_id: str, **at) -> Arrival:
            try:
                return plan_arrival(sc, lw_id, lw_ids, table=onboard.table,
                                    landing_table=landing_table, **at)
            except (PerformanceTableError, ValueError) as exc:  # a wind event made it so
                raise ArrivalImpossible(str(exc)) from None

    flight = Flight(world=world, onboard=onboard, timeline=timeline,
                    recorder=recorder, loop=loop, clock=clock, envelope=onboard.table,
                    plan_arrival=arrive, wind_en_mps=wind, state_hz=settings.state_hz)
    end = flight.fly(max_time_s=max_time_s)
    record = FlightRecord(
        clock=clock, samples=tuple(loop.samples), arrivals=tuple(loop.arrivals),
        plans=tuple(onboard.plans), finished=end is FlightEnd.FINISHED,
        end_sim_s=loop.time_s, exposure=world.exposure,
        exposure_trace=tuple(world.exposure_trace), failures=tuple(world.failures),
        alarm_times_s=tuple(onboard.alarm_times_s),
        replans=tuple(recorder.replans), fallback_unsafe=onboard.fallback_unsafe,
        takeoff=takeoff, landings=tuple(flight.arrivals),
        glide=_glide_record(flight, onboard))
    return record, loop.realtime_factor


def _alarm_delays(events: list[dict], record: FlightRecord) -> None:
    """Each alarm event says how long after its onset it detected a failure (the evaluation's
    rule: a failure is detected by the first alarm at or after its onset); null for an alarm
    that detected none."""
    detected = {i: d for _, d, i in detection_delays_s(record.failures, record.alarm_times_s)
                if i is not None}
    alarms = [e for e in events if e["type"] == "alarm"]
    for i, e in enumerate(alarms):
        e["detection_delay_s"] = detected.get(i)


def _judge(sc: Scenario, record: FlightRecord, recorder: Recorder, result: RunResult) -> None:
    flown = judge_flight(record, window_tol_s=sc.checks.window_tol_s,
                         supervised=bool(sc.events))
    for k, (end_s, row) in enumerate(flown.legs):
        result.legs.append(row)
        recorder.comparison(end_s, k, row)
    m, out = flown.measures, flown.outcome
    result.fuel_planned_kg, result.fuel_flown_kg = m.fuel_planned_kg, m.fuel_flown_kg
    result.duration_planned_s, result.duration_flown_s = m.duration_planned_s, m.duration_flown_s
    result.profit_planned, result.profit_achieved = out.profit_planned, out.profit_achieved
    result.expected_profit_achieved = out.expected_profit_achieved
    result.survival_planned, result.survival_flown = out.survival_planned, out.survival_flown
    result.checks.extend(flight_checks(m, reserve_kg=sc.reserve_kg, checks=sc.checks,
                                       expect=sc.expect))
    t_end = m.duration_flown_s
    for c in result.checks:
        recorder.check(t_end, c.as_dict())


def fly_plan(sc: Scenario, plan_path: Path, *, seed: int | None = None,
             out_dir: Path = Path("logs"), settings: RunSettings | None = None,
             progress: Callable[[float, float], None] | None = None
             ) -> tuple[RunResult, BoundPlan]:
    """`bench fly`: fly the plan in `plan_path` (any format `bench.planfile` reads) in the
    scenario's world and check its claims as `run_scenario` checks the planner's plan (the
    flight compared with the file's fuel and time claims, or with the bench's pricing of the
    plan when it makes none); events still happen, and replans use the scenario's planner
    (the built-in one, or its `[planner] module`)."""
    pf = load_plan_file(plan_path)
    seed = scenario_seed(sc, seed)
    sc = realise(sc, seed)  # the scenario's ranges drawn for this seed (none: unchanged)
    result = RunResult(scenario=sc.name, seed=seed, drawn=dict(sc.drawn))
    table = PerformanceTable(payload_kg=sc.payload_kg)
    perf = planning_performance(sc, table)
    mission, state, departure = planning_start(sc, perf, table)
    bound = bind_plan(pf, sc, mission, perf, state)
    result.planner = PLAN_FILE
    initial = InitialPlan(bound.mission, state, bound.plan, bound.claimed,
                          len(bound.violations), "file", flight_plan=bound.flight_plan,
                          external=load_planner(sc.planner_module, sc.path),
                          departure=departure)
    return fly_initial_plan(sc, initial, result, seed=seed, table=table, perf=perf,
                            out_dir=out_dir, settings=settings, progress=progress), bound
