"""Scenario files (`scenarios/*.toml`): one loader that validates everything at the boundary
and returns plain frozen data. Errors name the file, the key path and the reason."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from aircraft.units import MPS_PER_KT
from bench.errors import ScenarioError
from bench.scenario.events import parse_events
from bench.scenario.extends import resolve
from bench.scenario.spec import (
    NODE_TYPES,
    Checks,
    DangerZoneSpec,
    Expectations,
    ObjectiveSpec,
    Scenario,
    SubsetSpec,
    WaypointSpec,
)
from bench.scenario.toml_table import LATITUDE, LONGITUDE, NON_NEGATIVE, POSITIVE, Table, array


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
    head = {"name": top.get("name", str), "description": top.get("description", str, default="")}
    fields = {**head, **_origin(p, top), **_aircraft(p, top), **_environment(p, top),
              **_costs(p, top), **_planner(p, top), **_checks(p, top)}
    waypoints = _waypoints(p, top)
    ids = [w.id for w in waypoints]
    subsets = _subsets(p, top, ids)
    subset_ids = {s.id for s in subsets}
    objectives = _objectives(p, top, subset_ids)
    zones = _zones(p, top)
    events = parse_events(p, array(p, top, "events"), waypoint_ids=set(ids),
                          subset_ids=subset_ids, lat=LATITUDE, lon=LONGITUDE)
    top.done()
    _check_partition(p, waypoints, subsets)
    return Scenario(path=p, **fields, waypoints=tuple(waypoints), subsets=tuple(subsets),
                    objectives=tuple(objectives), zones=tuple(zones), events=events,
                    text=sources[-1][1], sources=sources)


def _origin(p: str, top: Table) -> dict[str, Any]:
    origin = Table(p, "origin", top.get("origin", dict))
    out = {"origin_lat_deg": origin.get("lat_deg", float, check=LATITUDE[0], why=LATITUDE[1]),
           "origin_lon_deg": origin.get("lon_deg", float, check=LONGITUDE[0],
                                        why=LONGITUDE[1])}
    origin.done()
    return out


def _aircraft(p: str, top: Table) -> dict[str, Any]:
    air = Table(p, "aircraft", top.get("aircraft", dict))
    fuel = air.get("fuel_kg", float, check=lambda v: 0 < v <= 300, why="outside 0..300 kg")
    payload = air.get("payload_kg", float, check=lambda v: 0 <= v <= 400, why="outside 0..400 kg")
    reserve = air.get("reserve_kg", float, check=NON_NEGATIVE[0], why=NON_NEGATIVE[1])
    air.done()
    if reserve >= fuel:
        raise ScenarioError(p, "aircraft.reserve_kg", f"{reserve} kg is not below fuel_kg {fuel}")
    return {"fuel_kg": fuel, "payload_kg": payload, "reserve_kg": reserve}


def _environment(p: str, top: Table) -> dict[str, Any]:
    env = Table(p, "environment", top.get("environment", dict, default={}))
    wind_from = env.get("wind_from_deg", float, default=0.0)
    wind_kt = env.get("wind_kt", float, default=0.0, check=lambda v: 0 <= v < 60,
                      why="outside 0..60 kt")
    turbulence = env.get("turbulence", int, default=0, check=lambda v: 0 <= v <= 7,
                         why="MIL-spec severity outside 0..7")
    env.done()
    return {"wind_from_deg": wind_from, "wind_mps": wind_kt * MPS_PER_KT,
            "turbulence": turbulence}


def _costs(p: str, top: Table) -> dict[str, Any]:
    costs = Table(p, "costs", top.get("costs", dict, default={}))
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
    positive, non_negative = POSITIVE, NON_NEGATIVE
    out = {"algorithm": plan.get("algorithm", str, default="FH2E1R4"),
           "budget_nodes": plan.get("budget_nodes", int, default=2000, check=positive[0],
                                    why=positive[1]),
           "close_budget_nodes": plan.get("close_budget_nodes", int, default=40,
                                          check=positive[0], why=positive[1]),
           "replan_latency_s": plan.get("replan_latency_s", float, default=20.0,
                                        check=non_negative[0], why=non_negative[1]),
           "close_latency_s": plan.get("close_latency_s", float, default=2.0,
                                       check=non_negative[0], why=non_negative[1])}
    plan.done()
    return out


def _checks(p: str, top: Table) -> dict[str, Any]:
    chk = Table(p, "checks", top.get("checks", dict, default={}))
    defaults = Checks()
    checks = Checks(**{k: chk.get(k, float, default=getattr(defaults, k), check=POSITIVE[0],
                                  why=POSITIVE[1]) for k in defaults.__dataclass_fields__})
    exp_d = Expectations()
    expect = Expectations(
        replans_min=chk.get("replans_min", int, default=exp_d.replans_min,
                            check=NON_NEGATIVE[0], why=NON_NEGATIVE[1]),
        replans_max=chk.get("replans_max", int, default=exp_d.replans_max,
                            check=NON_NEGATIVE[0], why=NON_NEGATIVE[1]),
        detection_delay_max_s=chk.get("detection_delay_max_s", float,
                                      default=exp_d.detection_delay_max_s,
                                      check=POSITIVE[0], why=POSITIVE[1]))
    if expect.replans_max < expect.replans_min:
        raise ScenarioError(p, "checks.replans_max", f"{expect.replans_max} is below "
                            f"replans_min {expect.replans_min}")
    chk.done()
    return {"checks": checks, "expect": expect}


def _waypoints(p: str, top: Table) -> list[WaypointSpec]:
    waypoints = []
    for t in array(p, top, "waypoints"):
        waypoints.append(WaypointSpec(
            id=t.get("id", str), type=t.get("type", str, check=lambda v: v in NODE_TYPES,
                                            why=f"not one of {', '.join(NODE_TYPES)}"),
            lat_deg=t.get("lat_deg", float, check=LATITUDE[0], why=LATITUDE[1]),
            lon_deg=t.get("lon_deg", float, check=LONGITUDE[0], why=LONGITUDE[1]),
            alt_m=t.get("alt_m", float, check=lambda v: 100 <= v <= 8000,
                        why="outside 100..8000 m (the performance table's range)"),
            window_s=t.window("window_s"),
            in_station_range=t.get("in_station_range", bool, default=False)))
        t.done()
    ids = [w.id for w in waypoints]
    for i, wid in enumerate(ids):
        if ids.index(wid) != i:
            raise ScenarioError(p, f"waypoints[{i}].id", f"duplicate id {wid!r}")
    return waypoints


def _subsets(p: str, top: Table, ids: list[str]) -> list[SubsetSpec]:
    subsets = []
    for t in array(p, top, "subsets"):
        subsets.append(SubsetSpec(id=t.get("id", str), nodes=t.strings("nodes"),
                                  disjunctive=t.get("disjunctive", bool),
                                  successors=t.strings("successors")))
        t.done()
    subset_ids = {s.id for s in subsets}
    for i, s in enumerate(subsets):
        for n in s.nodes:
            if n not in ids:
                raise ScenarioError(p, f"subsets[{i}].nodes", f"{n!r} names no waypoint")
        for succ in s.successors:
            if succ not in subset_ids:
                raise ScenarioError(p, f"subsets[{i}].successors", f"{succ!r} names no subset")
    return subsets


def _objectives(p: str, top: Table, subset_ids: set[str]) -> list[ObjectiveSpec]:
    objectives = []
    for t in array(p, top, "objectives"):
        o = ObjectiveSpec(id=t.get("id", str), profit=t.get("profit", float, check=POSITIVE[0],
                                                             why=POSITIVE[1]),
                          entry=t.get("entry", str), exit=t.get("exit", str),
                          window_s=t.window("window_s"))
        for key in ("entry", "exit"):
            if getattr(o, key) not in subset_ids:
                raise ScenarioError(p, f"{t.where}.{key}", f"{getattr(o, key)!r} names no subset")
        objectives.append(o)
        t.done()
    return objectives


def _zones(p: str, top: Table) -> list[DangerZoneSpec]:
    zones = []
    for t in array(p, top, "danger_zones"):
        zones.append(DangerZoneSpec(
            id=t.get("id", str), lat_deg=t.get("lat_deg", float, check=LATITUDE[0],
                                               why=LATITUDE[1]),
            lon_deg=t.get("lon_deg", float, check=LONGITUDE[0], why=LONGITUDE[1]),
            radius_m=1e3 * t.get("radius_km", float, check=POSITIVE[0], why=POSITIVE[1]),
            kill_rate_per_s=t.get("kill_rate_per_h", float, check=NON_NEGATIVE[0],
                                  why=NON_NEGATIVE[1]) / 3600.0))
        t.done()
    return zones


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
