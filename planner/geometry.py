"""Straight-leg geometry: segment/sphere intersection and the bypass arc of method B."""

from __future__ import annotations

import numpy as np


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
