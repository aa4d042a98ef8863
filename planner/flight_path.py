"""The one path geometry of the planner and of guidance: straight legs joined by fly-by turns.

A fly-by turn at a waypoint is the circular fillet tangent to the inbound and outbound legs:
radius R, course change dchi, lead R tan(|dchi| / 2) before the waypoint along the inbound leg,
arc R |dchi|. A waypoint is *reached* at the middle of its turn (the closest approach), so a
leg runs from the middle of one turn to the middle of the next: its length is the straight
distance less both leads plus both half arcs. The planner prices these lengths, and guidance
flies these circles over the ground (planar ENU, courses from true north, clockwise).

R is the mission's turn radius, `turn_radius_m(speed, bank)`, taken at the highest ground
speed the aircraft may have (top of its speed band plus the wind) so that every planned speed
can fly it within the bank limit. Where a leg is too short for both of its turns at that
radius, the radius at a waypoint shrinks until each lead uses at most `LEAD_FRACTION_MAX` of
either adjacent leg: the same rule on both sides, so that both draw the same path.

This module is a leaf: it imports nothing of the planner, guidance or the bench.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

G0_MPS2 = 9.80665
#: A turn's lead takes at most this fraction of either adjacent leg (both leads of a leg then
#: fit in it): beyond it the radius at that waypoint is reduced.
LEAD_FRACTION_MAX = 0.5
#: A course change below this is flown straight through (no turn), rad.
STRAIGHT_THROUGH_RAD = 1e-6


def turn_radius_m(ground_speed_mps: float, bank_rad: float) -> float:
    """Radius of a coordinated level turn over the ground at this speed and bank (m)."""
    return ground_speed_mps**2 / (G0_MPS2 * math.tan(bank_rad))


def course_change_rad(u_in: Sequence[float], u_out: Sequence[float]) -> float:
    """Signed course change from unit vector u_in to u_out (east, north): positive to the right
    (clockwise, as courses count), in (-pi, pi]."""
    cross = u_in[1] * u_out[0] - u_in[0] * u_out[1]  # north x east: clockwise positive
    dot = u_in[0] * u_out[0] + u_in[1] * u_out[1]
    return math.atan2(cross, dot)


@dataclass(frozen=True)
class Fillet:
    """Fly-by turn at one waypoint (m, rad): the radius flown, the signed course change
    (positive right), where it starts before the waypoint, and its arc length."""

    radius_m: float
    change_rad: float
    lead_m: float
    arc_m: float

    @property
    def shortening_m(self) -> float:
        """How much shorter each of the two adjacent legs is than its straight distance to the
        waypoint: lead less half the arc (m)."""
        return self.lead_m - 0.5 * self.arc_m


NO_TURN = Fillet(0.0, 0.0, 0.0, 0.0)


def fillet(u_in: Sequence[float], u_out: Sequence[float], d_in_m: float, d_out_m: float,
           radius_m: float) -> Fillet:
    """The fly-by turn between an inbound leg of direction u_in and length d_in_m and an
    outbound one (u_out, d_out_m) at the mission's turn radius, reduced where the legs are too
    short for its lead (`LEAD_FRACTION_MAX`)."""
    change = course_change_rad(u_in, u_out)
    if radius_m <= 0.0 or abs(change) < STRAIGHT_THROUGH_RAD:
        return NO_TURN
    half_tan = math.tan(0.5 * abs(change))
    room = LEAD_FRACTION_MAX * min(d_in_m, d_out_m)
    radius = min(radius_m, room / half_tan)
    return Fillet(radius, change, radius * half_tan, radius * abs(change))


def fillets(points_en: np.ndarray, radius_m: float) -> list[Fillet]:
    """The turn at every waypoint of a horizontal polyline (n, 2): none at either end."""
    p = np.asarray(points_en, dtype=float)[:, :2]
    d = np.diff(p, axis=0)
    lengths = np.hypot(d[:, 0], d[:, 1])
    units = d / lengths[:, None]
    out = [NO_TURN]
    for k in range(1, len(p) - 1):
        out.append(fillet(units[k - 1], units[k], float(lengths[k - 1]), float(lengths[k]),
                          radius_m))
    out.append(NO_TURN)
    return out


def leg_lengths_m(points_en: np.ndarray, radius_m: float) -> np.ndarray:
    """Length of each leg of the fly-by path through the waypoints (n, 2): from the middle of
    one turn to the middle of the next (m)."""
    p = np.asarray(points_en, dtype=float)[:, :2]
    d = np.diff(p, axis=0)
    straight = np.hypot(d[:, 0], d[:, 1])
    cut = np.array([f.shortening_m for f in fillets(p, radius_m)])
    return straight - cut[:-1] - cut[1:]


@dataclass(frozen=True)
class TurnArc:
    """A fly-by turn's circle in the frame of its waypoint (at the origin): centre (east, north,
    m), radius, direction (+1 right / clockwise, -1 left), and the bearing of its start and its
    sweep (rad, bearings from the centre clockwise from north)."""

    centre_en: tuple[float, float]
    radius_m: float
    direction: float
    start_bearing_rad: float
    sweep_rad: float

    @property
    def length_m(self) -> float:
        """Arc length (m)."""
        return self.radius_m * self.sweep_rad


def turn_arc(u_in: Sequence[float], turn: Fillet) -> TurnArc:
    """The circle of `turn` with the waypoint at the origin, reached along u_in."""
    ux, uy = float(u_in[0]), float(u_in[1])
    side = math.copysign(1.0, turn.change_rad)
    start = (-turn.lead_m * ux, -turn.lead_m * uy)
    right = (uy, -ux)  # right normal of the inbound direction
    centre = (start[0] + side * turn.radius_m * right[0],
              start[1] + side * turn.radius_m * right[1])
    bearing = math.atan2(start[0] - centre[0], start[1] - centre[1])
    return TurnArc(centre, turn.radius_m, side, bearing, abs(turn.change_rad))


@dataclass(frozen=True)
class ArcPosition:
    """Where a point is against a turn arc: distance flown along it from its start (m, may be
    negative or beyond its end), cross-track (m, positive right of the path), and the path's
    course at the closest point (rad from north)."""

    along_m: float
    xtrack_m: float
    course_rad: float


def arc_position(arc: TurnArc, east_m: float, north_m: float) -> ArcPosition:
    """Locate (east, north) against `arc` (scalar arithmetic: guidance calls it every step)."""
    de, dn = east_m - arc.centre_en[0], north_m - arc.centre_en[1]
    r = math.hypot(de, dn)
    bearing = math.atan2(de, dn) if r > 0 else arc.start_bearing_rad
    swept = arc.direction * (bearing - arc.start_bearing_rad)
    swept = (swept + math.pi) % (2.0 * math.pi) - math.pi  # in [-pi, pi)
    if swept < -0.5 * (2.0 * math.pi - arc.sweep_rad):  # nearer the end than the start
        swept += 2.0 * math.pi
    # clockwise round the centre is course = bearing + 90 deg; outside a right turn is left
    course = bearing + arc.direction * 0.5 * math.pi
    return ArcPosition(arc.radius_m * swept, -arc.direction * (r - arc.radius_m), course)


#: A start turn's radius shrinks until the first waypoint lies at least this factor outside
#: the turn circle's chord reach (the tangent from the circle then exists with room to spare).
START_REACH_FACTOR = 2.0


@dataclass(frozen=True)
class StartTurn:
    """The turn a new plan begins with: from the aircraft's course at the start point (the
    origin) onto the straight line to the first waypoint (m, rad). `arc` is in the start
    point's frame; `exit_en` is where the straight part begins."""

    arc: TurnArc | None
    exit_en: tuple[float, float]
    straight_m: float
    course_out_rad: float  # of the straight part

    @property
    def length_m(self) -> float:
        """Arc plus straight part (m)."""
        return (self.arc.length_m if self.arc is not None else 0.0) + self.straight_m

    @property
    def change_rad(self) -> float:
        """Signed course change of the turn (positive right)."""
        return 0.0 if self.arc is None else self.arc.direction * self.arc.sweep_rad


