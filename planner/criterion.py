"""Criterion g of a path for given durations (the paper's cost; the README's "Criterion").

g = − Σ_k profit_k · P_alive(t_tx,k) + price · (P_alive(0) − P_alive(end))
    + c_fuel · fuel_kg + c_time · duration_s,      P_alive(t) = P_alive(0) · exp(−∫ λ dt).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.path_problem import SpeedProblem


@dataclass(frozen=True)
class Breakdown:
    """Terms of g (money units) and physical totals of one evaluation."""

    g: float
    expected_profit: float
    expected_loss: float
    fuel_kg: float
    duration_s: float
    p_alive_end: float
    leg_fuel_kg: np.ndarray
    tas_mps: np.ndarray  # level-phase TAS of each leg (the whole leg's on one-TAS legs)


def value_grad(
    prob: SpeedProblem, durations_s: np.ndarray, *, fuel_multiplier: float = 0.0
) -> tuple[float, np.ndarray, float]:
    """Lagrangian g + μ·fuel (money) and its gradient w.r.t. durations (money/s), and fuel (kg)."""
    d = prob.data
    fuel, dfuel, _ = prob.leg_fuel(durations_s)
    e = d.exposure_per_s
    p = prob.p_alive0 * np.exp(-np.cumsum(e * durations_s))
    wprof = d.tx_profit * p
    cf = prob.fuel_cost_per_kg + fuel_multiplier
    g = (-float(wprof.sum()) + prob.price * (prob.p_alive0 - float(p[-1]))
         + cf * float(fuel.sum()) + prob.time_cost_per_s * float(durations_s.sum()))
    # d/dT_i of −Σ_k w_k p_k = e_i · Σ_{k ≥ i} w_k p_k ; of −price·p_end = price·p_end·e_i
    tail = np.cumsum(wprof[::-1])[::-1]
    grad = e * (tail + prob.price * float(p[-1])) + cf * dfuel + prob.time_cost_per_s
    return g, grad, float(fuel.sum())


def breakdown(prob: SpeedProblem, durations_s: np.ndarray) -> Breakdown:
    """All terms of g at these durations."""
    d = prob.data
    fuel, _, tas = prob.leg_fuel(durations_s)
    p = prob.p_alive0 * np.exp(-np.cumsum(d.exposure_per_s * durations_s))
    prof = float((d.tx_profit * p).sum())
    loss = prob.price * (prob.p_alive0 - float(p[-1]))
    g = -prof + loss + prob.fuel_cost_per_kg * float(fuel.sum()) + prob.time_cost_per_s * float(
        durations_s.sum())
    return Breakdown(g, prof, loss, float(fuel.sum()), float(durations_s.sum()), float(p[-1]),
                     fuel, tas)
