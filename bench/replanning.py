"""Replanning in flight, as functions of data: an event's change to the mission, the search
calls, and the flight plan of a plan in any mission (including waypoints that events added and
the IW itself). The planning logic is the planner's: the start state mid-leg is
`planner.replan.state_mid_leg` (with `Measured`), the fallback's mission
`planner.changes.landing_only`, zone geometry `planner.geometry`."""

from __future__ import annotations

import math

import numpy as np

from bench.detour import detour_vertices, polyline_lengths_m
from bench.events import Event
from bench.mission_build import wind_from_to_en_mps
from guidance.flight_plan import FlightPlan, LegTarget, Waypoint
from guidance.frames import LocalFrame
from planner import changes, geometry
from planner.evaluate import Evaluation
from planner.mission import DangerZone, Mission, Node, NodeType, Objective
from planner.performance import PerformanceModel
from planner.plan import Plan, PlanState
from planner.search import SearchResult, search


def apply_event(mission: Mission, event: Event, frame: LocalFrame) -> Mission:
    """The mission after an operator or payload event (threat, objective, window, wind)."""
    if event.type == "threat":
        e, n, _ = frame.to_enu(event.lat_deg, event.lon_deg, 0.0)
        return changes.add_threat(mission, DangerZone(event.id, (float(e), float(n), 0.0),
                                                      event.radius_m, event.kill_rate_per_s))
    if event.type == "objective":
        def node(w, kind: NodeType) -> Node:
            e, n, _ = frame.to_enu(w.lat_deg, w.lon_deg, 0.0)
            return Node(w.id, kind, (float(e), float(n), w.alt_m), (-math.inf, math.inf),
                        w.in_station_range)
        ob = Objective(event.id, event.profit, f"W_{event.id}_ENO", f"W_{event.id}_EXO",
                       event.window_s)
        return changes.add_objective(
            mission, ob, entry=tuple(node(w, NodeType.ENO) for w in event.entry),
            exit=tuple(node(w, NodeType.EXO) for w in event.exit),
            reachable_from=event.reachable_from, leads_to=event.leads_to)
    if event.type == "time_window":
        return changes.set_window(mission, event.waypoint, event.window_s)
    if event.type == "wind":
        return changes.set_wind(mission, wind_from_to_en_mps(event.wind_from_deg,
                                                             event.wind_mps))
    return mission


def plan_to_nearest_landing(mission: Mission, state: PlanState, perf: PerformanceModel,
                            algorithm: str, budget_nodes: int) -> tuple[Mission, SearchResult]:
    """Fallback: from the start node straight to a landing waypoint (any LW), best such plan;
    with the mission in which the start node leads to the landing waypoints only."""
    direct = changes.landing_only(mission, state.node_id)
    return direct, search(direct, state, perf, algorithm, budget_nodes=budget_nodes,
                          bound0=math.inf)


def replan(mission: Mission, state: PlanState, perf: PerformanceModel, algorithm: str,
           budget_nodes: int) -> SearchResult:
    """A replan: any admissible plan is better than none in flight (BOUND starts at +inf)."""
    return search(mission, state, perf, algorithm, budget_nodes=budget_nodes, bound0=math.inf)


def flight_plan_of(frame: LocalFrame, mission: Mission, plan: Plan, ev: Evaluation, *,
                   mission_start_sim_s: float, first: tuple[float, float, float] | None = None
                   ) -> tuple[FlightPlan, tuple[int, ...]]:
    """Guidance's flight plan of `plan` in `mission` (geodetic waypoints from the mission's ENU
    positions; a bypassed leg becomes fly-by vertices round its zones) and, for each of its legs,
    the plan leg it belongs to. `first` (lat deg, lon deg, alt m) replaces waypoint 0 (the
    aircraft's actual position when a replan takes over). Arrival times on the simulation
    clock; a bypassed leg's time is shared among its pieces in proportion to their lengths."""
    def geodetic(e: float, n: float) -> tuple[float, float]:
        lat, lon, _ = frame.to_geodetic(e, n, 0.0)
        return float(lat), float(lon)

    nodes = [np.asarray(mission.node(nid).pos_m, dtype=float) for nid in plan.node_ids]
    wps = [Waypoint(plan.node_ids[0], *first) if first is not None
           else Waypoint(plan.node_ids[0], *geodetic(*nodes[0][:2]), float(nodes[0][2]))]
    legs: list[LegTarget] = []
    leg_of: list[int] = []
    for k, tas in enumerate(ev.leg_tas_mps):
        p, q = nodes[k], nodes[k + 1]
        vs = ev.leg_climb_rate_mps[k]
        climb, descent = (vs if vs > 0 else 2.5), (-vs if vs < 0 else 2.5)
        t_from = mission_start_sim_s + ev.arrival_s[k]
        t_to = mission_start_sim_s + ev.arrival_s[k + 1]
        vertices = detour_vertices(p, q, mission.zones) if plan.bypass[k] else []
        pts = [tuple(p[:2]), *vertices, tuple(q[:2])]
        lengths = polyline_lengths_m(pts)
        total = sum(lengths)
        elapsed = 0.0
        dest = plan.node_ids[k + 1]
        for i, length in enumerate(lengths):
            elapsed += length
            last = i == len(lengths) - 1
            name = dest if last else f"{dest}~{i + 1}"
            wps.append(Waypoint(name, *geodetic(*pts[i + 1]), float(q[2])))
            legs.append(LegTarget(tas_mps=tas,
                                  arrival_time_s=t_from + (t_to - t_from) * elapsed / total,
                                  climb_rate_mps=climb, descent_rate_mps=descent))
            leg_of.append(k)
    return FlightPlan(tuple(wps), tuple(legs)), tuple(leg_of)


def predicted_position(frame: LocalFrame, lat_deg: float, lon_deg: float, alt_m: float,
                       v_east_mps: float, v_north_mps: float, ahead_s: float
                       ) -> tuple[float, float, float]:
    """Mission ENU position `ahead_s` from now at the present ground velocity (straight line)."""
    e, n, _ = frame.to_enu(lat_deg, lon_deg, 0.0)
    return (float(e + v_east_mps * ahead_s), float(n + v_north_mps * ahead_s), float(alt_m))


def exposure_rate_per_s(mission: Mission, e_m: float, n_m: float, alt_m: float) -> float:
    """Sum of the kill rates (1/s) of the mission's zones containing the flown point (ENU m)."""
    return geometry.exposure_rate_per_s(mission.zones, (e_m, n_m, alt_m))
