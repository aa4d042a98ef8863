"""Thrust deficit and what it costs: the measured throttle against what a healthy engine
needs for the measured airspeed and energy rate, from the performance table.

At the measured TAS the table gives, along its climb-rate axis, the throttle, shaft power and
fuel flow of a healthy engine. The power needed now is the shaft power at the energy climb
rate vs + V dV/dt / g; the power a healthy engine would give at the measured throttle is read
off the same curve at that throttle. Their ratio is the power fraction; one minus it is the
deficit (thrust and shaft power differ by the propeller efficiency, nearly the same at the
same airspeed). The maximum level TAS is the fastest speed whose level power fits in the
fraction of the healthy engine's maximum continuous power."""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from aircraft.performance import PerformanceTable

G_MPS2 = 9.80665
#: Floor of the healthy fuel flow, kg/s: the flow ratio divides by it (a healthy idle flow is
#: 1.35 kg/h = 3.8e-4 kg/s, see `Thresholds`).
MIN_HEALTHY_FLOW_KG_S = 1e-6
#: Cells of the level power curves `MaxSpeed` keeps before starting afresh (memory bound).
MAX_SPEED_CACHE_CELLS = 4096


def _interp_linear(x: float, xs: Sequence[float], ys: Sequence[float]) -> float:
    """Piecewise-linear interpolation, extrapolated linearly beyond the ends (xs increasing).
    Scalar arithmetic in numpy's order (`np.interp`: slope (y1 - y0) / (x1 - x0) times
    (x - x0) plus y0, y0 itself at a node), so the value is np.interp's to the bit."""
    if x <= xs[0]:
        return ys[0] + (ys[1] - ys[0]) / (xs[1] - xs[0]) * (x - xs[0])
    if x >= xs[-1]:
        return ys[-1] + (ys[-1] - ys[-2]) / (xs[-1] - xs[-2]) * (x - xs[-1])
    if x != x:  # nan
        return x
    j = bisect.bisect_right(xs, x) - 1
    if xs[j] == x:
        return ys[j]
    slope = (ys[j + 1] - ys[j]) / (xs[j + 1] - xs[j])
    y = slope * (x - xs[j]) + ys[j]
    if math.isnan(y):  # np.interp's second try, from the other end
        y = slope * (x - xs[j + 1]) + ys[j + 1]
        if math.isnan(y) and ys[j] == ys[j + 1]:
            y = ys[j]
    return y


@dataclass(frozen=True)
class PowerSample:
    """One step: power fraction (measured over healthy at this throttle), W needed, the
    healthy fuel flow at this condition (kg/s), and whether the sample can be judged."""

    power_fraction: float
    power_needed_w: float
    healthy_flow_kg_s: float
    valid: bool


def power_sample(table: PerformanceTable, *, tas_mps: float, alt_m: float, mass_kg: float,
                 energy_rate_mps: float, throttle: float, min_power_w: float) -> PowerSample:
    """Power fraction at one instant (noisy: smooth it). Not `valid` where the ratio is
    ill-conditioned or outside the table: energy rate beyond the table's climb-rate axis
    (strong acceleration or deceleration, steep descents), throttle below the table's lowest
    at this speed (idle), or healthy power at the throttle below `min_power_w`; a
    power loss is then seen when the engine is loaded again."""
    vs_a, thr_a, pw_a, ff_a = table.climb_curves(tas_mps, alt_m, mass_kg)
    vs, pw = vs_a.tolist(), pw_a.tolist()
    needed = _interp_linear(energy_rate_mps, vs, pw)
    flow = max(_interp_linear(energy_rate_mps, vs, ff_a.tolist()), MIN_HEALTHY_FLOW_KG_S)
    thr = thr_a.tolist()
    if all(a < b for a, b in pairwise(thr)):  # increasing: argsort's order is the identity
        healthy = _interp_linear(throttle, thr, pw)
    else:
        order = np.argsort(thr_a)
        thr = thr_a[order].tolist()
        healthy = _interp_linear(throttle, thr, pw_a[order].tolist())
    valid = bool(vs[0] <= energy_rate_mps <= vs[-1] and throttle >= thr[0]
                 and healthy >= min_power_w and needed > 0.0)
    return PowerSample(power_fraction=needed / healthy if valid else 1.0,
                       power_needed_w=needed, healthy_flow_kg_s=flow, valid=valid)


