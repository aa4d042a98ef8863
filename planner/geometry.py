"""Danger-zone geometry, planner's and bench's: zones are half-balls on the ground (centre m,
radius m); straight legs against them (segment/sphere intersection, the bypass arc of method B,
the flown detour round them) and points against them (inside, exposure rate, edge distance)."""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from planner.flight_path import leg_lengths_m

if TYPE_CHECKING:
    from planner.mission import DangerZone


def sphere_chord_params(
    p_m: np.ndarray, q_m: np.ndarray, centre_m: np.ndarray, radius_m: float
) -> tuple[float, float] | None:
    """Parameters 0 ≤ t1 < t2 ≤ 1 of the part of segment p→q inside the ball, or None."""
    d = q_m - p_m
    f = p_m - centre_m
    a = float(d @ d)
    b = 2.0 * float(f @ d)
    c = float(f @ f) - radius_m**2
    disc = b * b - 4.0 * a * c
    if a == 0.0 or disc <= 0.0:
        return None
    sq = np.sqrt(disc)
    t1 = max(0.0, (-b - sq) / (2.0 * a))
    t2 = min(1.0, (-b + sq) / (2.0 * a))
    if t2 <= t1:
        return None
    return t1, t2


def bypass_arc_m(chord_m: float, radius_m: float) -> float:
    """Arc on the sphere between the chord's ends: L = R·arccos((2R² − d²)/(2R²)) (paper §3.2)."""
    cos_alpha = (2.0 * radius_m**2 - chord_m**2) / (2.0 * radius_m**2)
    return float(radius_m * np.arccos(np.clip(cos_alpha, -1.0, 1.0)))


def course_unit(p_m: np.ndarray, q_m: np.ndarray) -> np.ndarray:
    """Horizontal unit vector (east, north) from p to q; zero vector for a vertical leg."""
    h = np.asarray(q_m[:2] - p_m[:2], dtype=float)
    n = float(np.hypot(h[0], h[1]))
    return h / n if n > 0 else np.zeros(2)


def inside_zone(zone: DangerZone, pos_m: tuple[float, float, float]) -> bool:
    """Whether the point (ENU, m) is strictly inside the zone's half-ball (centre on the ground)."""
    c = zone.centre_m
    d = math.sqrt((pos_m[0] - c[0]) ** 2 + (pos_m[1] - c[1]) ** 2 + (pos_m[2] - c[2]) ** 2)
    return d < zone.radius_m


def exposure_rate_per_s(zones: Sequence[DangerZone], pos_m: tuple[float, float, float]) -> float:
    """Σ λ (1/s) of the zones whose half-ball contains the point (ENU, m)."""
    total = 0.0
    for z in zones:
        if inside_zone(z, pos_m):
            total += z.kill_rate_per_s
    return total


def distance_to_zone_edge_m(zone_centre_en: tuple[float, float], radius_m: float,
                            e_m: float, n_m: float) -> float:
    """Horizontal distance (m) from the point to the zone's ground circle (< 0 inside)."""
    return float(np.hypot(e_m - zone_centre_en[0], n_m - zone_centre_en[1])) - radius_m


def leg_zone_fractions(
    p_m: np.ndarray, q_m: np.ndarray, ground_m: float, zones: Sequence[DangerZone]
) -> tuple[np.ndarray, float, np.ndarray]:
    """Straight leg p→q (3-D, m; `ground_m` its horizontal length) against the zones: fraction
    of the leg inside each zone, the ground length (m) with every fully crossed zone (both ends
    outside) bypassed by its arc (nan when none is), and the danger fractions left on it."""
    k = len(zones)
    frac, by_frac = np.zeros(k), np.zeros(k)
    ground = float(ground_m)
    length3 = float(np.linalg.norm(q_m - p_m))
    extra, crossed = 0.0, False
    for z, zone in enumerate(zones):
        tt = sphere_chord_params(p_m, q_m, np.asarray(zone.centre_m), zone.radius_m)
        if tt is None:
            continue
        frac[z] = tt[1] - tt[0]
        if tt[0] > 0.0 and tt[1] < 1.0:  # both ends outside: bypass possible (paper §3.2)
            chord = frac[z] * length3
            extra += bypass_arc_m(chord, zone.radius_m) - frac[z] * ground
            crossed = True
        else:
            by_frac[z] = frac[z]
    if not crossed:
        return frac, math.nan, by_frac
    by_ground = ground + extra
    return frac, by_ground, by_frac * (ground / by_ground)


def profile_zone_fractions(p_m: np.ndarray, q_m: np.ndarray, climb_frac: float,
                           zones: Sequence[DangerZone], *,
                           time_frac: float | None = None) -> np.ndarray:
    """Fraction of a leg's time inside each zone when it is flown climb-first (the vertical
    profile guidance flies): from p to the altitude of q over the first `climb_frac` of the
    ground track, then level to q; each phase at its constant ground speed, the vertical one
    lasting `time_frac` of the leg's time (default `climb_frac`: one speed over the leg)."""
    p, q = np.asarray(p_m, dtype=float), np.asarray(q_m, dtype=float)
    w = min(max(float(climb_frac), 0.0), 1.0)
    wt = w if time_frac is None else min(max(float(time_frac), 0.0), 1.0)
    c = p + w * (q - p)
    c[2] = q[2]
    out = np.zeros(len(zones))
    for z, zone in enumerate(zones):
        centre = np.asarray(zone.centre_m, dtype=float)
        for a, b, share in ((p, c, wt), (c, q, 1.0 - wt)):
            if share <= 0.0:
                continue
            tt = sphere_chord_params(a, b, centre, zone.radius_m)
            if tt is not None:
                out[z] += share * (tt[1] - tt[0])
    return out


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


