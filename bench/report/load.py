"""Read one run log into plain arrays and frozen records: what every figure of `bench report`
draws from. Nothing here reads the scenario file or touches JSBSim; waypoint altitudes and the
fuel reserve come from the /mission topic (for logs written before it existed, from the scenario
TOML text the run stored in its `scenario` metadata record).

Times are seconds of simulated time since the start of the run (the log's time base).
"""

from __future__ import annotations

import json
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from bench.errors import ReportError
from bench.mcaplog import LogReadError, Topic, read_run, recover_partial


class _Source(Protocol):
    metadata: dict[str, dict[str, str]]

    def topic(self, topic: str) -> list[Any]: ...


@dataclass(frozen=True)
class Flown:
    """The flown state at the log's state rate (arrays of equal length, SI units)."""

    time_s: np.ndarray
    lat_deg: np.ndarray
    lon_deg: np.ndarray
    alt_m: np.ndarray
    tas_mps: np.ndarray
    gs_mps: np.ndarray
    fuel_kg: np.ndarray


@dataclass(frozen=True)
class Commanded:
    """Guidance set-points: commanded true airspeed and altitude over time."""

    time_s: np.ndarray
    tas_mps: np.ndarray
    alt_m: np.ndarray


@dataclass(frozen=True)
class PlanRecord:
    """One message of /plan: the initial plan (index 0) or a replan made at `time_s`."""

    index: int
    time_s: float
    reason: str
    algorithm: str
    path: tuple[str, ...]
    durations_s: tuple[float, ...]
    speeds_mps: tuple[float, ...]
    fuel_kg: tuple[float, ...]  # per leg; empty when the message had none
    g: float

    @property
    def node_times_s(self) -> np.ndarray:
        """Planned time over each node of `path`, s since the start of the run."""
        return self.time_s + np.concatenate([[0.0], np.cumsum(self.durations_s)])


@dataclass(frozen=True)
class Waypoint:
    """A mission waypoint; `alt_m` is NaN when the log does not say."""

    id: str
    lat_deg: float
    lon_deg: float
    alt_m: float = math.nan


@dataclass(frozen=True)
class Zone:
    """A danger zone's ground footprint as a closed ring of (lon_deg, lat_deg) vertices."""

    name: str
    ring_lonlat: np.ndarray  # shape (n, 2)


@dataclass(frozen=True)
class Event:
    """A foxglove.Log message of /events, or an alarm onset seen on /awareness."""

    time_s: float
    level: int  # foxglove.LogLevel: INFO 2, WARNING 3, ERROR 4, FATAL 5
    source: str  # the `name` of the logger (guidance, awareness, supervisor, ...)
    message: str


@dataclass(frozen=True)
class Check:
    """One acceptance check as logged on /checks."""

    name: str
    passed: bool
    value: float | None
    limit: float | None
    unit: str


@dataclass(frozen=True)
class Phase:
    """A supervisor marking change: the phase entered at `time_s` and the transition fired."""

    time_s: float
    phase: str
    fired: str | None


@dataclass(frozen=True)
class Awareness:
    """Situation-awareness fuel estimate over time (kg), when /awareness was logged."""

    time_s: np.ndarray
    fuel_est_kg: np.ndarray
    fuel_std_kg: np.ndarray


@dataclass(frozen=True)
class RunData:
    """Everything `bench report` draws, read from one log."""

    path: Path
    scenario: str
    seed: int | None
    status: str  # completed | interrupted | error | recovered | incomplete
    flown: Flown
    commanded: Commanded
    plans: tuple[PlanRecord, ...]
    plan_paths_lonlat: tuple[np.ndarray, ...]  # one (n, 2) array per /map/plan message
    waypoints: dict[str, Waypoint]
    zones: tuple[Zone, ...]
    events: tuple[Event, ...]
    checks: tuple[Check, ...]
    legs: tuple[dict[str, Any], ...]  # /comparison messages, in leg order
    phases: tuple[Phase, ...]
    awareness: Awareness | None
    reserve_kg: float | None
    notes: tuple[str, ...] = field(default=())  # what could not be read, for the summary

    @property
    def verdict(self) -> str:
        """pass / fail from the logged checks; incomplete when the log is unfinished or empty."""
        if self.status not in ("completed", "") or not self.checks:
            return "incomplete"
        return "pass" if all(c.passed for c in self.checks) else "fail"


def _arrays(rows: list[Mapping[str, Any]], keys: tuple[str, ...]) -> dict[str, np.ndarray]:
    return {k: np.array([float(r.get(k, math.nan)) for r in rows], dtype=float) for k in keys}


def _number(x: Any) -> float:
    return math.nan if x is None else float(x)


