"""Scenario files (`scenarios/*.toml`): one loader that validates everything at the boundary
and returns plain frozen data. Errors name the file, the key path and the reason."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

from aircraft.units import MPS_PER_KT
from bench.errors import ScenarioError
from bench.scenario.events import parse_events
from bench.scenario.extends import resolve
from bench.scenario.limits import (
    AIRCRAFT_EMPTY_MASS_KG,
    CALIBRATED_WIND_20FT_MPS,
    LOW_TURBULENCE_ALT_M,
    MAX_BUDGET_NODES,
    MAX_DETECTION_DELAY_S,
    MAX_EXPOSURE_ABS_TOL,
    MAX_LATENCY_S,
    MAX_RANGE_FROM_ORIGIN_KM,
    MAX_REL_TOL,
    MAX_REPLANS,
    MAX_WIND_20FT_KT,
    MAX_WINDOW_TOL_S,
    MAX_ZONE_RADIUS_KM,
    MIN_MASS_KG,
    MTOW_KG,
    NAME_PATTERN,
    TURBULENCE_LEVELS,
    WIND_20FT_TOL_KT,
    great_circle_m,
)
from bench.scenario.mission import origin_frame_at
from bench.scenario.positions import enu_to_lat_lon
from bench.scenario.runways import (
    added_waypoints,
    check_heights,
    parse_flight,
    parse_runways,
    read_runway_ref,
    resolve_runways,
)
from bench.scenario.spec import (
    NODE_TYPES,
    Checks,
    DangerZoneSpec,
    Expectations,
    ObjectiveSpec,
    Scenario,
    StationSpec,
    SubsetSpec,
    WaypointSpec,
)
from bench.scenario.stations import parse_stations, station_flag
from bench.scenario.toml_table import (
    LATITUDE,
    LONGITUDE,
    NON_NEGATIVE,
    POSITIVE,
    Rule,
    Table,
    array,
)
from planner.strategy import parse_strategy

_CHECK_RULES: dict[str, Rule] = {
    "fuel_rel_tol": (lambda v: 0 < v <= MAX_REL_TOL, f"outside (0, {MAX_REL_TOL:g}]"),
    "time_rel_tol": (lambda v: 0 < v <= MAX_REL_TOL, f"outside (0, {MAX_REL_TOL:g}]"),
    "window_tol_s": (lambda v: 0 < v <= MAX_WINDOW_TOL_S, f"outside (0, {MAX_WINDOW_TOL_S:g}] s"),
    "exposure_rel_tol": (lambda v: 0 < v <= MAX_REL_TOL, f"outside (0, {MAX_REL_TOL:g}]"),
    "exposure_abs_tol": (lambda v: 0 < v <= MAX_EXPOSURE_ABS_TOL,
                         f"outside (0, {MAX_EXPOSURE_ABS_TOL:g}] (hazard integral)"),
}
"""The range of each `[checks]` tolerance (limits in bench.scenario.limits)."""
PLANNER_MODULE = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*:[A-Za-z_]\w*")
"""An external planner's name: a dotted module path, a colon, a function name."""
_REPLANS: Rule = (lambda v: 0 <= v <= MAX_REPLANS, f"outside 0..{MAX_REPLANS}")
_ZONE_RADIUS: Rule = (lambda v: 0 < v <= MAX_ZONE_RADIUS_KM,
                      f"outside (0, {MAX_ZONE_RADIUS_KM:g}] km (air-defence envelopes; the "
                      "flat mission frame)")
_KM_FROM_ORIGIN: Rule = (lambda v: abs(v) <= MAX_RANGE_FROM_ORIGIN_KM,
                         f"outside -{MAX_RANGE_FROM_ORIGIN_KM:g}..{MAX_RANGE_FROM_ORIGIN_KM:g} km "
                         "(the mission's flat ENU frame)")
TOP_KEYS = ("name", "description", "seed", "origin", "aircraft", "environment", "costs",
            "planner", "checks", "stations", "waypoints", "subsets", "objectives",
            "danger_zones", "events", "runways", "flight")
