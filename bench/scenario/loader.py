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
    """Validate the merged document `raw` of file `p` into a Scenario."""
    top = Table(p, "", raw)
    positive, non_negative, lat, lon = POSITIVE, NON_NEGATIVE, LATITUDE, LONGITUDE

    name = top.get("name", str)
    description = top.get("description", str, default="")
    origin = Table(p, "origin", top.get("origin", dict))
    o_lat = origin.get("lat_deg", float, check=lat[0], why=lat[1])
    o_lon = origin.get("lon_deg", float, check=lon[0], why=lon[1])
    origin.done()
    air = Table(p, "aircraft", top.get("aircraft", dict))
    fuel = air.get("fuel_kg", float, check=lambda v: 0 < v <= 300, why="outside 0..300 kg")
    payload = air.get("payload_kg", float, check=lambda v: 0 <= v <= 400, why="outside 0..400 kg")
    reserve = air.get("reserve_kg", float, check=non_negative[0], why=non_negative[1])
    air.done()
    if reserve >= fuel:
        raise ScenarioError(p, "aircraft.reserve_kg", f"{reserve} kg is not below fuel_kg {fuel}")
    env = Table(p, "environment", top.get("environment", dict, default={}))
    wind_from = env.get("wind_from_deg", float, default=0.0)
    wind_kt = env.get("wind_kt", float, default=0.0, check=lambda v: 0 <= v < 60,
                      why="outside 0..60 kt")
    turbulence = env.get("turbulence", int, default=0, check=lambda v: 0 <= v <= 7,
                         why="MIL-spec severity outside 0..7")
    env.done()
    costs = Table(p, "costs", top.get("costs", dict, default={}))
    price = costs.get("price", float, default=1.0e6, check=positive[0], why=positive[1])
    c_fuel = costs.get("fuel_per_kg", float, default=10.0, check=non_negative[0],
                       why=non_negative[1])
    c_time = costs.get("time_per_s", float, default=1.0, check=non_negative[0],
                       why=non_negative[1])
    costs.done()
    plan = Table(p, "planner", top.get("planner", dict, default={}))
    algorithm = plan.get("algorithm", str, default="FH2E1R4")
    budget = plan.get("budget_nodes", int, default=2000, check=positive[0], why=positive[1])
    close_budget = plan.get("close_budget_nodes", int, default=40, check=positive[0],
                            why=positive[1])
    latency = plan.get("replan_latency_s", float, default=20.0, check=non_negative[0],
                       why=non_negative[1])
    close_latency = plan.get("close_latency_s", float, default=2.0, check=non_negative[0],
                             why=non_negative[1])
    plan.done()
    chk = Table(p, "checks", top.get("checks", dict, default={}))
    defaults = Checks()
    checks = Checks(**{k: chk.get(k, float, default=getattr(defaults, k), check=positive[0],
                                  why=positive[1]) for k in defaults.__dataclass_fields__})
    exp_d = Expectations()
    expect = Expectations(
        replans_min=chk.get("replans_min", int, default=exp_d.replans_min,
                            check=non_negative[0], why=non_negative[1]),
        replans_max=chk.get("replans_max", int, default=exp_d.replans_max,
                            check=non_negative[0], why=non_negative[1]),
        detection_delay_max_s=chk.get("detection_delay_max_s", float,
                                      default=exp_d.detection_delay_max_s,
                                      check=positive[0], why=positive[1]))
    if expect.replans_max < expect.replans_min:
        raise ScenarioError(p, "checks.replans_max", f"{expect.replans_max} is below "
                            f"replans_min {expect.replans_min}")
    chk.done()

    waypoints = []
    for t in array(p, top, "waypoints"):
        waypoints.append(WaypointSpec(
            id=t.get("id", str), type=t.get("type", str, check=lambda v: v in NODE_TYPES,
                                            why=f"not one of {', '.join(NODE_TYPES)}"),
            lat_deg=t.get("lat_deg", float, check=lat[0], why=lat[1]),
            lon_deg=t.get("lon_deg", float, check=lon[0], why=lon[1]),
            alt_m=t.get("alt_m", float, check=lambda v: 100 <= v <= 8000,
                        why="outside 100..8000 m (the performance table's range)"),
            window_s=t.window("window_s"),
            in_station_range=t.get("in_station_range", bool, default=False)))
        t.done()
    ids = [w.id for w in waypoints]
    for i, wid in enumerate(ids):
        if ids.index(wid) != i:
            raise ScenarioError(p, f"waypoints[{i}].id", f"duplicate id {wid!r}")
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
    objectives = []
    for t in array(p, top, "objectives"):
        o = ObjectiveSpec(id=t.get("id", str), profit=t.get("profit", float, check=positive[0],
                                                             why=positive[1]),
                          entry=t.get("entry", str), exit=t.get("exit", str),
                          window_s=t.window("window_s"))
        for key in ("entry", "exit"):
            if getattr(o, key) not in subset_ids:
                raise ScenarioError(p, f"{t.where}.{key}", f"{getattr(o, key)!r} names no subset")
        objectives.append(o)
        t.done()
    zones = []
    for t in array(p, top, "danger_zones"):
        zones.append(DangerZoneSpec(
            id=t.get("id", str), lat_deg=t.get("lat_deg", float, check=lat[0], why=lat[1]),
            lon_deg=t.get("lon_deg", float, check=lon[0], why=lon[1]),
            radius_m=1e3 * t.get("radius_km", float, check=positive[0], why=positive[1]),
            kill_rate_per_s=t.get("kill_rate_per_h", float, check=non_negative[0],
                                  why=non_negative[1]) / 3600.0))
        t.done()
    events = parse_events(p, array(p, top, "events"), waypoint_ids=set(ids),
                          subset_ids=subset_ids, lat=lat, lon=lon)
    top.done()
    if not any(w.type == "TOW" for w in waypoints):
        raise ScenarioError(p, "waypoints", "no TOW (take-off) waypoint")
    if not any(w.type == "LW" for w in waypoints):
        raise ScenarioError(p, "waypoints", "no LW (landing) waypoint")
    covered = [n for s in subsets for n in s.nodes]
    for i, wid in enumerate(ids):
        if covered.count(wid) != 1:
            raise ScenarioError(p, f"waypoints[{i}].id",
                                f"{wid!r} must belong to exactly one subset "
                                f"(found in {covered.count(wid)})")
    return Scenario(
        path=p, name=name, description=description, origin_lat_deg=o_lat, origin_lon_deg=o_lon,
        fuel_kg=fuel, payload_kg=payload, reserve_kg=reserve, wind_from_deg=wind_from,
        wind_mps=wind_kt * MPS_PER_KT, turbulence=turbulence, price=price,
        fuel_cost_per_kg=c_fuel, time_cost_per_s=c_time, algorithm=algorithm,
        budget_nodes=budget, close_budget_nodes=close_budget, replan_latency_s=latency,
        close_latency_s=close_latency, waypoints=tuple(waypoints), subsets=tuple(subsets),
        objectives=tuple(objectives), zones=tuple(zones), checks=checks, expect=expect,
        events=events, text=sources[-1][1], sources=sources)
