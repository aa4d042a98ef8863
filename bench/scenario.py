"""Scenario files (`scenarios/*.toml`): one loader that validates everything at the boundary
and returns plain frozen data. Errors name the file, the key path and the reason."""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from aircraft.units import MPS_PER_KT
from bench.errors import ScenarioError
from bench.events import Event, parse_events

NODE_TYPES = ("TOW", "ENU", "EXU", "ENO", "EXO", "TW", "LW")


@dataclass(frozen=True)
class WaypointSpec:
    id: str
    type: str
    lat_deg: float
    lon_deg: float
    alt_m: float
    window_s: tuple[float, float]
    in_station_range: bool


@dataclass(frozen=True)
class SubsetSpec:
    id: str
    nodes: tuple[str, ...]
    disjunctive: bool
    successors: tuple[str, ...]


@dataclass(frozen=True)
class ObjectiveSpec:
    id: str
    profit: float
    entry: str
    exit: str
    window_s: tuple[float, float]


@dataclass(frozen=True)
class DangerZoneSpec:
    id: str
    lat_deg: float
    lon_deg: float
    radius_m: float
    kill_rate_per_s: float


@dataclass(frozen=True)
class Checks:
    """Tolerances of the run's checks (defaults documented in scenarios/README.md)."""

    fuel_rel_tol: float = 0.03
    time_rel_tol: float = 0.02
    window_tol_s: float = 30.0
    exposure_rel_tol: float = 0.10
    exposure_abs_tol: float = 1e-4


@dataclass(frozen=True)
class Expectations:
    """What must happen in flight (supervision scenarios): replan count bounds and the longest
    allowed delay from a failure's onset to its alarm."""

    replans_min: int = 0
    replans_max: int = 1000
    detection_delay_max_s: float = 600.0


@dataclass(frozen=True)
class Scenario:
    """A mission, its aircraft loading and environment, the planner settings and the checks."""

    path: str
    name: str
    description: str
    origin_lat_deg: float
    origin_lon_deg: float
    fuel_kg: float
    payload_kg: float
    reserve_kg: float
    wind_from_deg: float
    wind_mps: float
    turbulence: int
    price: float
    fuel_cost_per_kg: float
    time_cost_per_s: float
    algorithm: str
    budget_nodes: int
    close_budget_nodes: int
    replan_latency_s: float
    close_latency_s: float
    waypoints: tuple[WaypointSpec, ...]
    subsets: tuple[SubsetSpec, ...]
    objectives: tuple[ObjectiveSpec, ...]
    zones: tuple[DangerZoneSpec, ...]
    checks: Checks
    expect: Expectations
    events: tuple[Event, ...]
    text: str


class _Table:
    """Typed access to one TOML table, recording which keys were used."""

    def __init__(self, path: str, where: str, data: Any):
        if not isinstance(data, dict):
            raise ScenarioError(path, where or "(top level)", "expected a table")
        self.path, self.where, self.data, self.used = path, where, data, set()

    def _key(self, key: str) -> str:
        return f"{self.where}.{key}" if self.where else key

    def get(self, key: str, kind: type | tuple, *, default: Any = ..., check=None,
            why: str = "") -> Any:
        self.used.add(key)
        if key not in self.data:
            if default is ...:
                raise ScenarioError(self.path, self._key(key), "missing")
            return default
        value = self.data[key]
        kinds = kind if isinstance(kind, tuple) else (kind,)
        if float in kinds and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if isinstance(value, bool) and bool not in kinds:
            raise ScenarioError(self.path, self._key(key),
                                f"expected {_names(kinds)}, got a boolean")
        if not isinstance(value, kinds):
            raise ScenarioError(self.path, self._key(key),
                                f"expected {_names(kinds)}, got {type(value).__name__}")
        if isinstance(value, float) and not math.isfinite(value):
            raise ScenarioError(self.path, self._key(key), "must be finite")
        if check is not None and not check(value):
            raise ScenarioError(self.path, self._key(key), f"{value!r}: {why}")
        return value

    def window(self, key: str) -> tuple[float, float]:
        value = self.get(key, list, default=None)
        if value is None:
            return (-math.inf, math.inf)
        if len(value) != 2 or not all(isinstance(v, int | float) and not isinstance(v, bool)
                                      for v in value):
            raise ScenarioError(self.path, self._key(key), "expected [open_s, close_s]")
        lo, hi = float(value[0]), float(value[1])
        if hi <= lo:
            raise ScenarioError(self.path, self._key(key),
                                f"window closes ({hi} s) before it opens ({lo} s)")
        return lo, hi

    def strings(self, key: str) -> tuple[str, ...]:
        value = self.get(key, list)
        if not all(isinstance(v, str) for v in value):
            raise ScenarioError(self.path, self._key(key), "expected a list of strings")
        return tuple(value)

    def done(self) -> None:
        unknown = sorted(set(self.data) - self.used)
        if unknown:
            raise ScenarioError(self.path, self._key(unknown[0]), "unknown key")