"""The keys of a scenario's top level (`extends` is read and removed by `extends.resolve`)."""
_SECTION_KEYS = {
    "origin": ("lat_deg", "lon_deg"),
    "aircraft": ("fuel_kg", "payload_kg", "reserve_kg"),
    "environment": ("wind_from_deg", "wind_kt", "turbulence", "turbulence_wind_20ft_kt"),
    "costs": ("price", "fuel_per_kg", "time_per_s"),
    "planner": ("algorithm", "budget_nodes", "close_budget_nodes", "replan_latency_s",
                "close_latency_s", "module"),
    "checks": (*Checks.__dataclass_fields__, *Expectations.__dataclass_fields__),
}
"""The keys of each plain table; those of `[origin]` and `[aircraft]` are all required."""


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file and its `extends` chain; raises ScenarioError (exit
    code 2) on any problem, naming the file in which the offending key is written."""
    resolved = resolve(path)
    try:
        return _build(str(path), resolved.doc, resolved.sources)
    except ScenarioError as exc:
        located = resolved.locate(exc)
        if located is exc:
            raise
        raise located from None


def _build(p: str, raw: dict[str, Any], sources: tuple[tuple[str, str], ...]) -> Scenario:
    """Validate the merged document `raw` of file `p` into a Scenario, section by section in
    the order errors are reported."""
    top = Table(p, "", raw)
    top.expect(TOP_KEYS, required=("name", "origin", "aircraft"))
    head = {"name": top.get("name", str, check=NAME_PATTERN.fullmatch,
                            why="a name is 1-100 letters, digits, '-', '_', '.', not starting "
                            "with '.' (it names the log file)"),
            "description": top.get("description", str, default=""),
            "seed": top.get("seed", int, default=None, check=lambda v: v >= 0,
                            why="a seed is an integer >= 0")}
    fields = {**head, **_origin(p, top), **_aircraft(p, top), **_environment(p, top),
              **_costs(p, top), **_planner(p, top), **_checks(p, top)}
    origin = (fields["origin_lat_deg"], fields["origin_lon_deg"])
    frame = origin_frame_at(*origin)

    def position(t: Table) -> tuple[float, float]:
        return read_position(t, lambda e_m, n_m: enu_to_lat_lon(frame, e_m, n_m))

    stations = parse_stations(array(p, top, "stations"), position)
    _check_unique(p, "stations", [s.id for s in stations])
    _check_range(p, "stations", origin, [(s.lat_deg, s.lon_deg) for s in stations])
    flight = parse_flight(p, top)
    runways = parse_runways(p, array(p, top, "runways"), position, frame)
    _check_range(p, "runways", origin, [(r.lat_deg, r.lon_deg) for r in runways])
    waypoints, runway_refs = _waypoints(p, top, position, stations)
    _check_range(p, "waypoints", origin, [(w.lat_deg, w.lon_deg) for w in waypoints])
    ids = [w.id for w in waypoints]
    subsets = _subsets(p, top, ids)
    subset_ids = {s.id for s in subsets}
    objectives = _objectives(p, top, waypoints, subsets)
    zones = _zones(p, top, position)
    _check_range(p, "danger_zones", origin, [(z.lat_deg, z.lon_deg) for z in zones])
    events = parse_events(p, array(p, top, "events"), waypoint_ids=set(ids),
                          subset_ids=subset_ids, lat=LATITUDE, lon=LONGITUDE,
                          near=lambda lat, lon: _range_error(origin, lat, lon),
                          objective_ids=frozenset(o.id for o in objectives),
                          position=position, stations=tuple(stations))
    top.done()
    _check_partition(p, waypoints, subsets)
    _check_low_turbulence(p, fields, waypoints, events)
    all_runways, waypoint_runways = resolve_runways(p, waypoints, runway_refs, subsets, runways,
                                                    flight, frame)
    check_heights(p, waypoints, added_waypoints(events), all_runways, waypoint_runways, flight)
    return Scenario(path=p, **fields, waypoints=tuple(waypoints), subsets=tuple(subsets),
                    objectives=tuple(objectives), zones=tuple(zones), events=events,
                    text=sources[-1][1], sources=sources, stations=tuple(stations),
                    runways=all_runways, waypoint_runways=waypoint_runways, flight=flight)


def _origin(p: str, top: Table) -> dict[str, Any]:
    origin = Table(p, "origin", top.get("origin", dict))
    origin.expect(_SECTION_KEYS["origin"], required=_SECTION_KEYS["origin"])
    out = {"origin_lat_deg": origin.get("lat_deg", float, check=LATITUDE[0], why=LATITUDE[1]),
           "origin_lon_deg": origin.get("lon_deg", float, check=LONGITUDE[0],
                                        why=LONGITUDE[1])}
    origin.done()
    return out


def _aircraft(p: str, top: Table) -> dict[str, Any]:
    air = Table(p, "aircraft", top.get("aircraft", dict))
    air.expect(_SECTION_KEYS["aircraft"], required=_SECTION_KEYS["aircraft"])
    fuel = air.get("fuel_kg", float, check=lambda v: 0 < v <= 300, why="outside 0..300 kg")
    payload = air.get("payload_kg", float, check=lambda v: 0 <= v <= 400, why="outside 0..400 kg")
    reserve = air.get("reserve_kg", float, check=NON_NEGATIVE[0], why=NON_NEGATIVE[1])
    air.done()
    if reserve >= fuel:
        raise ScenarioError(p, "aircraft.reserve_kg", f"{reserve} kg is not below fuel_kg {fuel}")
    total = AIRCRAFT_EMPTY_MASS_KG + payload + fuel
    if total > MTOW_KG:
        raise ScenarioError(p, "aircraft", f"total mass {total:g} kg (empty "
                            f"{AIRCRAFT_EMPTY_MASS_KG:g} + payload {payload:g} + fuel {fuel:g}) "
                            f"is above MTOW {MTOW_KG:g} kg (the performance table's top mass)")
    lightest = AIRCRAFT_EMPTY_MASS_KG + payload + reserve
    if lightest < MIN_MASS_KG:
        raise ScenarioError(p, "aircraft", f"lightest mass flown {lightest:g} kg (empty "
                            f"{AIRCRAFT_EMPTY_MASS_KG:g} + payload {payload:g} + reserve "
                            f"{reserve:g}) is below the performance table's lowest mass "
                            f"{MIN_MASS_KG:g} kg")
    return {"fuel_kg": fuel, "payload_kg": payload, "reserve_kg": reserve}


def _environment(p: str, top: Table) -> dict[str, Any]:
    env = Table(p, "environment", top.get("environment", dict, default={}))
    env.expect(_SECTION_KEYS["environment"])
    wind_from = env.number_or_range("wind_from_deg", default=0.0,
                                    draw_key="environment.wind_from_deg")
    wind_mps = env.number_or_range("wind_kt", default=0.0, check=lambda v: 0 <= v < 60,
                                   why="outside 0..60 kt", draw_key="environment.wind_kt",
                                   si_per_unit=MPS_PER_KT)
    turbulence = _turbulence(p, env)
    wind_20ft_mps = _wind_20ft_mps(p, env)
    env.done()
    return {"wind_from_deg": wind_from, "wind_mps": wind_mps, "turbulence": turbulence,
            "turbulence_wind_20ft_mps": wind_20ft_mps}


def _turbulence(p: str, env: Table) -> int:
    """`turbulence`: a named level (light, moderate, severe) or JSBSim's milspec index 0..7."""
    value = env.get("turbulence", (int, str), default=0)
    if isinstance(value, str):
        if value not in TURBULENCE_LEVELS:
            raise ScenarioError(p, "environment.turbulence", f"{value!r}: not one of "
                                f"{', '.join(TURBULENCE_LEVELS)} (or JSBSim's milspec index "
                                "0..7)")
        return TURBULENCE_LEVELS[value]
    if not 0 <= value <= 7:
        raise ScenarioError(p, "environment.turbulence", f"{value!r}: MIL-spec severity "
                            "outside 0..7")
    return value


