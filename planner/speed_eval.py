"""The frozen speed problem's Lagrangian g + μ·fuel, its gradient and its diagonal curvature,
with the duration-independent parts computed once: the inner solvers' evaluation
(`planner.criterion.value_grad` is the reference it must agree with,
tests/planner/test_planner_speed_fast.py).

Per leg: level TAS from the ground left for the level phase over its time (wind triangle), the
vertical phase at that TAS (one-TAS legs) or at its own fixed TAS (split legs), fuel = flow ×
time per phase from the problem's frozen flow curves, survival exp(−Σ λ·T) as in the criterion.
Only the phases whose TAS moves with the duration are evaluated: every leg's level phase and
the vertical phase of one-TAS legs that climb or descend; a split leg's vertical phase, at its
fixed TAS, is a constant computed once.

The same evaluation runs compiled inside `planner.face_kernel`, which takes the problem as
plain arrays (`FrozenObjective.kernel_data`); the Python set-up is then made only if a Python
evaluation is asked for, so that a compiled solve does not pay for it.
"""

from __future__ import annotations

import numpy as np

from planner.leg_fuel import ground_speed_mps
from planner.path_problem import SpeedProblem
from planner.performance import curve_values, select_rows

#: whether the solves of `planner.face_fw` and `FrozenObjective.leg_fuel_kg` run compiled
#: (`planner.face_kernel`) where the curves allow it; False: the Python reference throughout
COMPILED = True