def _scenario_toml(meta: Mapping[str, Mapping[str, str]], notes: list[str]) -> dict[str, Any]:
    text = meta.get("scenario", {}).get("toml")
    if text is None:
        notes.append("no scenario text in the log metadata: waypoint altitudes and reserve "
                      "taken from elsewhere or left out")
        return {}
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        notes.append(f"scenario text in the log metadata is not valid TOML ({exc})")
        return {}


def _waypoints(doc: Mapping[str, Any], map_msgs: list[Mapping[str, Any]],
               missions: list[Mapping[str, Any]]) -> dict[str, Waypoint]:
    """Waypoints of /mission (every version: events add some); for a log written before
    /mission existed, of the scenario text; then the Points of the map plans (no altitude)."""
    out: dict[str, Waypoint] = {}
    for m in missions:
        for w in m["waypoints"]:
            out.setdefault(w["id"], Waypoint(w["id"], float(w["lat_deg"]), float(w["lon_deg"]),
                                             float(w["alt_m"])))
    for w in doc.get("waypoints", []) if isinstance(doc.get("waypoints"), list) else []:
        try:
            out[str(w["id"])] = Waypoint(str(w["id"]), float(w["lat_deg"]), float(w["lon_deg"]),
                                         float(w.get("alt_m", math.nan)))
        except (KeyError, TypeError, ValueError):
            continue
    for msg in map_msgs:
        for f in json.loads(msg["geojson"]).get("features", []):
            geom, name = f.get("geometry", {}), f.get("properties", {}).get("name")
            if geom.get("type") == "Point" and name and name not in out:
                lon, lat = geom["coordinates"][:2]
                out[name] = Waypoint(name, float(lat), float(lon))
    return out


def _lines(map_msgs: list[Mapping[str, Any]]) -> tuple[np.ndarray, ...]:
    paths = []
    for msg in map_msgs:
        for f in json.loads(msg["geojson"]).get("features", []):
            if f.get("geometry", {}).get("type") == "LineString":
                paths.append(np.array(f["geometry"]["coordinates"], dtype=float)[:, :2])
    return tuple(paths)


def _zones(zone_msgs: list[Mapping[str, Any]]) -> tuple[Zone, ...]:
    """Every zone polygon logged; a zone logged again (same name) keeps its latest shape."""
    zones: dict[str, Zone] = {}
    for msg in zone_msgs:
        for k, f in enumerate(json.loads(msg["geojson"]).get("features", [])):
            geom = f.get("geometry", {})
            if geom.get("type") == "Polygon" and geom.get("coordinates"):
                name = str(f.get("properties", {}).get("name", f"zone {k}"))
                zones[name] = Zone(name, np.array(geom["coordinates"][0], dtype=float)[:, :2])
    return tuple(zones.values())


def _reserve(doc: Mapping[str, Any], checks: tuple[Check, ...],
             missions: list[Mapping[str, Any]]) -> float | None:
    """The reserve of /mission; for an older log, aircraft.reserve_kg of the scenario text;
    else the limit of the fuel_reserve check."""
    if missions:
        return float(missions[-1]["reserve_kg"])
    aircraft = doc.get("aircraft")
    if isinstance(aircraft, Mapping) and isinstance(aircraft.get("reserve_kg"), int | float):
        return float(aircraft["reserve_kg"])
    for c in checks:
        if c.name == "fuel_reserve" and c.limit is not None:
            return float(c.limit)
    return None


def _events(src: _Source) -> list[Event]:
    events = [Event(m["timestamp"]["sec"] + 1e-9 * m["timestamp"]["nsec"], int(m["level"]),
                    str(m.get("name", "")), str(m.get("message", "")))
              for m in src.topic(Topic.EVENTS)]
    if any(e.source == "alarm" for e in events):
        return sorted(events, key=lambda e: e.time_s)  # the bench logged its alarms itself
    active: set[str] = set()
    for a in src.topic(Topic.AWARENESS):  # an alarm's onset is an event of its own
        now = set(a.get("alarms", []))
        events += [Event(float(a["time_s"]), 3, "awareness", f"alarm: {name}")
                   for name in sorted(now - active)]
        active = now
    return sorted(events, key=lambda e: e.time_s)