def _wind_20ft_mps(p: str, env: Table) -> float:
    """`turbulence_wind_20ft_kt`, m/s (default: the calibrated one,
    CALIBRATED_WIND_20FT_MPS[0]; a value within WIND_20FT_TOL_KT of a calibrated one is it)."""
    default_kt = CALIBRATED_WIND_20FT_MPS[0] / MPS_PER_KT
    kt = env.get("turbulence_wind_20ft_kt", float, default=default_kt,
                 check=lambda v: 0 <= v <= MAX_WIND_20FT_KT,
                 why=f"outside 0..{MAX_WIND_20FT_KT:g} kt (MIL-F-8785C's low-altitude figure)")
    for mps in CALIBRATED_WIND_20FT_MPS:
        if abs(kt - mps / MPS_PER_KT) <= WIND_20FT_TOL_KT:
            return mps
    return kt * MPS_PER_KT


def _check_low_turbulence(p: str, fields: dict[str, Any], waypoints: list[WaypointSpec],
                          events: tuple) -> None:
    """An uncalibrated 20-ft wind only where it changes nothing the planner prices: with
    turbulence on, no waypoint (the scenario's, or one an event adds) below 2,000 ft, where
    MIL-F-8785C scales turbulence by that wind."""
    wind = fields["turbulence_wind_20ft_mps"]
    if fields["turbulence"] == 0 or wind in CALIBRATED_WIND_20FT_MPS:
        return
    added = [w for e in events for w in (*getattr(e, "entry", ()), *getattr(e, "exit", ()))]
    low = [(w.id, w.alt_m) for w in (*waypoints, *added) if w.alt_m < LOW_TURBULENCE_ALT_M]
    if low:
        have = ", ".join(f"{m / MPS_PER_KT:.2f} kt ({m:g} m/s)" for m in CALIBRATED_WIND_20FT_MPS)
        raise ScenarioError(p, "environment.turbulence_wind_20ft_kt",
                            f"{wind / MPS_PER_KT:g} kt with waypoint {low[0][0]!r} at "
                            f"{low[0][1]:g} m, below 2,000 ft ({LOW_TURBULENCE_ALT_M:g} m) "
                            "where MIL-F-8785C scales turbulence by the 20-ft wind: the "
                            "planner's turbulence costs (`bench calibrate --turbulence`) were "
                            f"measured at a 20-ft wind of {have} only")


