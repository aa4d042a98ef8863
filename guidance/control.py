"""Small helpers of the direct-control laws (take-off, landing, glide): angles and limits."""

from __future__ import annotations

import math


def wrap_rad(angle: float) -> float:
    """The angle in (-pi, pi] (rad)."""
    return math.atan2(math.sin(angle), math.cos(angle))


def clip(x: float, lo: float = -1.0, hi: float = 1.0) -> float:
    """x limited to [lo, hi] (a normalised command by default)."""
    return lo if x < lo else hi if x > hi else x
