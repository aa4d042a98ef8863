"""The operator's and the payload's messages as changes of the mission known on board (a new
threat, a new objective, a time window moved, a wind forecast); an abort changes nothing here:
the supervisor sends the aircraft home."""

from __future__ import annotations

import math

from bench.scenario.events import (
    Event,
    ObjectiveEvent,
    ThreatEvent,
    TimeWindowEvent,
    WindEvent,
)
from bench.scenario.mission import threat_zone, wind_from_to_en_mps
from guidance.frames import LocalFrame
from planner import changes
from planner.mission import Mission, Node, NodeType, Objective


def mission_after(mission: Mission, event: Event, frame: LocalFrame) -> Mission:
    """The mission after an operator or payload event (threat, objective, window, wind)."""
    if isinstance(event, ThreatEvent):
        return changes.add_threat(mission, threat_zone(event, frame))
    if isinstance(event, ObjectiveEvent):
        def node(w, kind: NodeType) -> Node:
            e, n, _ = frame.to_enu(w.lat_deg, w.lon_deg, 0.0)
            return Node(w.id, kind, (float(e), float(n), w.alt_m), (-math.inf, math.inf),
                        w.in_station_range)
        ob = Objective(event.id, event.profit, event.entry_subset_id, event.exit_subset_id,
                       event.window_s)
        return changes.add_objective(
            mission, ob, entry=tuple(node(w, NodeType.ENO) for w in event.entry),
            exit=tuple(node(w, NodeType.EXO) for w in event.exit),
            reachable_from=event.reachable_from, leads_to=event.leads_to)
    if isinstance(event, TimeWindowEvent):
        return changes.set_window(mission, event.waypoint, event.window_s)
    if isinstance(event, WindEvent):
        return changes.set_wind(mission, wind_from_to_en_mps(event.wind_from_deg,
                                                             event.wind_mps))
    return mission