def _costs(p: str, top: Table) -> dict[str, Any]:
    costs = Table(p, "costs", top.get("costs", dict, default={}))
    costs.expect(_SECTION_KEYS["costs"])
    out = {"price": costs.get("price", float, default=1.0e6, check=POSITIVE[0],
                              why=POSITIVE[1]),
           "fuel_cost_per_kg": costs.get("fuel_per_kg", float, default=10.0,
                                         check=NON_NEGATIVE[0], why=NON_NEGATIVE[1]),
           "time_cost_per_s": costs.get("time_per_s", float, default=1.0,
                                        check=NON_NEGATIVE[0], why=NON_NEGATIVE[1])}
    costs.done()
    return out


def _planner(p: str, top: Table) -> dict[str, Any]:
    plan = Table(p, "planner", top.get("planner", dict, default={}))
    plan.expect(_SECTION_KEYS["planner"])
    budget = (lambda v: 1 <= v <= MAX_BUDGET_NODES, f"outside 1..{MAX_BUDGET_NODES} nodes")
    latency = (lambda v: 0 <= v <= MAX_LATENCY_S, f"outside 0..{MAX_LATENCY_S:.0f} s")
    out = {"algorithm": _algorithm(p, plan),
           "budget_nodes": plan.get("budget_nodes", int, default=2000, check=budget[0],
                                    why=budget[1]),
           "close_budget_nodes": plan.get("close_budget_nodes", int, default=40,
                                          check=budget[0], why=budget[1]),
           "replan_latency_s": plan.get("replan_latency_s", float, default=20.0,
                                        check=latency[0], why=latency[1]),
           "close_latency_s": plan.get("close_latency_s", float, default=2.0,
                                       check=latency[0], why=latency[1]),
           "planner_module": plan.get("module", str, default=None,
                                      check=PLANNER_MODULE.fullmatch,
                                      why='expected "package.module:function"')}
    plan.done()
    return out


def _checks(p: str, top: Table) -> dict[str, Any]:
    chk = Table(p, "checks", top.get("checks", dict, default={}))
    chk.expect(_SECTION_KEYS["checks"])
    defaults = Checks()
    checks = Checks(**{k: chk.get(k, float, default=getattr(defaults, k),
                                  check=_CHECK_RULES[k][0], why=_CHECK_RULES[k][1])
                       for k in defaults.__dataclass_fields__})
    exp_d = Expectations()
    expect = Expectations(
        replans_min=chk.get("replans_min", int, default=exp_d.replans_min,
                            check=_REPLANS[0], why=_REPLANS[1]),
        replans_max=chk.get("replans_max", int, default=exp_d.replans_max,
                            check=_REPLANS[0], why=_REPLANS[1]),
        detection_delay_max_s=chk.get("detection_delay_max_s", float,
                                      default=exp_d.detection_delay_max_s,
                                      check=lambda v: 0 < v <= MAX_DETECTION_DELAY_S,
                                      why=f"outside (0, {MAX_DETECTION_DELAY_S:g}] s"),
        glide_reachable=chk.get("glide_reachable", bool, default=None))
    if expect.replans_max < expect.replans_min:
        raise ScenarioError(p, "checks.replans_max", f"{expect.replans_max} is below "
                            f"replans_min {expect.replans_min}")
    chk.done()
    return {"checks": checks, "expect": expect}


