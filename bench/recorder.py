"""The recorder: the only writer of the run's log (MCAP topics) and of its records (events and
replans as `bench run --json` prints them). Every other part of the bench tells it what happened;
none writes the log itself."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from math import hypot, isfinite
from typing import Any

from aircraft.performance import PerformanceTable
from bench.mcaplog import (
    LogLevel,
    RunLogWriter,
    Topic,
    danger_zone_features,
    geojson_message,
    log_message,
    path_features,
)
from bench.mcaplog.fast import AwarenessEncoder, SetpointsEncoder, encode_track
from bench.mcaplog.protobuf import encode_state
from bench.onboard.active_plan import ActivePlan
from bench.onboard.records import ReplanRecord
from guidance.flight_plan import Waypoint
from guidance.frames import LocalFrame
from guidance.guide import GuidanceInput, Setpoints
from planner.mission import Mission

# the topics written at a rate as plain strings: a StrEnum member hashes through a Python call
_STATE, _TRACK, _SETPOINTS = Topic.STATE.value, Topic.TRACK.value, Topic.SETPOINTS.value
_AWARENESS = Topic.AWARENESS.value


def finite_or_none(x: float | None) -> float | None:
    """The one policy for numbers in records (the JSON output and the log's /plan, /mission,
    /comparison, /checks): a non-finite value is written as null. The high-rate state topics
    take no such value: a non-finite state is a diverged simulation and the writer refuses it."""
    return None if x is None or not math.isfinite(x) else float(x)


def aircraft_card(table: PerformanceTable, mission: Mission, *, model: str, empty_kg: float,
                  payload_kg: float, fuel_kg: float) -> dict[str, Any]:
    """The /mission `aircraft` object: the take-off loading and the table's envelope (stall,
    planner's TAS band) at that mass at each waypoint altitude."""
    mass = empty_kg + payload_kg + fuel_kg
    envelope = []
    for alt in sorted({float(n.pos_m[2]) for n in mission.nodes}):
        lo, hi = table.tas_limits_mps(alt, mass)
        envelope.append({"alt_m": alt, "stall_mps": float(table.stall_speed_mps(alt, mass)),
                         "tas_min_mps": float(lo), "tas_max_mps": float(hi)})
    return {"model": model, "empty_kg": empty_kg, "payload_kg": payload_kg,
            "fuel_kg": fuel_kg, "mass_kg": mass, "envelope": envelope}


