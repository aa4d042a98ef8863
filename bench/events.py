"""The scenario's timeline of events: what happens in flight, and when it is triggered.

An event is plain frozen data read once from `[[events]]` (validated by `parse_events`, called by
the scenario loader). Operator and payload events (threat, objective, time window, wind, abort)
are known to the supervisor as soon as they trigger; failures (fuel leak, power loss, engine stop)
are injected into JSBSim and become known only through the awareness layer's alarms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from aircraft.units import MPS_PER_KT
from bench.errors import ScenarioError

OPERATOR_TYPES = ("threat", "objective", "time_window", "wind", "abort")
FAILURE_TYPES = ("fuel_leak", "power_loss", "engine_stop")
EVENT_TYPES = OPERATOR_TYPES + FAILURE_TYPES


@dataclass(frozen=True)
class Trigger:
    """When an event fires: at a simulated time (s from the start), on reaching a waypoint, or
    (threats only) when the aircraft comes within a detection range of the threat's centre; then
    after `delay_s`. Exactly one of `at_s`, `after`, `detect_km` is set."""

    at_s: float | None = None
    after: str | None = None
    detect_m: float | None = None
    delay_s: float = 0.0

    def describe(self) -> str:
        """One phrase for logs: 'at 3600 s', 'after TW1', 'within 30.0 km'."""
        base = (f"at {self.at_s:.0f} s" if self.at_s is not None else
                f"after {self.after}" if self.after is not None else
                f"within {self.detect_m / 1e3:.1f} km")
        return base + (f" + {self.delay_s:.0f} s" if self.delay_s else "")


@dataclass(frozen=True)
class NewWaypoint:
    """A waypoint that an event adds (a new objective's entry or exit point)."""

    id: str
    lat_deg: float
    lon_deg: float
    alt_m: float
    in_station_range: bool = False


@dataclass(frozen=True)
class Event:
    """One timeline entry. Fields beyond `id`, `type`, `trigger` depend on the type:

    threat: lat_deg, lon_deg, radius_m, kill_rate_per_s; objective: profit, window_s, entry, exit
    (new waypoints), reachable_from, leads_to (subset ids); time_window: waypoint, window_s;
    wind: wind_from_deg, wind_mps; fuel_leak: rate_kg_s, tank; power_loss: power_fraction (what
    is left, 0..1); abort and engine_stop: nothing more.
    """

    id: str
    type: str
    trigger: Trigger
    lat_deg: float = math.nan
    lon_deg: float = math.nan
    radius_m: float = math.nan
    kill_rate_per_s: float = math.nan
    profit: float = math.nan
    window_s: tuple[float, float] = (-math.inf, math.inf)
    entry: tuple[NewWaypoint, ...] = ()
    exit: tuple[NewWaypoint, ...] = ()
    reachable_from: tuple[str, ...] = ()
    leads_to: tuple[str, ...] = ()
    waypoint: str = ""
    wind_from_deg: float = 0.0
    wind_mps: float = 0.0
    rate_kg_s: float = 0.0
    tank: int = 0
    power_fraction: float = 1.0

    @property
    def is_failure(self) -> bool:
        """Injected into the aircraft; the supervisor learns of it only from an alarm."""
        return self.type in FAILURE_TYPES

    def as_dict(self) -> dict[str, Any]:
        """The event as logged under `events` (non-default fields only)."""
        out: dict[str, Any] = {"id": self.id, "type": self.type,
                               "trigger": self.trigger.describe()}
        for key in ("lat_deg", "lon_deg", "radius_m", "kill_rate_per_s", "profit"):
            if math.isfinite(getattr(self, key)):
                out[key] = getattr(self, key)
        if self.type == "objective":
            out["entry"] = [w.id for w in self.entry]
            out["exit"] = [w.id for w in self.exit]
        if self.type in ("objective", "time_window") and math.isfinite(self.window_s[1]):
            out["window_s"] = list(self.window_s)
        if self.type == "time_window":
            out["waypoint"] = self.waypoint
        if self.type == "wind":
            out.update(wind_from_deg=self.wind_from_deg, wind_mps=self.wind_mps)
        if self.type == "fuel_leak":
            out.update(rate_kg_s=self.rate_kg_s, tank=self.tank)
        if self.type == "power_loss":
            out["power_fraction"] = self.power_fraction
        return out


def _new_waypoints(path: str, where: str, value: Any, lat, lon) -> tuple[NewWaypoint, ...]:
    if not isinstance(value, list) or not value:
        raise ScenarioError(path, where, "expected a non-empty list of waypoint tables")
    out = []
    for i, item in enumerate(value):
        key = f"{where}[{i}]"
        if not isinstance(item, dict):
            raise ScenarioError(path, key, "expected a table {id, lat_deg, lon_deg, alt_m}")
        unknown = sorted(set(item) - {"id", "lat_deg", "lon_deg", "alt_m", "in_station_range"})
        if unknown:
            raise ScenarioError(path, f"{key}.{unknown[0]}", "unknown key")
        for name in ("id", "lat_deg", "lon_deg", "alt_m"):
            if name not in item:
                raise ScenarioError(path, f"{key}.{name}", "missing")
        if not isinstance(item["id"], str):
            raise ScenarioError(path, f"{key}.id", "expected a string")
        nums = {}
        for name, check, why in (("lat_deg", *lat), ("lon_deg", *lon),
                                 ("alt_m", lambda v: 100 <= v <= 8000, "outside 100..8000 m")):
            v = item[name]
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise ScenarioError(path, f"{key}.{name}", "expected a finite number")
            if not check(v):
                raise ScenarioError(path, f"{key}.{name}", f"{v!r}: {why}")
            nums[name] = float(v)
        in_range = item.get("in_station_range", False)
        if not isinstance(in_range, bool):
            raise ScenarioError(path, f"{key}.in_station_range", "expected a boolean")
        out.append(NewWaypoint(item["id"], in_station_range=in_range, **nums))
    return tuple(out)


def parse_events(path: str, tables: list, *, waypoint_ids: set[str], subset_ids: set[str],
                 lat, lon) -> tuple[Event, ...]:
    """Validate `[[events]]` tables (the loader's typed `_Table`s) into Events.

    `lat`, `lon` are the loader's (check, reason) pairs for coordinates. References are checked:
    `after` and `waypoint` must name a waypoint (or one that an earlier event adds), subsets in
    `reachable_from` / `leads_to` must exist, ids must be unique.
    """
    events: list[Event] = []
    known_wps = set(waypoint_ids)
    seen: set[str] = set()
    positive = (lambda v: v > 0, "must be positive")
    for t in tables:
        eid = t.get("id", str)
        if eid in seen:
            raise ScenarioError(path, f"{t.where}.id", f"duplicate event id {eid!r}")
        seen.add(eid)
        kind = t.get("type", str, check=lambda v: v in EVENT_TYPES,
                     why=f"not one of {', '.join(EVENT_TYPES)}")
        at_s = t.get("at_s", float, default=None, check=lambda v: v >= 0, why="must be >= 0")
        after = t.get("after", str, default=None)
        detect_km = t.get("detect_km", float, default=None, check=positive[0], why=positive[1])
        delay = t.get("delay_s", float, default=0.0, check=lambda v: v >= 0, why="must be >= 0")
        given = [k for k, v in (("at_s", at_s), ("after", after), ("detect_km", detect_km))
                 if v is not None]
        if len(given) != 1:
            raise ScenarioError(path, t.where, "needs exactly one trigger of at_s, after, "
                                f"detect_km (got {', '.join(given) or 'none'})")
        if after is not None and after not in known_wps:
            raise ScenarioError(path, f"{t.where}.after", f"{after!r} names no waypoint")
        if detect_km is not None and kind != "threat":
            raise ScenarioError(path, f"{t.where}.detect_km", "only a threat has a detection "
                                "range")
        trigger = Trigger(at_s, after, None if detect_km is None else 1e3 * detect_km, delay)
        fields: dict[str, Any] = {}
        if kind == "threat":
            fields = dict(lat_deg=t.get("lat_deg", float, check=lat[0], why=lat[1]),
                          lon_deg=t.get("lon_deg", float, check=lon[0], why=lon[1]),
                          radius_m=1e3 * t.get("radius_km", float, check=positive[0],
                                               why=positive[1]),
                          kill_rate_per_s=t.get("kill_rate_per_h", float, check=lambda v: v >= 0,
                                                why="must be >= 0") / 3600.0)
        elif kind == "objective":
            entry = _new_waypoints(path, f"{t.where}.entry", t.get("entry", list), lat, lon)
            exit_ = _new_waypoints(path, f"{t.where}.exit", t.get("exit", list), lat, lon)
            for w in (*entry, *exit_):
                if w.id in known_wps:
                    raise ScenarioError(path, f"{t.where}", f"waypoint id {w.id!r} already exists")
                known_wps.add(w.id)
            fields = dict(profit=t.get("profit", float, check=positive[0], why=positive[1]),
                          window_s=t.window("window_s"), entry=entry, exit=exit_,
                          reachable_from=t.strings("reachable_from"),
                          leads_to=t.strings("leads_to"))
            for key in ("reachable_from", "leads_to"):
                for sid in fields[key]:
                    if sid not in subset_ids:
                        raise ScenarioError(path, f"{t.where}.{key}", f"{sid!r} names no subset")
        elif kind == "time_window":
            wp = t.get("waypoint", str)
            if wp not in known_wps:
                raise ScenarioError(path, f"{t.where}.waypoint", f"{wp!r} names no waypoint")
            window = t.window("window_s")
            if not math.isfinite(window[1]):
                raise ScenarioError(path, f"{t.where}.window_s", "missing")
            fields = dict(waypoint=wp, window_s=window)
        elif kind == "wind":
            fields = dict(wind_from_deg=t.get("wind_from_deg", float),
                          wind_mps=MPS_PER_KT * t.get("wind_kt", float,
                                                      check=lambda v: 0 <= v < 60,
                                                      why="outside 0..60 kt"))
        elif kind == "fuel_leak":
            fields = dict(rate_kg_s=t.get("rate_kg_h", float, check=positive[0],
                                          why=positive[1]) / 3600.0,
                          tank=t.get("tank", int, default=0, check=lambda v: v in (0, 1),
                                     why="tank is 0 or 1"))
        elif kind == "power_loss":
            fields = dict(power_fraction=t.get(
                "power_fraction", float, check=lambda v: 0 < v < 1,
                why="the fraction of power left, strictly between 0 and 1"))
        t.done()
        events.append(Event(eid, kind, trigger, **fields))
    return tuple(events)
