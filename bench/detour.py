"""Flying method B's bypass: the detour of a leg around each danger zone it crosses, as fly-by
vertices outside the zone's cross-section at the leg's altitude.

The planner prices a bypass as the arc on the sphere between the chord's ends (paper §3.2);
the aircraft flies level, so it must stay outside the circle where the half-ball meets its
altitude, radius sqrt(R² − h²). The detour is the taut string around that circle (enlarged by
a tracking margin): tangent from the leg's start, arc, tangent to the leg's end, with the arc
replaced by a polygon whose sides are tangent to the circle, so that no side cuts it.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from planner.geometry import sphere_chord_params
from planner.mission import DangerZone


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def detour_vertices(p_m: np.ndarray, q_m: np.ndarray, zones: tuple[DangerZone, ...], *,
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


def polyline_lengths_m(points: list[tuple[float, float]]) -> list[float]:
    """Lengths of the successive segments of a horizontal polyline (m)."""
    return [math.dist(a, b) for a, b in itertools.pairwise(points)]
