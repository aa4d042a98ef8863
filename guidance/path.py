"""A flight plan's ground path as guidance flies it: each leg a straight line in the ENU frame
of its start waypoint, joined at each waypoint by the fly-by turn of `planner.flight_path` (the
geometry the planner prices), in the frame of that waypoint."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from guidance.flight_plan import FlightPlan, FlightPlanError
from guidance.frames import LocalFrame
from guidance.settings import MIN_LEG_M
from planner.flight_path import NO_TURN, Fillet, StartTurn, TurnArc, fillet, start_turn, turn_arc


@dataclass(frozen=True)
class PathLeg:
    """Leg i of the path, from waypoint i to i+1, in the frame of waypoint i: its straight
    line, the turn it ends with (at waypoint i+1, in that waypoint's frame), and its length from
    the middle of the turn at its start to the middle of the turn at its end (m)."""

    frame: LocalFrame
    end_en: np.ndarray  # waypoint i+1 in this leg's frame (east, north, up; up ignored)
    straight_m: float
    course_rad: float  # of the straight line, in this leg's frame
    turn_in: Fillet  # at waypoint i
    turn_out: Fillet  # at waypoint i+1
    arc_out: TurnArc | None  # the turn at waypoint i+1, in the frame of waypoint i+1
    length_m: float
    #: leg 0 of a plan that begins with a turn: that turn (in this leg's frame), and the line
    #: then runs from its exit
    entry: StartTurn | None = None

    @property
    def line_start_en(self) -> np.ndarray:
        """Where the straight line starts, in this leg's frame (m)."""
        if self.entry is None:
            return np.zeros(3)
        return np.array([self.entry.exit_en[0], self.entry.exit_en[1], 0.0])

    @property
    def line_m(self) -> float:
        """Straight part flown between the two turns (m)."""
        return self.straight_m - self.turn_in.lead_m - self.turn_out.lead_m


def plan_path(plan: FlightPlan, turn_radius_m: float) -> tuple[PathLeg, ...]:
    """The fly-by path of `plan` at the mission's turn radius (0: sharp corners, no turns)."""
    wps = plan.waypoints
    frames = [LocalFrame(w.lat_deg, w.lon_deg, 0.0) for w in wps[:-1]]
    ends = [f.to_enu(wps[i + 1].lat_deg, wps[i + 1].lon_deg, 0.0) for i, f in enumerate(frames)]
    straight = [float(math.hypot(e[0], e[1])) for e in ends]
    for i, d in enumerate(straight):
        if d < MIN_LEG_M:
            raise FlightPlanError(f"leg {wps[i].name}->{wps[i + 1].name}: shorter than "
                                  f"{MIN_LEG_M:g} m ({d:.3f} m)")
    entry = None
    if plan.start_course_rad is not None and turn_radius_m > 0.0:
        entry = start_turn(plan.start_course_rad, ends[0][:2], turn_radius_m)
        if entry.arc is None:
            entry = None
        else:  # leg 0's line runs from the turn's exit
            ends = [ends[0] - np.array([*entry.exit_en, 0.0]), *ends[1:]]
            straight[0] = entry.straight_m
    u_out = [np.array([e[0], e[1]]) / d for e, d in zip(ends, straight, strict=True)]
    # direction of leg i at its end, seen in the frame of waypoint i+1
    u_in = []
    for i in range(len(frames) - 1):
        if i == 0 and entry is not None:  # leg 0 arrives along its line from the entry exit
            lat, lon, _ = frames[0].to_geodetic(entry.exit_en[0], entry.exit_en[1], 0.0)
            back = frames[1].to_enu(lat, lon, 0.0)
        else:
            back = frames[i + 1].to_enu(wps[i].lat_deg, wps[i].lon_deg, 0.0)
        u_in.append(-np.array([back[0], back[1]]) / math.hypot(back[0], back[1]))
    turns = [NO_TURN]
    for i in range(len(frames) - 1):
        turns.append(fillet(u_in[i], u_out[i + 1], straight[i], straight[i + 1], turn_radius_m))
    turns.append(NO_TURN)
    legs = []
    for i, frame in enumerate(frames):
        t_in, t_out = turns[i], turns[i + 1]
        arc = turn_arc(u_in[i], t_out) if t_out.radius_m > 0 else None
        length = straight[i] - t_in.shortening_m - t_out.shortening_m
        end, first = ends[i], i == 0 and entry is not None
        if first:  # back to the leg frame's origin at waypoint 0; the entry turn comes first
            end = ends[0] + np.array([*entry.exit_en, 0.0])
            length += entry.length_m - entry.straight_m
        legs.append(PathLeg(frame, end, straight[i], math.atan2(ends[i][0], ends[i][1]),
                            t_in, t_out, arc, length, entry if first else None))
    return tuple(legs)


def path_leg_lengths_m(plan: FlightPlan, turn_radius_m: float) -> list[float]:
    """Length of each leg of the fly-by path, from turn middle to turn middle (m)."""
    return [leg.length_m for leg in plan_path(plan, turn_radius_m)]