def start_turn(course_rad: float, target_en: Sequence[float], radius_m: float) -> StartTurn:
    """Turn at the mission's radius from `course_rad` (the ground track at the start point, the
    origin) towards the side of the first waypoint `target_en` until the track points at it,
    then straight to it; the radius shrinks when the waypoint is too close to be reached
    (`START_REACH_FACTOR`)."""
    tx, ty = float(target_en[0]), float(target_en[1])
    d = math.hypot(tx, ty)
    u0 = (math.sin(course_rad), math.cos(course_rad))
    change = course_change_rad(u0, (tx / d, ty / d)) if d > 0 else 0.0
    if radius_m <= 0.0 or abs(change) < STRAIGHT_THROUGH_RAD or d == 0.0:
        return StartTurn(None, (0.0, 0.0), d, math.atan2(tx, ty))
    side = math.copysign(1.0, change)
    # the waypoint must lie outside the circle: its chord from the start is 2 R sin|change|
    radius = min(radius_m, d / (START_REACH_FACTOR * 2.0 * max(math.sin(abs(change)), 1e-9)))
    centre = (side * radius * u0[1], -side * radius * u0[0])  # right normal of u0, times side
    qx, qy = tx - centre[0], ty - centre[1]
    dist = math.hypot(qx, qy)
    alpha = math.acos(min(1.0, radius / dist))
    b_exit = math.atan2(qx, qy) - side * alpha
    b_start = math.atan2(-centre[0], -centre[1])
    sweep = (side * (b_exit - b_start)) % (2.0 * math.pi)
    exit_en = (centre[0] + radius * math.sin(b_exit), centre[1] + radius * math.cos(b_exit))
    straight = math.sqrt(max(dist * dist - radius * radius, 0.0))
    course_out = math.atan2(tx - exit_en[0], ty - exit_en[1])
    return StartTurn(TurnArc(centre, radius, side, b_start, sweep), exit_en, straight, course_out)
