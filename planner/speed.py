"""optimise_speeds: durations of all legs of a path minimising g under every hard constraint."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.criterion import Breakdown, breakdown
from planner.frank_wolfe import frank_wolfe
from planner.lmo import chain_polytope, feasible_near
from planner.mission import Mission
from planner.path_problem import PathData, SpeedProblem, freeze, path_data, refreeze_needed
from planner.performance import PerformanceModel
from planner.plan import Leg, PlanState, Status


@dataclass(frozen=True)
class SpeedSolution:
    """Optimised durations (s) with g, diagnostics (FW gap, iterations) and the fuel multiplier."""

    status: Status
    durations_s: np.ndarray | None = None
    g: float = np.inf
    terms: Breakdown | None = None
    gap: float = np.inf
    iterations: int = 0
    fuel_multiplier: float = 0.0
    data: PathData | None = None
    problem: SpeedProblem | None = None


def optimise_speeds(
    mission: Mission,
    state: PlanState,
    perf: PerformanceModel,
    legs: tuple[Leg, ...],
    *,
    warm_s: np.ndarray | None = None,
    variant: str = "away",
    gap_rel_tol: float = 1e-8,
    max_iter: int = 2000,
    refreeze_max: int = 3,
    refreeze_tol: float = 1e-6,
    fuel_tol_kg: float = 1e-4,
) -> SpeedSolution:
    """Frank-Wolfe on the path; the fuel budget enters through a bisected Lagrange multiplier."""
    data = path_data(mission, state, legs)
    prob, st = freeze(data, mission, state, perf, warm_s)
    if prob is None:
        return SpeedSolution(st, data=data)
    x = warm_s
    total_iter = 0
    mu = 0.0
    res = None
    for _ in range(refreeze_max + 1):
        poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
        if poly is None:
            return SpeedSolution(Status.WINDOW_UNREACHABLE, data=data)
        target = 0.5 * (prob.lo_s + prob.hi_s) if x is None else x
        x0 = feasible_near(poly, target)
        opts = dict(variant=variant, gap_rel_tol=gap_rel_tol, max_iter=max_iter)
        res = frank_wolfe(prob, poly, x0, fuel_multiplier=0.0, **opts)
        total_iter += res.iterations
        mu = 0.0
        if res.fuel_kg > prob.fuel_budget_kg:
            res, mu, it = _fuel_bisection(prob, poly, res, opts, fuel_tol_kg)
            total_iter += it
            if res is None:
                return SpeedSolution(Status.FUEL_SHORT, data=data, iterations=total_iter)
        x = res.durations_s
        new, st = freeze(data, mission, state, perf, x)
        if new is None:
            return SpeedSolution(st, data=data)
        moved = refreeze_needed(new, prob, rel_tol=refreeze_tol)
        prob = new
        if not moved:
            break
    x = np.minimum(np.maximum(x, prob.lo_s), prob.hi_s)
    terms = breakdown(prob, x)
    return SpeedSolution(Status.OPTIMAL, x, terms.g, terms, res.gap, total_iter, mu, data, prob)


def _fuel_bisection(prob, poly, res0, opts, fuel_tol_kg):
    """Smallest μ ≥ 0 whose Lagrangian minimiser meets the fuel budget (fuel decreasing in μ)."""
    budget = prob.fuel_budget_kg
    lo_mu, hi_mu = 0.0, max(1.0, prob.fuel_cost_per_kg)
    x = res0.durations_s
    its = 0
    best = None
    while True:
        r = frank_wolfe(prob, poly, x, fuel_multiplier=hi_mu, **opts)
        its += r.iterations
        if r.fuel_kg <= budget:
            best = r
            break
        if hi_mu > 1e12:
            return None, hi_mu, its
        lo_mu, hi_mu, x = hi_mu, hi_mu * 10.0, r.durations_s
    for _ in range(60):
        if best.fuel_kg >= budget - fuel_tol_kg:
            break
        mid = 0.5 * (lo_mu + hi_mu)
        r = frank_wolfe(prob, poly, best.durations_s, fuel_multiplier=mid, **opts)
        its += r.iterations
        if r.fuel_kg <= budget:
            best, hi_mu = r, mid
        else:
            lo_mu = mid
        if hi_mu - lo_mu <= 1e-9 * hi_mu:
            break
    return best, hi_mu, its