def _waypoints(p: str, top: Table, position: Callable[[Table], tuple[float, float]],
               stations: list[StationSpec]) -> tuple[list[WaypointSpec], dict[str, str]]:
    """The waypoints, and waypoint id -> the runway it names (`runway`, a TOW's or an LW's)."""
    waypoints = []
    refs: dict[str, str] = {}
    for t in array(p, top, "waypoints"):
        t.expect(("id", "type", "alt_m", "window_s", "in_station_range", "runway"),
                 required=("id", "type", "alt_m"), position=True)
        wid = t.get("id", str)
        wtype = t.get("type", str, check=lambda v: v in NODE_TYPES,
                      why=f"not one of {', '.join(NODE_TYPES)}")
        lat, lon = position(t)
        alt = t.get("alt_m", float, check=lambda v: 100 <= v <= 8000,
                    why="outside 100..8000 m (the performance table's range)")
        window = t.window("window_s")
        flag = station_flag(p, t.where, wid, wtype, lat, lon,
                            t.get("in_station_range", bool, default=None), stations)
        ref = read_runway_ref(t, wtype)
        if ref is not None:
            refs[wid] = ref
        waypoints.append(WaypointSpec(id=wid, type=wtype, lat_deg=lat, lon_deg=lon, alt_m=alt,
                                      window_s=window, in_station_range=flag))
        t.done()
    _check_unique(p, "waypoints", [w.id for w in waypoints])
    return waypoints, refs


def _subsets(p: str, top: Table, ids: list[str]) -> list[SubsetSpec]:
    subsets = []
    for t in array(p, top, "subsets"):
        keys = ("id", "nodes", "disjunctive", "successors")
        t.expect(keys, required=keys)
        subsets.append(SubsetSpec(id=t.get("id", str), nodes=t.strings("nodes"),
                                  disjunctive=t.get("disjunctive", bool),
                                  successors=t.strings("successors")))
        if not subsets[-1].nodes:
            raise ScenarioError(p, f"{t.where}.nodes", "empty: a subset holds at least one "
                                "waypoint")
        t.done()
    _check_unique(p, "subsets", [s.id for s in subsets])
    subset_ids = {s.id for s in subsets}
    for i, s in enumerate(subsets):
        for n in s.nodes:
            if n not in ids:
                raise ScenarioError(p, f"subsets[{i}].nodes", f"{n!r} names no waypoint")
        for succ in s.successors:
            if succ not in subset_ids:
                raise ScenarioError(p, f"subsets[{i}].successors", f"{succ!r} names no subset")
    return subsets


def _objectives(p: str, top: Table, waypoints: list[WaypointSpec],
                subsets: list[SubsetSpec]) -> list[ObjectiveSpec]:
    types = {w.id: w.type for w in waypoints}
    by_id = {s.id: s for s in subsets}
    objectives = []
    for t in array(p, top, "objectives"):
        t.expect(("id", "profit", "entry", "exit", "window_s"),
                 required=("id", "profit", "entry", "exit"))
        o = ObjectiveSpec(id=t.get("id", str), profit=t.get("profit", float, check=POSITIVE[0],
                                                             why=POSITIVE[1]),
                          entry=t.get("entry", str), exit=t.get("exit", str),
                          window_s=t.window("window_s"))
        for key in ("entry", "exit"):
            if getattr(o, key) not in by_id:
                raise ScenarioError(p, f"{t.where}.{key}", f"{getattr(o, key)!r} names no subset")
        if o.exit == o.entry:
            raise ScenarioError(p, f"{t.where}.exit", f"{o.exit!r} is also the entry subset")
        for key, want in (("entry", "ENO"), ("exit", "EXO")):
            sub = by_id[getattr(o, key)]
            wrong = [n for n in sub.nodes if types[n] != want]
            if wrong:
                raise ScenarioError(p, f"{t.where}.{key}", f"subset {sub.id!r} holds "
                                    f"{wrong[0]!r} ({types[wrong[0]]}): an objective's {key} "
                                    f"subset holds only {want} waypoints")
        if o.exit not in by_id[o.entry].successors:
            raise ScenarioError(p, f"{t.where}.exit", f"{o.exit!r} is not a successor of the "
                                f"entry subset {o.entry!r}")
        objectives.append(o)
        t.done()
    _check_unique(p, "objectives", [o.id for o in objectives])
    return objectives


