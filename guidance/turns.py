"""The steady wind a timed flight plan implies (for the turn radius of a plan that gives none).

The fly-by turns themselves are `planner.flight_path`'s circles over the ground, one geometry
for the planner and guidance.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from guidance.settings import MAX_IMPLIED_WIND_TAS_FRAC


def _unit(course_rad: float) -> np.ndarray:
    return np.array([math.sin(course_rad), math.cos(course_rad)])


def plan_wind_en_mps(courses_rad: Sequence[float], ground_speeds_mps: Sequence[float],
                     tas_mps: Sequence[float], *, tol_mps: float = 0.5) -> tuple[float, float]:
    """The steady wind (east, north, m/s) that makes every leg's ground speed on its course
    the wind triangle of its TAS: |gs u - w| = tas, linear in (w, |w|^2) by least squares.
    Calm (0, 0) when fewer than three legs, courses too alike to tell, or a residual above
    `tol_mps` (the times were not made from one wind)."""
    if len(courses_rad) < 3:
        return (0.0, 0.0)
    g = np.array([gs * _unit(c) for c, gs in zip(courses_rad, ground_speeds_mps, strict=True)])
    v = np.asarray(tas_mps, float)
    # |g|^2 - 2 g.w + |w|^2 = tas^2  ->  [-2 g_e, -2 g_n, 1] (w_e, w_n, c) = tas^2 - |g|^2
    a = np.column_stack([-2.0 * g[:, 0], -2.0 * g[:, 1], np.ones(len(g))])
    b = v**2 - np.sum(g * g, axis=1)
    if np.linalg.matrix_rank(a, tol=1e-6 * float(np.abs(a).max())) < 3:
        return (0.0, 0.0)
    sol = np.linalg.lstsq(a, b, rcond=None)[0]
    w = sol[:2]
    residual = np.abs(np.hypot(*(g - w).T) - v)
    too_strong = float(np.hypot(*w)) >= MAX_IMPLIED_WIND_TAS_FRAC * float(v.min())
    if float(residual.max()) > tol_mps or too_strong:
        return (0.0, 0.0)
    return (float(w[0]), float(w[1]))