# Flying method B's bypass. The paper prices a bypass as the arc on the sphere between the
# chord's ends (§3.2); the aircraft flies level, so it must stay outside the circle where the
# half-ball meets its altitude, radius sqrt(R^2 - h^2). The detour is the taut string around
# that circle (enlarged by a tracking margin): tangent from the leg's start, arc, tangent to the
# leg's end, with the arc replaced by a polygon whose sides are tangent to the circle, so that
# no side cuts it. A mission with `flown_bypass` prices exactly this polygon, flown with fly-by
# turns at its vertices.
def detour_vertices(p_m: np.ndarray, q_m: np.ndarray, zones: Sequence[DangerZone], *,
                    margin_rel: float = 0.03, margin_m: float = 300.0,
                    max_step_rad: float = math.radians(15.0)) -> list[tuple[float, float]]:
    """Horizontal (east, north) vertices to fly between p and q (3-D, m) around every zone that
    the straight leg crosses with both ends outside (the zones the planner bypasses); [] if none.
    Zones are taken in the order the leg meets them."""
    crossed = []
    for z in zones:
        tt = sphere_chord_params(p_m, q_m, np.asarray(z.centre_m, dtype=float), z.radius_m)
        if tt is not None and tt[0] > 0.0 and tt[1] < 1.0:
            crossed.append((tt[0], z))
    crossed.sort(key=lambda item: item[0])
    h = min(p_m[2], q_m[2])  # the lower end: the wider cross-section (conservative)
    out: list[tuple[float, float]] = []
    start = np.asarray(p_m[:2], dtype=float)
    end = np.asarray(q_m[:2], dtype=float)
    for _, z in crossed:
        if h >= z.radius_m:
            continue
        c = np.asarray(z.centre_m[:2], dtype=float)
        r = math.sqrt(z.radius_m ** 2 - h ** 2) * (1.0 + margin_rel) + margin_m
        ds, de = np.linalg.norm(start - c), np.linalg.norm(end - c)
        if ds <= r or de <= r:
            continue  # an end inside the enlarged circle: no taut detour; leave it to guidance
        # the side of the detour: where the straight line passes relative to the centre
        d = end - start
        side = 1.0 if (d[0] * (c[1] - start[1]) - d[1] * (c[0] - start[0])) > 0 else -1.0
        a_s = math.atan2(start[1] - c[1], start[0] - c[0])
        a_e = math.atan2(end[1] - c[1], end[0] - c[0])
        # tangent points: rotate from the direction of the external point by acos(r/d) towards
        # the detour's side (side = +1: counter-clockwise round the centre)
        t1 = a_s + side * math.acos(r / ds)
        t2 = a_e - side * math.acos(r / de)
        sweep = _wrap(t2 - t1)
        if sweep * side < 0:
            sweep += side * 2.0 * math.pi
        n = max(1, math.ceil(abs(sweep) / max_step_rad))
        half = sweep / (2 * n)
        rv = r / math.cos(half)
        for k in range(n):
            a = t1 + (2 * k + 1) * half
            out.append((float(c[0] + rv * math.cos(a)), float(c[1] + rv * math.sin(a))))
        start = np.array(out[-1])
    return out

@dataclass(frozen=True)
class Detour:
    """A leg's flown bypass: its horizontal polyline from p to q (m), its length along the
    fly-by path (turns at its vertices, none at its ends), the zones it goes round, and its
    first and last segments (unit direction, length) for the turns at p and q."""

    points_en: np.ndarray
    ground_m: float
    detoured: np.ndarray  # bool per zone
    u_start: np.ndarray
    d_start_m: float
    u_end: np.ndarray
    d_end_m: float


def flown_detour(p_m: np.ndarray, q_m: np.ndarray, zones: Sequence[DangerZone],
                 turn_radius_m: float) -> Detour | None:
    """The detour guidance flies round the zones leg p->q crosses (`detour_vertices`, fly-by
    turns of `turn_radius_m` at its vertices), or None when there is none."""
    vertices, detoured = _detour_with_zones(p_m, q_m, zones)
    if not vertices:
        return None
    pts = np.array([tuple(p_m[:2]), *vertices, tuple(q_m[:2])], dtype=float)
    seg = np.diff(pts, axis=0)
    lengths = np.hypot(seg[:, 0], seg[:, 1])
    return Detour(pts, float(np.sum(leg_lengths_m(pts, turn_radius_m))), detoured,
                  seg[0] / lengths[0], float(lengths[0]), seg[-1] / lengths[-1],
                  float(lengths[-1]))


def _detour_with_zones(p_m, q_m, zones):
    vertices = detour_vertices(p_m, q_m, zones)
    detoured = np.zeros(len(zones), dtype=bool)
    if vertices:
        for z, zone in enumerate(zones):
            if detour_vertices(p_m, q_m, [zone]):
                detoured[z] = True
    return vertices, detoured


def polyline_lengths_m(points: list[tuple[float, float]]) -> list[float]:
    """Lengths of the successive segments of a horizontal polyline (m)."""
    return [math.dist(a, b) for a, b in itertools.pairwise(points)]