class SpeedCell:
    """One (alt, mass) cell of `MaxSpeed`: the healthy maximum level TAS and its power (cheap,
    needed at every step), and the level power curve (dear, needed only below full power),
    computed on first use."""

    __slots__ = ("_power_w", "alt_m", "healthy_mps", "mass_kg", "max_power_w", "tas_mps")

    def __init__(self, table: PerformanceTable, alt_m: float, mass_kg: float, step_mps: float):
        self.alt_m, self.mass_kg = alt_m, mass_kg
        v_min, v_max = table.tas_limits_mps(alt_m, mass_kg)
        self.tas_mps = np.arange(v_min, v_max + 1e-9, step_mps)
        self.healthy_mps = float(self.tas_mps[-1])
        self.max_power_w = float(table.shaft_power_w(v_max, alt_m, mass_kg, 0.0))
        self._power_w: np.ndarray | None = None

    def power_w(self, table: PerformanceTable) -> np.ndarray:
        """Level shaft power (W) at each of `tas_mps`."""
        if self._power_w is None:
            self._power_w = table.shaft_power_w(self.tas_mps, self.alt_m, self.mass_kg, 0.0)
        return self._power_w

    def max_tas_mps(self, power_fraction: float, table: PerformanceTable) -> float:
        """Fastest level TAS at `power_fraction` of the healthy maximum continuous power; the
        minimum-power speed when even that does not fit (level flight impossible)."""
        if power_fraction >= 1.0:
            return self.healthy_mps
        tas, power = self.tas_mps, self.power_w(table)
        fits = np.flatnonzero(power <= power_fraction * self.max_power_w)
        return float(tas[fits[-1]] if fits.size else tas[int(np.argmin(power))])


class MaxSpeed:
    """Maximum level TAS at a power fraction; level power curves sampled every `step_mps` and
    cached per (alt, mass) cell of `alt_cell_m` and `mass_cell_kg`, since they change slowly
    in flight."""

    def __init__(self, table: PerformanceTable, *, step_mps: float = 0.25,
                 alt_cell_m: float = 50.0, mass_cell_kg: float = 10.0):
        self.table = table
        self.step_mps = step_mps
        self.alt_cell_m, self.mass_cell_kg = alt_cell_m, mass_cell_kg
        self._cache: dict[tuple[int, int], SpeedCell] = {}

    def cell(self, alt_m: float, mass_kg: float) -> SpeedCell:
        """The cached cell of (alt, mass): what the three figures below read."""
        key = (round(alt_m / self.alt_cell_m), round(mass_kg / self.mass_cell_kg))
        hit = self._cache.get(key)
        if hit is None:
            hit = SpeedCell(self.table, key[0] * self.alt_cell_m, key[1] * self.mass_cell_kg,
                        self.step_mps)
            if len(self._cache) > MAX_SPEED_CACHE_CELLS:
                self._cache.clear()
            self._cache[key] = hit
        return hit

    def max_power_w(self, alt_m: float, mass_kg: float) -> float:
        """Shaft power at the healthy maximum level TAS (maximum continuous), W."""
        return self.cell(alt_m, mass_kg).max_power_w

    def healthy_mps(self, alt_m: float, mass_kg: float) -> float:
        """Healthy maximum level TAS (the table's limit)."""
        return self.cell(alt_m, mass_kg).healthy_mps

    def max_tas_mps(self, power_fraction: float, alt_m: float, mass_kg: float) -> float:
        """Fastest level TAS at `power_fraction` of the healthy maximum continuous power; the
        minimum-power speed when even that does not fit (level flight impossible)."""
        return self.cell(alt_m, mass_kg).max_tas_mps(power_fraction, self.table)