class Recorder:
    """Writes one run's log and keeps its records; times are mission seconds."""

    def __init__(self, log: RunLogWriter, *, algorithm: str, frame: LocalFrame,
                 aircraft: Mapping[str, Any], track_period_s: float = 1.0):
        self.log = log
        self.track_period_s = track_period_s
        self.algorithm = algorithm
        self.frame = frame
        self.aircraft = dict(aircraft)
        self.events: list[dict[str, Any]] = []
        self.replans: list[ReplanRecord] = []
        self._setpoints = SetpointsEncoder()
        self._awareness = AwarenessEncoder()
        self._last_setpoints: Setpoints | None = None
        self._next_track_s = -math.inf
        self._write = log.write_encoded  # the rate topics' paths, bound once
        self._later = log.write_later

    # ----- events and replans ----------------------------------------------------------------
    def note(self, t_s: float, kind: str, text: str, level: LogLevel = LogLevel.INFO,
             **extra: Any) -> None:
        """An event: kept for the JSON (`events`) and written on /events."""
        self.events.append({"time_s": t_s, "type": kind, "message": text, **extra})
        self.log.write(Topic.EVENTS, t_s, log_message(t_s, level, text, name=kind))

    def replan(self, record: ReplanRecord) -> None:
        """A replan that took over or was superseded (kept for the JSON `replans`)."""
        self.replans.append(record)

    # ----- the flight ------------------------------------------------------------------------
    def state(self, t_s: float, s: GuidanceInput, logged: tuple[float, ...], sp: Setpoints,
              waypoints: Sequence[Waypoint]) -> None:
        """The aircraft state at mission time `t_s` (`logged`: `Aircraft.logged_state()`); the
        track (the map's trace) once per `track_period_s`; the set-points, on the leg they name
        in `waypoints`, when guidance has made new ones since the last call (a repeat would say
        nothing new)."""
        self.aircraft_state(t_s, s, logged)
        if sp is not self._last_setpoints:
            self._last_setpoints = sp
            leg = sp.leg
            args = (t_s, waypoints[leg].name, waypoints[leg + 1].name, sp.tas_mps,
                    sp.altitude_m, sp.course_rad, sp.bank_rad, sp.xtrack_m)
            if isfinite(t_s + sp.tas_mps + sp.altitude_m + sp.course_rad + sp.bank_rad
                        + sp.xtrack_m):  # the encoder's own test: it cannot fail on these
                self._later(_SETPOINTS, t_s, self._setpoints.encode, args)
            else:  # refused now, naming the field
                self._write(_SETPOINTS, t_s, self._setpoints.encode(*args))

    def aircraft_state(self, t_s: float, s: GuidanceInput, logged: tuple[float, ...]) -> None:
        """The aircraft state alone (/state, and /track once per `track_period_s`): what is
        logged when no guidance flies (the take-off's direct control). The messages are
        encoded as the writer hands them to the SDK (`RunLogWriter.write_later`), once their
        values are known finite; a non-finite state is refused here, naming the field."""
        heading, roll, pitch, vs, fuel, flow, throttle, rpm = logged
        lat, lon, alt = s.lat_deg, s.lon_deg, s.alt_m
        values = (t_s, lat, lon, alt, s.tas_mps, hypot(s.v_north_mps, s.v_east_mps),
                  heading, roll, pitch, vs, fuel, flow, throttle, rpm)
        if isfinite(sum(values)):  # encode_state's own test
            self._later(_STATE, t_s, encode_state, (values,))
        else:
            self._write(_STATE, t_s, encode_state(values))
        if t_s >= self._next_track_s:
            self._next_track_s = t_s + self.track_period_s - 1e-9
            if isfinite(lat + lon + alt + heading):  # encode_track's own test
                self._later(_TRACK, t_s, encode_track, (t_s, lat, lon, alt, heading))
            else:
                self._write(_TRACK, t_s, encode_track(t_s, lat, lon, alt, heading))

    def supervisor(self, t_s: float, marking: dict, fired: str | None, phase: str,
                   sub_phase: str | None = None) -> None:
        """The supervisor's marking after a firing (or at start, or a sub-phase of TO or
        GO2LW)."""
        t = max(t_s, 0.0)
        self.log.write(Topic.SUPERVISOR, t, {"time_s": t, "marking": marking, "fired": fired,
                                             "phase": phase, "sub_phase": sub_phase})

    def awareness(self, t_s: float, estimate_log: Mapping[str, Any]) -> None:
        """The awareness estimate (schema bench.Awareness)."""
        self._write(_AWARENESS, t_s, self._awareness.encode({**estimate_log, "time_s": t_s}))

    def plan(self, t_s: float, act: ActivePlan, *, status: str, nodes_developed: int,
             first_admissible_g: float, best_g: float, planner: str | None = None) -> None:
        """A plan taking over (the initial one at 0 s): /plan and its path on /map/plan;
        `planner` the external planner that made it (None: the built-in one, not written)."""
        g = next((g for g in (act.plan.g, act.ev.g) if math.isfinite(g)), None)
        extra = {} if planner is None else {"planner": planner}
        self.log.write(Topic.PLAN, t_s, {**extra,
            "time_s": t_s, "plan_index": act.index, "reason": act.reason,
            "algorithm": self.algorithm, "status": status, "path": list(act.plan.node_ids),
            "durations_s": list(act.plan.durations_s), "speeds_mps": list(act.ev.leg_tas_mps),
            "fuel_kg": list(act.ev.leg_fuel_kg), "g": g,
            "statistics": {"nodes_developed": nodes_developed,
                           "first_admissible_g": finite_or_none(first_admissible_g),
                           "best_g": finite_or_none(best_g)}})
        self.log.write(Topic.MAP_PLAN, t_s, geojson_message(path_features(
            [(w.name, w.lat_deg, w.lon_deg) for w in act.fp.waypoints])))

    def danger_zones(self, t_s: float,
                     zones: Iterable[tuple[str, float, float, float]]) -> None:
        """Every zone known at `t_s`: (id, lat deg, lon deg, radius m)."""
        self.log.write(Topic.MAP_DANGER_ZONES, t_s, geojson_message(danger_zone_features(
            list(zones))))

    def known_zones(self, t_s: float, mission: Mission) -> None:
        """The map of every zone of `mission` (mission ENU centres drawn at lat/lon)."""
        self.danger_zones(t_s, [(z.id, *self._geodetic(z.centre_m), z.radius_m)
                                for z in mission.zones])

    def _geodetic(self, pos_m: tuple[float, ...]) -> tuple[float, float]:
        """(lat deg, lon deg) of a mission ENU position."""
        lat, lon, _ = self.frame.to_geodetic(pos_m[0], pos_m[1], 0.0)
        return float(lat), float(lon)

    def mission(self, t_s: float, reason: str, mission: Mission) -> None:
        """The mission as known on board (at the start and after every change): what the
        report reads for waypoints, windows and the reserve."""
        frame, geodetic = self.frame, self._geodetic
        waypoints = []
        for k, n in enumerate(mission.nodes):
            lat, lon = geodetic(n.pos_m)
            waypoints.append({"id": n.id, "type": n.type.value, "lat_deg": lat, "lon_deg": lon,
                              "alt_m": float(n.pos_m[2]),
                              "window_s": [finite_or_none(w) for w in mission.windows_s[k]],
                              "in_station_range": bool(n.in_station_range)})
        self.log.write(Topic.MISSION, t_s, {
            "time_s": t_s, "reason": reason,
            "origin": {"lat_deg": frame.lat0_deg, "lon_deg": frame.lon0_deg},
            "waypoints": waypoints,
            "subsets": [{"id": s.id, "nodes": list(s.node_ids), "disjunctive": s.disjunctive,
                         "successors": list(s.successors)} for s in mission.subsets],
            "objectives": [{"id": o.id, "profit": o.profit, "entry": o.entry_subset,
                            "exit": o.exit_subset,
                            "window_s": [finite_or_none(w) for w in o.window_s]}
                           for o in mission.objectives],
            "zones": [{"id": z.id, **dict(zip(("lat_deg", "lon_deg"), geodetic(z.centre_m),
                                              strict=True)),
                       "radius_m": z.radius_m, "kill_rate_per_s": z.kill_rate_per_s}
                      for z in mission.zones],
            "wind_en_mps": [float(v) for v in mission.wind_mps],
            "reserve_kg": mission.reserve_fuel_kg,
            "costs": {"price": mission.costs.price, "fuel_per_kg": mission.costs.fuel_per_kg,
                      "time_per_s": mission.costs.time_per_s},
            "aircraft": self.aircraft})

    # ----- the verdict -----------------------------------------------------------------------
    def comparison(self, t_s: float, leg_index: int, row: Mapping[str, Any]) -> None:
        """One leg's planned-against-flown row (schema bench.LegComparison)."""
        self.log.write(Topic.COMPARISON, t_s, {
            "time_s": t_s, "leg_index": leg_index,
            **{key: (finite_or_none(v) if isinstance(v, float) else v)
               for key, v in row.items() if key not in ("plan", "cut")}})

    def check(self, t_s: float, check: Mapping[str, Any]) -> None:
        """One acceptance check (schema bench.Check)."""
        self.log.write(Topic.CHECKS, t_s, {"time_s": t_s, **{
            k: finite_or_none(v) if isinstance(v, float) else v for k, v in check.items()}})
