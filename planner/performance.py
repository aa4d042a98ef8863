"""The aircraft performance interface the planner consumes (agreed with the aircraft layer)."""

from __future__ import annotations

from collections.abc import Callable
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


#: Flow and slope along TAS for phases fixed once: tas (m/s, shaped (..., phases)) -> (kg/s,
#: kg/s per m/s), same shape; a leading axis is a batch of TAS vectors
FlowCurves = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


class FreezesFlows(Protocol):
    """Optional extension of `PerformanceModel`: curves along TAS for phases whose altitude,
    mass and climb rate stay fixed (a path's legs during one speed optimisation), built once so
    that each evaluation costs a lookup, not a full model call."""

    def frozen_flows(self, alt_m: np.ndarray, mass_kg: np.ndarray,
                     vs_mps: np.ndarray) -> FlowCurves:
        """Callable tas (m/s, shaped (..., phases)) -> (fuel flow kg/s, d flow/d tas kg/s per
        m/s), same shape."""
        ...


def frozen_flows(perf: PerformanceModel, alt_m: np.ndarray, mass_kg: np.ndarray,
                 vs_mps: np.ndarray) -> FlowCurves:
    """Flow-and-slope curves of the phases (alt m, mass kg, climb rate m/s; equal-length arrays):
    the model's own `frozen_flows` when it has one, else its broadcasting
    `fuel_flow_and_slope`, else one call per phase (`flows`). Same numbers on every path."""
    own = getattr(perf, "frozen_flows", None)
    if own is not None:
        return own(alt_m, mass_kg, vs_mps)
    alt_m, mass_kg, vs_mps = (np.asarray(a, dtype=float) for a in (alt_m, mass_kg, vs_mps))
    both = getattr(perf, "fuel_flow_and_slope", None)
    if both is not None and getattr(perf, "broadcasts_arguments", False):
        def curves(tas_mps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            ff, sl = both(tas_mps, alt_m, mass_kg, vs_mps)
            return np.asarray(ff, dtype=float), np.asarray(sl, dtype=float)
        return curves

    def per_phase(tas_mps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        tas = np.asarray(tas_mps, dtype=float)
        if tas.ndim > 1:  # a batch of TAS vectors: one vector at a time
            rows = [per_phase(t) for t in tas.reshape(-1, tas.shape[-1])]
            return (np.array([r[0] for r in rows]).reshape(tas.shape),
                    np.array([r[1] for r in rows]).reshape(tas.shape))
        return (flows(perf, tas, alt_m, mass_kg, vs_mps),
                flows(perf, tas, alt_m, mass_kg, vs_mps, slope=True))
    return per_phase


def with_curvature(curves: FlowCurves, tas_mps: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(flow kg/s, slope kg/s per m/s, d slope/d TAS kg/s per (m/s)²) of frozen curves: their
    own `with_curvature` when they have one, else the slope's forward difference (1e-4 m/s)."""
    own = getattr(curves, "with_curvature", None)
    if own is not None:
        return own(tas_mps)
    ff, sl = curves(tas_mps)
    step = 1e-4
    return ff, sl, (curves(np.asarray(tas_mps, dtype=float) + step)[1] - sl) / step


def curve_values(curves: FlowCurves, tas_mps: np.ndarray) -> np.ndarray:
    """Flow, slope and d slope/d TAS stacked along a last axis of 3 (`with_curvature`): the
    curves' own `values` when they have one."""
    own = getattr(curves, "values", None)
    if own is not None:
        return own(tas_mps)
    return np.stack(with_curvature(curves, tas_mps), axis=-1)


def select_rows(curves: FlowCurves, rows: np.ndarray) -> FlowCurves:
    """Curves of some of the phases only (indices, in that order): their own `select` when
    they have one, else the full curves evaluated with the other phases at the rows' mean
    TAS and cut to the rows."""
    own = getattr(curves, "select", None)
    if own is not None:
        return own(rows)
    return _Rows(curves, np.asarray(rows, dtype=int))


class _Rows:
    """Some rows of curves that cannot select themselves (`select_rows`)."""

    def __init__(self, curves: FlowCurves, rows: np.ndarray):
        self._curves, self._rows = curves, rows
        self._size = int(rows.max()) + 1 if rows.size else 0

    def _full(self, tas_mps: np.ndarray) -> np.ndarray:
        tas = np.asarray(tas_mps, dtype=float)
        full = np.repeat(tas.mean(axis=-1, keepdims=True), self._size, axis=-1)
        full[..., self._rows] = tas
        return full

    def __call__(self, tas_mps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ff, sl = self._curves(self._full(tas_mps))
        return ff[..., self._rows], sl[..., self._rows]

    def with_curvature(self, tas_mps: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        out = with_curvature(self._curves, self._full(tas_mps))
        return tuple(a[..., self._rows] for a in out)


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


def profile_rates_mps(perf: PerformanceModel, tas_mps: np.ndarray, alt_from_m: np.ndarray,
                      alt_to_m: np.ndarray, mass_kg: np.ndarray) -> np.ndarray:
    """`profile_rate_mps` (rate m/s, positive) of several legs that change altitude."""
    return np.array([profile_rate_mps(perf, v, f, t, m)[0] for v, f, t, m in zip(
        np.asarray(tas_mps, dtype=float).tolist(), np.asarray(alt_from_m, dtype=float).tolist(),
        np.asarray(alt_to_m, dtype=float).tolist(), np.asarray(mass_kg, dtype=float).tolist(),
        strict=True)])


def climb_rates_many(perf: PerformanceModel, tas_mps: ArrayLike, alt_m: ArrayLike,
                     mass_kg: ArrayLike) -> np.ndarray:
    """`climb_rate_mps` (m/s) at arrays of TAS (m/s), altitude (m) and mass (kg) broadcasting
    together: the model's own `climb_rates_arrays` when it has one (the same bits), else one
    call per point."""
    tas, alt, mass = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (
        tas_mps, alt_m, mass_kg)))
    own = getattr(perf, "climb_rates_arrays", None)
    if own is not None:
        return np.asarray(own(tas, alt, mass), dtype=float)
    return np.array([float(perf.climb_rate_mps(t, a, m)) for t, a, m in zip(
        tas.ravel().tolist(), alt.ravel().tolist(), mass.ravel().tolist(), strict=True)],
        dtype=float).reshape(tas.shape)


def tas_limits_many(perf: PerformanceModel, alt_m: ArrayLike, mass_kg: ArrayLike
                    ) -> tuple[np.ndarray, np.ndarray]:
    """`tas_limits_mps` (m/s) at arrays of altitude (m) and mass (kg) broadcasting together:
    the model's own `tas_limits_arrays` when it has one, else one call per point."""
    alt, mass = np.broadcast_arrays(np.asarray(alt_m, dtype=float),
                                    np.asarray(mass_kg, dtype=float))
    own = getattr(perf, "tas_limits_arrays", None)
    if own is not None:
        lo, hi = own(alt, mass)
        return (np.broadcast_to(np.asarray(lo, dtype=float), alt.shape),
                np.broadcast_to(np.asarray(hi, dtype=float), alt.shape))
    pairs = [perf.tas_limits_mps(a, m) for a, m in zip(alt.ravel().tolist(),
                                                        mass.ravel().tolist(), strict=True)]
    lims = np.array(pairs, dtype=float).reshape(*alt.shape, 2)
    return lims[..., 0], lims[..., 1]


def flow_rows(perf: PerformanceModel, tas_mps: np.ndarray, alt_m: ArrayLike,
              mass_kg: ArrayLike, vs_mps: ArrayLike = 0.0) -> np.ndarray:
    """Fuel flow (kg/s) of a grid of TAS (m/s, shaped (rows, k)) at one altitude (m), mass
    (kg) and climb rate (m/s) per row (scalars or (rows,) arrays): one call when the model
    broadcasts, else one call per row."""
    tas = np.asarray(tas_mps, dtype=float)
    rows = tas.shape[0]
    alt, mass, vs = (np.broadcast_to(np.asarray(a, dtype=float), (rows,))
                     for a in (alt_m, mass_kg, vs_mps))
    if rows and getattr(perf, "broadcasts_arguments", False):
        return np.asarray(perf.fuel_flow_kg_s(tas, alt[:, None], mass[:, None], vs[:, None]),
                          dtype=float).reshape(tas.shape)
    out = np.empty(tas.shape)
    for r in range(rows):
        out[r] = np.asarray(perf.fuel_flow_kg_s(tas[r], float(alt[r]), float(mass[r]),
                                                float(vs[r])), dtype=float)
    return out


def profile_rates_fit(perf: PerformanceModel, tas_mps: float, alt_from_m: float,
                      alt_to_m: float, masses_kg: tuple[float, ...], duration_s: float,
                      first: list[int] | None = None) -> bool:
    """Whether a leg of `duration_s` (s) at `tas_mps` completes its altitude change at every
    mass by `profile_rate_mps`'s rule: duration − |dz|/min(rates) ≥ 0, the same floating
    test, decided rate by rate (division and subtraction are monotone under rounding) and
    stopping at the first rate that fails. `first`, a one-element list the caller keeps, holds
    the index of the rate that failed last, tried first the next time."""
    dz = abs(alt_to_m - alt_from_m)
    if alt_to_m > alt_from_m:
        points = [(a, m) for m in masses_kg for a in (alt_from_m, alt_to_m)]

        def rate(k: int) -> float:
            a, m = points[k]
            return float(perf.climb_rate_mps(tas_mps, a, m))
    else:
        mid = 0.5 * (alt_from_m + alt_to_m)
        points = [(mid, m) for m in masses_kg]

        def rate(k: int) -> float:
            return float(perf.descent_rate_mps(tas_mps, mid, points[k][1]))
    start = first[0] if first is not None and first[0] < len(points) else 0
    for k in (start, *(x for x in range(len(points)) if x != start)):
        r = rate(k)
        if not r > 0 or duration_s - dz / r < 0:
            if first is not None:
                first[0] = k
            return False
    return True
