"""A plan as guidance flies it: geodetic fly-by waypoints from the mission's ENU positions, a
bypassed leg as vertices round its zones, and per leg the TAS, arrival time and climb rates."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np

from guidance.flight_plan import FlightPlan, LegTarget, Waypoint
from guidance.frames import LocalFrame
from guidance.path import path_leg_lengths_m
from planner.evaluate import Evaluation
from planner.geometry import detour_vertices, polyline_lengths_m
from planner.mission import Mission
from planner.plan import Plan


def flight_plan_of(frame: LocalFrame, mission: Mission, plan: Plan, ev: Evaluation, *,
                   mission_start_sim_s: float, first: tuple[float, float, float] | None = None,
                   start_course_rad: float | None = None
                   ) -> tuple[FlightPlan, tuple[int, ...]]:
    """Guidance's flight plan of `plan` in `mission` (geodetic waypoints from the mission's ENU
    positions; a bypassed leg becomes fly-by vertices round its zones; the fly-by turns at the
    mission's radius, the one the planner priced) and, for each of its legs,
    the plan leg it belongs to. `first` (lat deg, lon deg, alt m) replaces waypoint 0 (the
    aircraft's actual position when a replan takes over) and `start_course_rad` its ground
    track there: the plan then begins with the turn onto its first leg that the planner
    priced from the predicted state. Arrival times on the simulation
    clock; a bypassed leg's time is shared among its pieces in proportion to their lengths
    along the flown path."""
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
        command = ev.leg_climb_command_mps[k] if ev.leg_climb_command_mps else vs
        climb, descent = (command if vs > 0 else 2.5), (-vs if vs < 0 else 2.5)
        vertical = plan.vertical_tas_of(k)  # a split leg's climb or descent TAS
        vertical_tas = float(vertical) if np.isfinite(vertical) and vs != 0 else None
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
                                  climb_rate_mps=climb, descent_rate_mps=descent,
                                  vertical_tas_mps=vertical_tas if i == 0 else None))
            leg_of.append(k)
    fp = FlightPlan(tuple(wps), tuple(legs), turn_radius_m=mission.turn_radius_m,
                    start_course_rad=start_course_rad)
    return _times_along_the_path(fp, tuple(leg_of), ev, mission_start_sim_s), tuple(leg_of)


def _times_along_the_path(fp: FlightPlan, leg_of: tuple[int, ...], ev: Evaluation,
                          mission_start_sim_s: float) -> FlightPlan:
    """`fp` with each plan leg's time shared among its pieces in proportion to their lengths
    along the fly-by path guidance flies (a detour's pieces are cut by their turns unevenly)."""
    if all(a != b for a, b in itertools.pairwise(leg_of)):
        return fp  # no leg in pieces: the plan's own arrival times
    lengths = path_leg_lengths_m(fp, fp.turn_radius_m or 0.0)
    legs = []
    for i, leg in enumerate(fp.legs):
        k = leg_of[i]
        mine = [j for j, kk in enumerate(leg_of) if kk == k]
        share = sum(lengths[j] for j in mine if j <= i) / sum(lengths[j] for j in mine)
        t_from = mission_start_sim_s + ev.arrival_s[k]
        t_to = mission_start_sim_s + ev.arrival_s[k + 1]
        legs.append(dataclasses.replace(leg, arrival_time_s=t_from + (t_to - t_from) * share))
    return dataclasses.replace(fp, legs=tuple(legs))