def _zones(p: str, top: Table,
           position: Callable[[Table], tuple[float, float]]) -> list[DangerZoneSpec]:
    zones = []
    for t in array(p, top, "danger_zones"):
        t.expect(("id", "radius_km", "kill_rate_per_h"),
                 required=("id", "radius_km", "kill_rate_per_h"), position=True)
        zid = t.get("id", str)
        lat, lon = position(t)
        zones.append(DangerZoneSpec(
            id=zid, lat_deg=lat, lon_deg=lon,
            radius_m=1e3 * t.get("radius_km", float, check=_ZONE_RADIUS[0], why=_ZONE_RADIUS[1]),
            kill_rate_per_s=t.get("kill_rate_per_h", float, check=NON_NEGATIVE[0],
                                  why=NON_NEGATIVE[1]) / 3600.0))
        t.done()
    _check_unique(p, "danger_zones", [z.id for z in zones])
    return zones


def read_position(t: Table, from_enu: Callable[[float, float], tuple[float, float]]
                  ) -> tuple[float, float]:
    """A table's position, (lat_deg, lon_deg): `lat_deg` / `lon_deg`, or `east_km` /
    `north_km` from the origin (turned by `from_enu(east_m, north_m)`); exactly one pair."""
    deg = [k for k in ("lat_deg", "lon_deg") if k in t.data]
    km = [k for k in ("east_km", "north_km") if k in t.data]
    if deg and km:
        raise ScenarioError(t.path, t._key(km[0]), f"a position is lat_deg / lon_deg or "
                            f"east_km / north_km, not both ({deg[0]} is given too)")
    if km:
        east = t.get("east_km", float, check=_KM_FROM_ORIGIN[0], why=_KM_FROM_ORIGIN[1])
        north = t.get("north_km", float, check=_KM_FROM_ORIGIN[0], why=_KM_FROM_ORIGIN[1])
        return from_enu(1e3 * east, 1e3 * north)
    if not deg:
        raise ScenarioError(t.path, t._key("lat_deg"), "missing (a position is lat_deg / "
                            "lon_deg, or east_km / north_km from [origin])")
    return (t.get("lat_deg", float, check=LATITUDE[0], why=LATITUDE[1]),
            t.get("lon_deg", float, check=LONGITUDE[0], why=LONGITUDE[1]))


def _algorithm(p: str, plan: Table) -> str:
    """The variant name, parsed by the planner's own parser (`planner.strategy`)."""
    name = plan.get("algorithm", str, default="FH2E1R4")
    try:
        parse_strategy(name)
    except ValueError as exc:
        raise ScenarioError(p, "planner.algorithm", str(exc)) from None
    return name


def _check_unique(p: str, key: str, ids: list[str]) -> None:
    """No id given twice in the array of tables `key`: the first repeat is named."""
    seen: set[str] = set()
    for i, eid in enumerate(ids):
        if eid in seen:
            raise ScenarioError(p, f"{key}[{i}].id", f"duplicate id {eid!r}")
        seen.add(eid)


def _range_error(origin: tuple[float, float], lat_deg: float, lon_deg: float) -> str | None:
    """Why a position is too far from the origin (None if it is not)."""
    d_km = great_circle_m(*origin, lat_deg, lon_deg) / 1e3
    if d_km <= MAX_RANGE_FROM_ORIGIN_KM:
        return None
    return (f"{d_km:.0f} km from the origin, beyond {MAX_RANGE_FROM_ORIGIN_KM:.0f} km (the "
            "mission's flat ENU frame)")


def _check_range(p: str, key: str, origin: tuple[float, float],
                 positions: list[tuple[float, float]]) -> None:
    """Every position of the array `key` within MAX_RANGE_FROM_ORIGIN_KM of the origin."""
    for i, (lat, lon) in enumerate(positions):
        why = _range_error(origin, lat, lon)
        if why is not None:
            raise ScenarioError(p, f"{key}[{i}]", why)


def _check_partition(p: str, waypoints: list[WaypointSpec], subsets: list[SubsetSpec]) -> None:
    """A take-off and a landing waypoint exist, and every waypoint is in exactly one subset."""
    if not any(w.type == "TOW" for w in waypoints):
        raise ScenarioError(p, "waypoints", "no TOW (take-off) waypoint")
    if not any(w.type == "LW" for w in waypoints):
        raise ScenarioError(p, "waypoints", "no LW (landing) waypoint")
    covered = [n for s in subsets for n in s.nodes]
    for i, w in enumerate(waypoints):
        if covered.count(w.id) != 1:
            raise ScenarioError(p, f"waypoints[{i}].id",
                                f"{w.id!r} must belong to exactly one subset "
                                f"(found in {covered.count(w.id)})")
