"""Vertical profile of a leg: climb or descend at the leg's rate from its start, then level
at the next waypoint's altitude. The autopilot's altitude hold with its climb/descent-rate
limits flies exactly this profile; guidance only chooses the target and the limits."""

from __future__ import annotations

from dataclasses import dataclass

from guidance.flight_plan import LegTarget, Waypoint


@dataclass(frozen=True)
class VerticalCommand:
    """Altitude set-point and the rate limits that shape the climb or descent to it."""

    altitude_m: float
    climb_rate_max_mps: float
    descent_rate_max_mps: float
    captured: bool  # the leg's altitude has been reached: from here on the leg is level


def vertical_command(leg: LegTarget, end: Waypoint, alt_m: float, *, captured: bool,
                     capture_band_m: float = 3.0) -> VerticalCommand:
    """Target the leg's end altitude at the leg's climb/descent rate. `captured` says whether
    the altitude was already reached on this leg (the caller keeps it, per leg)."""
    return VerticalCommand(
        altitude_m=end.alt_m,
        climb_rate_max_mps=leg.climb_rate_mps,
        descent_rate_max_mps=leg.descent_rate_mps,
        captured=captured or abs(alt_m - end.alt_m) < capture_band_m,
    )