class FrozenObjective:
    """g + μ·fuel (money), its gradient (money/s), its Hessian's diagonal (money/s²) and the
    fuel (kg) of a frozen SpeedProblem."""

    def __init__(self, prob: SpeedProblem):
        # the set-up below is made on first use of the Python evaluation: the compiled solver
        # (`planner.face_kernel`) takes `kernel_data` instead and needs none of it
        self._prob = prob
        self.n = prob.n
        self.evaluations = 0
        self._ready = False
        self._kernel = None  # kernel_data's arrays once packed, False where there are none

    def _setup(self) -> None:
        """The duration-independent parts of the Python evaluation, computed once."""
        prob = self._prob
        d = prob.data
        n = prob.n
        climb = prob.climb_s
        vert = prob.vertical_tas_mps
        split = np.zeros(n, dtype=bool) if vert is None else np.isfinite(vert)
        curves = prob.curves
        self._const = -float(d.tx_profit.sum()) * prob.p_alive0  # g's profit term, no danger
        self._climb = climb
        self._fixed_fuel = None  # fuel of the split legs' vertical phases (kg), per leg
        ground = d.ground_m
        if split.any():  # level phase: ground and time left after a split leg's vertical phase
            v_vert = np.where(split, vert, 0.0)
            ground = ground - np.where(
                split, ground_speed_mps(v_vert, d.along_mps, d.cross_mps) * climb, 0.0)
            self._t_off = np.where(split, climb, 0.0)
            ffv = curves(np.concatenate((np.where(split, vert, 1.0), np.ones(n))))[0][:n]
            self._fixed_fuel = np.where(split, ffv * climb, 0.0)
        else:
            self._t_off = None
        self._ground = ground
        self._along, self._cross2 = d.along_mps, d.cross_mps**2
        self._calm = not (np.any(d.along_mps != 0.0) or np.any(d.cross_mps != 0.0))
        # phases at the level TAS: every level phase, and the vertical phase of the one-TAS
        # legs that climb or descend
        moving = np.flatnonzero((climb > 0.0) & ~split)
        self._moving = moving if moving.size else None
        self._curves = select_rows(curves, np.concatenate((n + np.arange(n), moving)))
        self._moving_climb = climb[moving][:, None]
        self._expo = d.exposure_per_s
        self._danger = bool(np.any(d.exposure_per_s != 0.0))
        self._tx = d.tx_profit
        self._p0, self._price = prob.p_alive0, prob.price
        self._cf, self._ct = prob.fuel_cost_per_kg, prob.time_cost_per_s
        self._ready = True

    def tas(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Level TAS (m/s) and d TAS/d duration (m/s²) per leg; x may be a batch (..., n)."""
        tas, dv, _ = self._tas(x, False)
        return tas, dv

    def _tas(self, x: np.ndarray, second: bool):
        """Level TAS (m/s), its first and (if `second`) second derivative w.r.t. the duration."""
        if not self._ready:
            self._setup()
        dt = x - self._t_off if self._t_off is not None else x
        gs = self._ground / dt
        dgs = -gs / dt
        if self._calm:
            return gs, dgs, (-2.0 * dgs / dt if second else None)
        aa = gs - self._along
        tas = np.sqrt(aa * aa + self._cross2)
        r = aa / tas
        if not second:
            return tas, r * dgs, None
        return tas, r * dgs, dgs * dgs * self._cross2 / tas**3 - 2.0 * r * dgs / dt

    def _fuel(self, x: np.ndarray, second: bool = False):
        """Fuel per leg (kg), its derivative w.r.t. the duration (kg/s) and, if `second`, its
        second derivative (kg/s²); x may be a batch (..., n)."""
        tas, dv, d2v = self._tas(x, second)
        level = x - self._climb
        mv = self._moving
        if mv is None:
            ml = curve_values(self._curves, tas)  # (..., n, 3): flow, slope, curvature
            sums = ml * level[..., None]  # Σ over the phases at the level TAS of flow·time
        else:
            n = self.n
            m = curve_values(self._curves, np.concatenate((tas, tas[..., mv]), axis=-1))
            ml = m[..., :n, :]
            sums = ml * level[..., None]
            sums[..., mv, :] += m[..., n:, :] * self._moving_climb
        fuel, slope_v = sums[..., 0], sums[..., 1]
        if self._fixed_fuel is not None:
            fuel = fuel + self._fixed_fuel
        sll = ml[..., 1]
        dfuel = slope_v * dv + ml[..., 0]
        if not second:
            return fuel, dfuel, None
        return fuel, dfuel, sums[..., 2] * dv * dv + (slope_v * d2v + 2.0 * sll * dv)

    def leg_fuel_kg(self, x: np.ndarray) -> np.ndarray:
        """Fuel per leg (kg) at durations x (s); compiled where `kernel_data` is (`COMPILED`)."""
        if COMPILED and np.ndim(x) == 1 and self.n:
            kd = self.kernel_data()
            if kd is not None:
                from planner.face_kernel import leg_fuel

                return leg_fuel(*kd, np.array(x, dtype=float))
        return self._fuel(x)[0]

    def leg_slopes(self, x: np.ndarray, mu: float = 0.0) -> np.ndarray:
        """d/dT_i of each leg's own cost (c_fuel + μ)·fuel_i + c_time·T_i (money/s) at a batch
        of duration vectors (..., n): the separable part of the gradient."""
        dfuel = self._fuel(x)[1]  # (sets up the evaluation if need be)
        return (self._cf + mu) * dfuel + self._ct

    def __call__(self, x: np.ndarray, mu: float = 0.0) -> tuple[float, np.ndarray, float]:
        """(g + μ·fuel, its gradient w.r.t. the durations, fuel kg) at durations x (s)."""
        return self.evaluate(x, mu, False)[:3]

    def evaluate(self, x: np.ndarray, mu: float = 0.0, curvature: bool = True
                 ) -> tuple[float, np.ndarray, float, np.ndarray | None]:
        """(g + μ·fuel, gradient (money/s), fuel kg, Hessian diagonal (money/s², floored
        positive; None unless `curvature`)) at durations x (s)."""
        self.evaluations += 1
        fuel, dfuel, d2fuel = self._fuel(x, curvature)  # (sets up the evaluation if need be)
        total = float(fuel.sum())
        cf = self._cf + mu
        h = None
        if not self._danger:
            f = self._const + cf * total + self._ct * float(x.sum())
            if curvature:
                h = cf * d2fuel
                h = np.maximum(h, 1e-9 * np.abs(h).max() + 1e-300)
            return f, cf * dfuel + self._ct, total, h
        p = self._p0 * np.exp(-np.cumsum(self._expo * x))
        wprof = self._tx * p
        p_end = float(p[-1])
        f = (-float(wprof.sum()) + self._price * (self._p0 - p_end) + cf * total
             + self._ct * float(x.sum()))
        tail = np.cumsum(wprof[::-1])[::-1]
        coup = self._expo * (tail + self._price * p_end)
        if curvature:  # survival's own diagonal, −λ_i·coupling_i, is concave: keep 10 % floor
            sep = cf * d2fuel
            h = np.maximum(sep - self._expo * coup, 0.1 * sep)
            h = np.maximum(h, 1e-9 * np.abs(h).max() + 1e-300)
        return f, coup + cf * dfuel + self._ct, total, h

    def coupling(self, x: np.ndarray) -> np.ndarray:
        """The non-separable part of the gradient (money/s): survival's e_i·(Σ_{k≥i} profit_k·
        P_k + price·P_end); zero without danger."""
        if not self._ready:
            self._setup()
        if not self._danger:
            return np.zeros(self.n)
        p = self._p0 * np.exp(-np.cumsum(self._expo * x))
        tail = np.cumsum((self._tx * p)[::-1])[::-1]
        return self._expo * (tail + self._price * float(p[-1]))

    def kernel_data(self) -> tuple | None:
        """The problem as the compiled solver takes it (`planner.face_kernel.solve`'s first five
        arguments: per-leg data (7, n), scalars, the curves' knots, piece parameters and cubic
        coefficients), packed once; None when the curves do not give their cubic pieces
        (`kernel_arrays`: `aircraft.performance.TableCurves` do, and a degraded model's curves
        on them; analytic models' do not)."""
        kd = self._kernel
        if kd is None:
            prob = self._prob
            own = getattr(prob.curves, "kernel_arrays", None)
            curves = own() if own is not None else None
            if curves is None:
                self._kernel = False
                return None
            d = prob.data
            vert = prob.vertical_tas_mps
            legs = np.array((d.ground_m, d.along_mps, d.cross_mps, prob.climb_s,
                             np.full(self.n, np.nan) if vert is None else vert,
                             d.exposure_per_s, d.tx_profit), dtype=float)
            scal = np.array((prob.p_alive0, prob.price, prob.fuel_cost_per_kg,
                             prob.time_cost_per_s), dtype=float)
            kd = self._kernel = (legs, scal, *curves)
        return kd or None