def from_source(src: _Source, path: Path, *, status: str, notes: list[str]) -> RunData:
    """Turn decoded messages (a RunLog or a Recovery) into a RunData."""
    meta = src.metadata
    missions = src.topic(Topic.MISSION)
    doc = {} if missions else _scenario_toml(meta, notes)
    st = _arrays(src.topic(Topic.STATE),
                 ("time_s", "lat_deg", "lon_deg", "alt_m", "tas_mps", "gs_mps", "fuel_kg"))
    sp = _arrays(src.topic(Topic.SETPOINTS), ("time_s", "tas_mps", "alt_m"))
    plans = tuple(PlanRecord(
        index=int(p["plan_index"]), time_s=float(p["time_s"]), reason=str(p.get("reason", "")),
        algorithm=str(p["algorithm"]), path=tuple(p["path"]),
        durations_s=tuple(float(d) for d in p["durations_s"]),
        speeds_mps=tuple(float(v) for v in p["speeds_mps"]),
        fuel_kg=tuple(float(f) for f in p.get("fuel_kg", [])), g=_number(p["g"]))
        for p in src.topic(Topic.PLAN))
    checks = tuple(Check(str(c["name"]), bool(c["passed"]), c["value"], c["limit"],
                         str(c["unit"])) for c in src.topic(Topic.CHECKS))
    aw = src.topic(Topic.AWARENESS)
    awareness = Awareness(**_arrays(aw, ("time_s", "fuel_est_kg", "fuel_std_kg"))) if aw else None
    map_plan = src.topic(Topic.MAP_PLAN)
    run = meta.get("run", {})
    reserve = _reserve(doc, checks, missions)
    if reserve is None:
        notes.append("fuel reserve not found in the log: no reserve line")
    if not plans:
        notes.append("no plan on /plan")
    if st["time_s"].size == 0:
        notes.append("no state on /state: nothing was flown")
    return RunData(
        path=path, scenario=run.get("scenario", path.stem), seed=(
            int(run["seed"]) if run.get("seed", "").lstrip("-").isdigit() else None),
        status=status, flown=Flown(**st), commanded=Commanded(**sp), plans=plans,
        plan_paths_lonlat=_lines(map_plan), waypoints=_waypoints(doc, map_plan, missions),
        zones=_zones(src.topic(Topic.MAP_DANGER_ZONES)), events=tuple(_events(src)),
        checks=checks, legs=tuple(sorted(src.topic(Topic.COMPARISON),
                                         key=lambda leg: leg["leg_index"])),
        phases=tuple(Phase(float(m["time_s"]), str(m["phase"]), m["fired"])
                     for m in src.topic(Topic.SUPERVISOR)),
        awareness=awareness, reserve_kg=reserve, notes=tuple(notes))


_TOPICS = (Topic.STATE, Topic.SETPOINTS, Topic.PLAN, Topic.AWARENESS, Topic.SUPERVISOR,
           Topic.COMPARISON, Topic.CHECKS, Topic.MAP_PLAN, Topic.MAP_DANGER_ZONES, Topic.EVENTS,
           Topic.MISSION)


@dataclass(frozen=True)
class _Decoded:
    """Every topic the report reads, decoded up front (so a corrupt file fails in one place)."""

    metadata: dict[str, dict[str, str]]
    topics: dict[str, list[Any]]

    def topic(self, topic: str) -> list[Any]:
        return self.topics.get(topic, [])


def _decode_all(path: Path) -> tuple[_Source, str, list[str]]:
    notes: list[str] = []
    if path.name.endswith(".partial"):
        rec = recover_partial(path)
        if not rec.messages:
            raise ReportError(f"{path}: unfinished log with no readable message "
                              f"({rec.stopped_because or 'empty'})")
        if not rec.finished:
            notes.append(f"unfinished log: {rec.chunks} complete chunks read, "
                         f"{rec.bytes_lost} bytes lost ({rec.stopped_because})")
        return rec, "completed" if rec.finished else "incomplete", notes
    with read_run(path) as log:
        by_topic: dict[str, list[Any]] = {t: [] for t in _TOPICS}
        for m in log.messages(list(_TOPICS)):
            by_topic[m.topic].append(m.data)
        return _Decoded(log.metadata, by_topic), log.status, notes


def load_run(path: str | Path) -> RunData:
    """Read a finished `NAME.mcap`, or what can be recovered of a killed writer's `.partial`.

    Raises ReportError (one line: file and reason) for a missing, unreadable or malformed log.
    """
    path = Path(path)
    if not path.is_file():
        raise ReportError(f"{path}: no such log file")
    try:
        src, status, notes = _decode_all(path)
    except (LogReadError, ReportError) as exc:
        raise ReportError(str(exc)) from None
    except Exception as exc:  # corrupt bytes: the MCAP reader, zstd or JSON raise their own
        reason = f"{type(exc).__name__}: {exc}".splitlines()[0]
        raise ReportError(f"{path}: corrupt log ({reason})") from None
    try:
        return from_source(src, path, status=status, notes=notes)
    except (KeyError, TypeError, ValueError, IndexError) as exc:  # a message not as schemas say
        raise ReportError(f"{path}: malformed message in the log "
                          f"({type(exc).__name__}: {exc})") from None
