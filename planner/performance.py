"""The aircraft performance interface the planner consumes (agreed with the aircraft layer)."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike


@runtime_checkable
class PerformanceModel(Protocol):
    """Steady-flight performance in SI units: speeds m/s, altitude m, mass kg, flow kg/s."""

    def tas_limits_mps(self, alt_m: float, mass_kg: float) -> tuple[float, float]:
        """Level-flight true-airspeed band: (stall-margin minimum, maximum level speed)."""
        ...

    def fuel_flow_kg_s(
        self, tas_mps: ArrayLike, alt_m: float, mass_kg: float, vs_mps: float = 0.0
    ) -> np.ndarray:
        """Fuel flow in steady flight at climb rate vs_mps (negative = descent), vectorised."""
        ...

    def fuel_flow_slope(
        self, tas_mps: ArrayLike, alt_m: float, mass_kg: float, vs_mps: float = 0.0
    ) -> np.ndarray:
        """d(fuel flow)/d(tas) in kg/s per m/s, same shapes, for gradients."""
        ...

    def climb_rate_mps(self, tas_mps: float, alt_m: float, mass_kg: float) -> float:
        """Climb rate the vertical profile uses at this speed (positive)."""
        ...

    def descent_rate_mps(self, tas_mps: float, alt_m: float, mass_kg: float) -> float:
        """Descent rate the vertical profile uses (positive number, m/s down)."""
        ...


def flows(
    perf: PerformanceModel,
    tas_mps: np.ndarray,
    alt_m: np.ndarray,
    mass_kg: np.ndarray,
    vs_mps: np.ndarray,
    *,
    slope: bool = False,
) -> np.ndarray:
    """Fuel flow (kg/s) or its tas-slope per leg; one call when the model broadcasts."""
    fn = perf.fuel_flow_slope if slope else perf.fuel_flow_kg_s
    if getattr(perf, "broadcasts_arguments", False):
        return np.asarray(fn(tas_mps, alt_m, mass_kg, vs_mps), dtype=float)
    out = np.empty(len(tas_mps))
    for i in range(len(tas_mps)):
        out[i] = float(fn(tas_mps[i], float(alt_m[i]), float(mass_kg[i]), float(vs_mps[i])))
    return out


def profile_rate_mps(perf: PerformanceModel, tas_mps: float, alt_from_m: float,
                     alt_to_m: float, mass_kg: float) -> tuple[float, float]:
    """(rate m/s, positive; altitude m it is set at) of a leg's climb or descent from
    `alt_from_m` to `alt_to_m`: a climb at the smaller of the model's climb rates at its two
    ends, so that the rate and its power margin hold all the way up (for this turbocharged
    engine the low end, where the band's top is near, climbs worst); a descent at the
    model's descent rate at mid-altitude. The one rule of the planner, its evaluator and the
    flight plan's climb limits."""
    if alt_to_m > alt_from_m:
        return min((float(perf.climb_rate_mps(tas_mps, a, mass_kg)), a)
                   for a in (alt_from_m, alt_to_m))
    mid = 0.5 * (alt_from_m + alt_to_m)
    return float(perf.descent_rate_mps(tas_mps, mid, mass_kg)), mid
