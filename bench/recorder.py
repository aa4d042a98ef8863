"""The recorder: the only writer of the run's log (MCAP topics) and of its records (events and
replans as `bench run --json` prints them). Every other part of the bench tells it what happened;
none writes the log itself."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

from bench.mcaplog import (
    LogLevel,
    RunLogWriter,
    Topic,
    danger_zone_features,
    geojson_message,
    location_fix,
    log_message,
    path_features,
)
from bench.onboard.active_plan import ActivePlan
from bench.onboard.records import ReplanRecord
from guidance.guide import GuidanceInput, Setpoints


def finite_or_none(x: float | None) -> float | None:
    """The log's and the JSON's policy for numbers: non-finite values are written as null."""
    return None if x is None or not math.isfinite(x) else float(x)


class Recorder:
    """Writes one run's log and keeps its records; times are mission seconds."""

    def __init__(self, log: RunLogWriter, *, algorithm: str):
        self.log = log
        self.algorithm = algorithm
        self.events: list[dict[str, Any]] = []
        self.replans: list[ReplanRecord] = []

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
    def state(self, t_s: float, s: GuidanceInput, heading_rad: float, roll_rad: float,
              pitch_rad: float, vs_mps: float, fuel_kg: float, fuel_flow_kg_s: float,
              throttle: float, rpm: float, sp: Setpoints, leg_names: tuple[str, str]) -> None:
        """The aircraft state, the track and the set-points at mission time `t_s`."""
        self.log.write(Topic.STATE, t_s, {
            "time_s": t_s, "lat_deg": s.lat_deg, "lon_deg": s.lon_deg, "alt_m": s.alt_m,
            "tas_mps": s.tas_mps, "gs_mps": math.hypot(s.v_north_mps, s.v_east_mps),
            "heading_rad": heading_rad, "roll_rad": roll_rad, "pitch_rad": pitch_rad,
            "vs_mps": vs_mps, "fuel_kg": fuel_kg, "fuel_flow_kg_s": fuel_flow_kg_s,
            "throttle": throttle, "rpm": rpm})
        self.log.write(Topic.TRACK, t_s, location_fix(t_s, s.lat_deg, s.lon_deg, s.alt_m,
                                                      heading_rad=heading_rad))
        self.log.write(Topic.SETPOINTS, t_s, {
            "time_s": t_s, "leg_from": leg_names[0], "leg_to": leg_names[1],
            "tas_mps": sp.tas_mps, "alt_m": sp.altitude_m, "course_rad": sp.course_rad,
            "roll_rad": sp.bank_rad, "xtrack_m": sp.xtrack_m})

    def supervisor(self, t_s: float, marking: dict, fired: str | None, phase: str) -> None:
        """The supervisor's marking after a firing (or at start)."""
        t = max(t_s, 0.0)
        self.log.write(Topic.SUPERVISOR, t, {"time_s": t, "marking": marking, "fired": fired,
                                             "phase": phase})

    def awareness(self, t_s: float, estimate_log: Mapping[str, Any]) -> None:
        """The awareness estimate (schema bench.Awareness)."""
        self.log.write(Topic.AWARENESS, t_s, {**estimate_log, "time_s": t_s})

    def plan(self, t_s: float, act: ActivePlan, *, status: str, nodes_developed: int,
             first_admissible_g: float, best_g: float) -> None:
        """A plan taking over (the initial one at 0 s): /plan and its path on /map/plan."""
        g = next((g for g in (act.plan.g, act.ev.g) if math.isfinite(g)), 0.0)
        self.log.write(Topic.PLAN, t_s, {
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

    # ----- the verdict -----------------------------------------------------------------------
    def comparison(self, t_s: float, leg_index: int, row: Mapping[str, Any]) -> None:
        """One leg's planned-against-flown row (schema bench.LegComparison)."""
        self.log.write(Topic.COMPARISON, t_s, {
            "time_s": t_s, "leg_index": leg_index,
            **{key: (0.0 if v is None or (isinstance(v, float) and not math.isfinite(v))
                     else v) for key, v in row.items() if key not in ("plan", "cut")}})

    def check(self, t_s: float, check: Mapping[str, Any]) -> None:
        """One acceptance check (schema bench.Check)."""
        self.log.write(Topic.CHECKS, t_s, {"time_s": t_s, **check})