def _names(kinds: tuple) -> str:
    return " or ".join({float: "a number", int: "an integer", str: "a string", bool: "a boolean",
                        list: "a list", dict: "a table"}.get(k, k.__name__) for k in kinds)


def _array(path: str, top: _Table, key: str) -> list[_Table]:
    items = top.get(key, list, default=[])
    return [_Table(path, f"{key}[{i}]", item) for i, item in enumerate(items)]


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; raises ScenarioError (exit code 2) on any problem."""
    p = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(p, "(file)", "no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(p, "(file)", f"cannot read: {exc}") from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(p, "(syntax)", str(exc)) from None
    top = _Table(p, "", raw)
    positive = (lambda v: v > 0, "must be positive")
    non_negative = (lambda v: v >= 0, "must be >= 0")
    lat = (lambda v: -90 <= v <= 90, "latitude outside -90..90 deg")
    lon = (lambda v: -180 <= v <= 360, "longitude outside -180..360 deg")

    name = top.get("name", str)
    description = top.get("description", str, default="")
    origin = _Table(p, "origin", top.get("origin", dict))
    o_lat = origin.get("lat_deg", float, check=lat[0], why=lat[1])
    o_lon = origin.get("lon_deg", float, check=lon[0], why=lon[1])
    origin.done()
    air = _Table(p, "aircraft", top.get("aircraft", dict))
    fuel = air.get("fuel_kg", float, check=lambda v: 0 < v <= 300, why="outside 0..300 kg")
    payload = air.get("payload_kg", float, check=lambda v: 0 <= v <= 400, why="outside 0..400 kg")
    reserve = air.get("reserve_kg", float, check=non_negative[0], why=non_negative[1])
    air.done()
    if reserve >= fuel:
        raise ScenarioError(p, "aircraft.reserve_kg", f"{reserve} kg is not below fuel_kg {fuel}")
    env = _Table(p, "environment", top.get("environment", dict, default={}))
    wind_from = env.get("wind_from_deg", float, default=0.0)
    wind_kt = env.get("wind_kt", float, default=0.0, check=lambda v: 0 <= v < 60,
                      why="outside 0..60 kt")
    turbulence = env.get("turbulence", int, default=0, check=lambda v: 0 <= v <= 7,
                         why="MIL-spec severity outside 0..7")
    env.done()
    costs = _Table(p, "costs", top.get("costs", dict, default={}))
    price = costs.get("price", float, default=1.0e6, check=positive[0], why=positive[1])
    c_fuel = costs.get("fuel_per_kg", float, default=10.0, check=non_negative[0],
                       why=non_negative[1])
    c_time = costs.get("time_per_s", float, default=1.0, check=non_negative[0],
                       why=non_negative[1])
    costs.done()
    plan = _Table(p, "planner", top.get("planner", dict, default={}))
    algorithm = plan.get("algorithm", str, default="FH2E1R4")
    budget = plan.get("budget_nodes", int, default=2000, check=positive[0], why=positive[1])
    close_budget = plan.get("close_budget_nodes", int, default=40, check=positive[0],
                            why=positive[1])
    latency = plan.get("replan_latency_s", float, default=20.0, check=non_negative[0],
                       why=non_negative[1])
    close_latency = plan.get("close_latency_s", float, default=2.0, check=non_negative[0],
                             why=non_negative[1])
    plan.done()
    chk = _Table(p, "checks", top.get("checks", dict, default={}))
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
    for t in _array(p, top, "waypoints"):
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
    for t in _array(p, top, "subsets"):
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
    for t in _array(p, top, "objectives"):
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
    for t in _array(p, top, "danger_zones"):
        zones.append(DangerZoneSpec(
            id=t.get("id", str), lat_deg=t.get("lat_deg", float, check=lat[0], why=lat[1]),
            lon_deg=t.get("lon_deg", float, check=lon[0], why=lon[1]),
            radius_m=1e3 * t.get("radius_km", float, check=positive[0], why=positive[1]),
            kill_rate_per_s=t.get("kill_rate_per_h", float, check=non_negative[0],
                                  why=non_negative[1]) / 3600.0))
        t.done()
    events = parse_events(p, _array(p, top, "events"), waypoint_ids=set(ids),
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
        events=events, text=text)
