"""From a validated scenario to the planner's mission (local ENU at the scenario's origin) and
from a plan to the flight plan guidance flies (geodetic waypoints, TAS, arrival times)."""

from __future__ import annotations

import math

from aircraft.calibrate import EMPTY_MASS_KG
from bench.scenario import Scenario
from guidance.flight_plan import FlightPlan, LegTarget, Waypoint
from guidance.frames import LocalFrame
from planner.evaluate import Evaluation
from planner.mission import Costs, DangerZone, Mission, Node, NodeType, Objective, Subset
from planner.plan import Plan, PlanState


def origin_frame(sc: Scenario) -> LocalFrame:
    """The mission's local frame: ENU at the scenario origin, on the ellipsoid."""
    return LocalFrame(sc.origin_lat_deg, sc.origin_lon_deg, 0.0)


def wind_east_north_mps(sc: Scenario) -> tuple[float, float]:
    """Air-mass velocity (towards east, north) of a wind blowing from `wind_from_deg`."""
    frm = math.radians(sc.wind_from_deg)
    return (-sc.wind_mps * math.sin(frm), -sc.wind_mps * math.cos(frm))


def build_mission(sc: Scenario) -> Mission:
    """The planner's mission: node positions in the origin's ENU frame (up = altitude)."""
    frame = origin_frame(sc)
    nodes = []
    for w in sc.waypoints:
        e, n, _ = frame.to_enu(w.lat_deg, w.lon_deg, 0.0)
        nodes.append(Node(w.id, NodeType[w.type], (float(e), float(n), w.alt_m), w.window_s,
                          w.in_station_range))
    zones = []
    for z in sc.zones:
        e, n, _ = frame.to_enu(z.lat_deg, z.lon_deg, 0.0)
        zones.append(DangerZone(z.id, (float(e), float(n), 0.0), z.radius_m, z.kill_rate_per_s))
    return Mission(
        tuple(nodes),
        tuple(Subset(s.id, s.nodes, s.disjunctive, s.successors) for s in sc.subsets),
        tuple(Objective(o.id, o.profit, o.entry, o.exit, o.window_s) for o in sc.objectives),
        tuple(zones), wind_east_north_mps(sc),
        Costs(price=sc.price, fuel_per_kg=sc.fuel_cost_per_kg, time_per_s=sc.time_cost_per_s),
        reserve_fuel_kg=sc.reserve_kg)


def initial_state(sc: Scenario) -> PlanState:
    """Planning state over the take-off waypoint, full loading."""
    tow = next(w for w in sc.waypoints if w.type == "TOW")
    return PlanState(tow.id, time_s=0.0, fuel_kg=sc.fuel_kg,
                     mass_kg=EMPTY_MASS_KG + sc.payload_kg + sc.fuel_kg)


def flight_plan(sc: Scenario, plan: Plan, ev: Evaluation, *, start_time_s: float) -> FlightPlan:
    """Guidance's flight plan of `plan`: its waypoints, the evaluator's TAS and climb rates, and
    arrival times (planned, shifted to the simulation clock)."""
    by_id = {w.id: w for w in sc.waypoints}
    wps = tuple(Waypoint(nid, by_id[nid].lat_deg, by_id[nid].lon_deg, by_id[nid].alt_m)
                for nid in plan.node_ids)
    legs = []
    for k, tas in enumerate(ev.leg_tas_mps):
        vs = ev.leg_climb_rate_mps[k]
        legs.append(LegTarget(tas_mps=tas, arrival_time_s=start_time_s + ev.arrival_s[k + 1],
                              climb_rate_mps=vs if vs > 0 else 2.5,
                              descent_rate_mps=-vs if vs < 0 else 2.5))
    return FlightPlan(wps, tuple(legs))
