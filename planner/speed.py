"""optimise_speeds: durations of all legs of a path minimising g under every hard constraint."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.criterion import Breakdown, breakdown
from planner.face_fw import face_frank_wolfe, fuel_slope, separable_start
from planner.frank_wolfe import Atoms, FWResult, frank_wolfe
from planner.lmo import chain_polytope, linear_minimiser
from planner.mission import Mission
from planner.path_problem import PathData, SpeedProblem, freeze, path_data, refreeze_needed
from planner.performance import PerformanceModel
from planner.plan import Leg, PlanState, Status
from planner.speed_eval import FrozenObjective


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
    atoms: Atoms = ()
    active: tuple = ()  # final Frank-Wolfe vertices (for children's warm starts)
    curvature: np.ndarray | None = None  # final diagonal curvature (money/s²), method "face"
    method: str = "face"  # the inner solver that produced it (see optimise_speeds)

#: Inner solvers of optimise_speeds: Frank-Wolfe with in-face Newton steps (planner.face_fw),
#: and the atom-keeping Frank-Wolfe of planner.frank_wolfe (away, pairwise or vanilla steps).
METHODS = ("face", "atoms")


def extend_atoms(atoms: Atoms, fraction_hi: float = 0.5) -> Atoms:
    """Warm start for a path one leg longer: parent vertices with the new leg at lo or at hi.

    fraction_hi is the weight put on the new leg's upper duration bound (0 → all at lo); the
    atoms are split so that exactly that weight is at hi, with at most one atom cut in two.
    """
    out = []
    left = fraction_hi  # weight still to be put at hi
    for c, w in atoms:
        at_hi = min(w, max(left, 0.0))
        left -= at_hi
        if at_hi > 0.0:
            out.append((np.append(c, -1.0), at_hi))
        if w - at_hi > 0.0:
            out.append((np.append(c, 1.0), w - at_hi))
    return tuple(out)


def _feasible(sol: SpeedSolution) -> bool:
    """Whether a solution's durations keep the box and the arrival windows of the problem it
    was solved on."""
    prob, data = sol.problem, sol.data
    poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
    return poly is not None and _in_polytope(sol.durations_s, poly)


def _in_polytope(v: np.ndarray, poly) -> bool:
    """Whether durations v lie in the chain polytope (box and arrival windows, 1e-9 s)."""
    if len(v) != len(poly.lo_s):
        return False
    cum = np.cumsum(v)
    return bool(np.all(cum >= poly.arr_lo_s - 1e-9) and np.all(cum <= poly.arr_hi_s + 1e-9)
                and np.all(v >= poly.lo_s - 1e-12) and np.all(v <= poly.hi_s + 1e-12))


def _child_active(parent_active: tuple, poly, fraction_hi: float) -> tuple:
    """Parent's vertices extended by the new leg at hi (weight fraction_hi) or lo.

    An extended vertex that meets the child's arrival windows is a vertex of the child polytope
    (one more active bound); one that does not is replaced by the LMO of its objective.
    """
    pieces = []  # (parent vertex, weight, +1 lo / −1 hi, objective)
    left = fraction_hi
    for v, w, c in parent_active:
        at_hi = min(w, max(left, 0.0))
        left -= at_hi
        if at_hi > 0.0:
            pieces.append((v, at_hi, -1.0, c))
        if w - at_hi > 0.0:
            pieces.append((v, w - at_hi, 1.0, c))
    if not pieces:
        return ()
    verts = np.empty((len(pieces), len(poly.lo_s)))
    for r, (v, _, sign, _) in enumerate(pieces):
        verts[r, :-1] = v
        verts[r, -1] = poly.hi_s[-1] if sign < 0 else poly.lo_s[-1]
    cum = np.cumsum(verts, axis=1)
    ok = ((cum >= poly.arr_lo_s - 1e-9) & (cum <= poly.arr_hi_s + 1e-9)
          & (verts >= poly.lo_s - 1e-12) & (verts <= poly.hi_s + 1e-12)).all(axis=1)
    out = []
    for r, (_, w, sign, c) in enumerate(pieces):
        c_ext = np.append(c, sign)
        out.append((verts[r] if ok[r] else linear_minimiser(poly, c_ext), w, c_ext))
    return tuple(out)


def _child_warm_start(parent: SpeedSolution, data: PathData) -> np.ndarray:
    """Parent durations plus the new leg flown at the parent's last airspeed (s)."""
    v = float(parent.terms.tas_mps[-1])
    gs = data.along_mps[-1] + np.sqrt(max(v * v - data.cross_mps[-1] ** 2, 1.0))
    return np.append(parent.durations_s, data.ground_m[-1] / max(gs, 1.0))


def optimise_speeds(
    mission: Mission,
    state: PlanState,
    perf: PerformanceModel,
    legs: tuple[Leg, ...],
    *,
    warm_atoms: Atoms = (),
    warm_active: tuple = (),
    warm_s: np.ndarray | None = None,
    parent: SpeedSolution | None = None,
    variant: str = "away",
    gap_rel_tol: float = 1e-8,
    max_iter: int = 2000,
    refreeze_max: int = 3,
    refreeze_tol: float = 1e-5,
    fuel_tol_kg: float = 1e-4,
    cache: dict | None = None,
    method: str = "face",
) -> SpeedSolution:
    """Frank-Wolfe on the path; the fuel budget enters through a bisected Lagrange multiplier.

    parent: the solution of the path without its last leg, to warm-start masses and vertices;
    warm_active: Frank-Wolfe vertices of this same path (used when they lie in its polytope).
    cache: a dict kept for one (mission, state, perf), e.g. by a search (per-arc data, bands).
    method: "face" (default; Frank-Wolfe with in-face Newton steps, warm-started from
    durations and curvature; `variant`, `warm_atoms` and `warm_active` are not used) or
    "atoms" (Frank-Wolfe keeping its vertices, `variant` away, pairwise or vanilla).
    """
    if method not in METHODS:
        raise ValueError(f"unknown speed method {method!r}; expected one of {METHODS}")
    if method == "face":
        sol = _optimise_face(mission, state, perf, legs, parent=parent, warm_s=warm_s,
                             gap_rel_tol=gap_rel_tol, max_iter=max_iter,
                             refreeze_max=refreeze_max, refreeze_tol=refreeze_tol,
                             fuel_tol_kg=fuel_tol_kg, cache=cache)
        if sol.status is not Status.OPTIMAL or _feasible(sol):
            return sol
        # A point outside the windows must never be returned. The one cause seen (a
        # Frank-Wolfe fallback step taken with a gap rounded below zero, whose negative step
        # size jumped across a held window; `planner.face_fw`) is fixed; this check stays as
        # the invariant's guard (no test reaches it): solve again with the atoms.
        warm_s = None
    data = path_data(mission, state, legs, cache=cache)
    if parent is not None and parent.durations_s is not None and warm_s is None:
        warm_s = _child_warm_start(parent, data)
    prob, st = freeze(data, mission, state, perf, warm_s, cache=cache)
    if prob is None:
        return SpeedSolution(st, data=data)
    if warm_s is None:  # start from mid-band speeds
        warm_s = 0.5 * (prob.lo_s + prob.hi_s)
    poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
    if poly is None:
        return SpeedSolution(Status.WINDOW_UNREACHABLE, data=data)
    atoms, active = warm_atoms, ()
    if warm_active and all(_in_polytope(v, poly) for v, _, _ in warm_active):
        active = warm_active
    elif parent is not None and parent.active and not atoms and parent.problem is not None and (
            np.array_equal(parent.problem.lo_s, prob.lo_s[:-1])
            and np.array_equal(parent.problem.hi_s, prob.hi_s[:-1])):
        lo, hi = prob.lo_s[-1], prob.hi_s[-1]
        frac = float(np.clip((warm_s[-1] - lo) / (hi - lo), 0.0, 1.0)) if hi > lo else 0.0
        active = _child_active(parent.active, poly, frac)
    elif parent is not None and parent.atoms and not atoms:
        lo, hi = prob.lo_s[-1], prob.hi_s[-1]
        frac = float(np.clip((warm_s[-1] - lo) / (hi - lo), 0.0, 1.0)) if hi > lo else 0.0
        atoms = extend_atoms(parent.atoms, frac)
    x = warm_s
    total_iter = 0
    mu = 0.0
    opts = dict(variant=variant, gap_rel_tol=gap_rel_tol, max_iter=max_iter)
    for _ in range(refreeze_max + 1):
        res = frank_wolfe(prob, poly, atoms=atoms, start_s=x, active=active, **opts)
        total_iter += res.iterations
        mu = 0.0
        if res.fuel_kg > prob.fuel_budget_kg:
            res, mu, it = _fuel_bisection(prob, poly, res, opts, fuel_tol_kg)
            total_iter += it
            if res is None:
                return SpeedSolution(Status.FUEL_SHORT, data=data, iterations=total_iter)
        x, atoms, active, solved_on = res.durations_s, res.atoms, res.active, prob
        new, st = freeze(data, mission, state, perf, x, reference=prob, cache=cache)
        if new is None:
            return SpeedSolution(st, data=data)
        moved = refreeze_needed(new, prob, rel_tol=refreeze_tol)
        prob = new
        if not moved:
            break
    terms = breakdown(solved_on, x)
    return SpeedSolution(Status.OPTIMAL, x, terms.g, terms, res.gap, total_iter, mu, data,
                         solved_on, atoms, active, method="atoms")


def _child_curvature(parent: SpeedSolution | None, n: int) -> np.ndarray | None:
    """The parent's final curvature for the legs it shares with its child (NaN for the new
    leg, which the solver estimates), None when the parent kept none."""
    if parent is None or parent.curvature is None or len(parent.curvature) != n - 1:
        return None
    return np.append(parent.curvature, np.nan)


def _optimise_face(mission: Mission, state: PlanState, perf: PerformanceModel,
                   legs: tuple[Leg, ...], *, parent: SpeedSolution | None,
                   warm_s: np.ndarray | None, gap_rel_tol: float, max_iter: int,
                   refreeze_max: int, refreeze_tol: float, fuel_tol_kg: float,
                   cache: dict | None) -> SpeedSolution:
    """optimise_speeds with the in-face Newton Frank-Wolfe: warm start from durations (the
    parent's plus the new leg at its last TAS) and the parent's curvature; the fuel budget
    by Newton's method on its multiplier; refreezes warm-started from the last solution."""
    data = path_data(mission, state, legs, cache=cache)
    h = None
    new_leg_key = None  # the search's cache of each arc's own best TAS, for the new leg
    if parent is not None and parent.durations_s is not None and warm_s is None:
        warm_s = _child_warm_start(parent, data)
        h = _child_curvature(parent, len(legs))
        if cache is not None:
            new_leg_key = ("leg_tas", data.nodes[-2], data.nodes[-1], data.bypass[-1])
            v = cache.get(new_leg_key)
            if v is not None:
                gs = data.along_mps[-1] + np.sqrt(max(v * v - data.cross_mps[-1] ** 2, 1.0))
                warm_s[-1] = data.ground_m[-1] / max(gs, 1.0)
                new_leg_key = None
    prob, st = freeze(data, mission, state, perf, warm_s, cache=cache,
                      reference=_parent_problem(parent, data, state))
    if prob is None:
        return SpeedSolution(st, data=data)
    poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
    if poly is None:
        return SpeedSolution(Status.WINDOW_UNREACHABLE, data=data)
    x = warm_s
    if new_leg_key is not None:  # first time this arc ends a path: its own optimum (kept)
        x = warm_s.copy()
        x[-1] = _own_optimum_s(prob, len(legs) - 1)
        cache[new_leg_key] = float(prob.objective.tas(x)[0][-1])
    total_iter, mu = 0, 0.0
    for _ in range(refreeze_max + 1):
        ev = prob.objective
        res = face_frank_wolfe(prob, poly, start_s=x, curvature=h, gap_rel_tol=gap_rel_tol,
                               max_iter=max_iter, objective=ev)
        total_iter += res.iterations
        mu = 0.0
        if res.fuel_kg > prob.fuel_budget_kg:
            res, mu, it = _fuel_newton(prob, poly, ev, res, gap_rel_tol, max_iter, fuel_tol_kg)
            total_iter += it
            if res is None:
                return SpeedSolution(Status.FUEL_SHORT, data=data, iterations=total_iter,
                                     method="face")
        x, h, solved_on = res.durations_s, res.curvature, prob
        new, st = freeze(data, mission, state, perf, x, reference=prob, cache=cache)
        if new is None:
            return SpeedSolution(st, data=data)
        moved = refreeze_needed(new, prob, rel_tol=refreeze_tol)
        prob = new
        if not moved:
            break
    terms = breakdown(solved_on, x)
    return SpeedSolution(Status.OPTIMAL, x, terms.g, terms, res.gap, total_iter, mu, data,
                         solved_on, curvature=h, method="face")


def _parent_problem(parent: SpeedSolution | None, data: PathData, state: PlanState
                    ) -> SpeedProblem | None:
    """The parent's frozen problem when it is this path less its last leg from this state
    (its legs' fuel then seeds the child's freeze), else None."""
    if parent is None or parent.problem is None or parent.durations_s is None:
        return None
    p = parent.problem
    if p.data.nodes != data.nodes[:-1] or p.data.bypass != data.bypass[:-1] or p.n == 0:
        return None
    m0 = float(p.mass_kg[0] + 0.5 * p.leg_fuel_ref_kg[0])
    return p if abs(m0 - state.mass_kg) <= 1e-9 * state.mass_kg else None


def _own_optimum_s(prob: SpeedProblem, k: int, points: int = 16) -> float:
    """Duration (s) minimising leg k's own fuel and time cost over its band (the separable
    part of g, `planner.face_fw.separable_start` on that leg alone, others held mid-band)."""
    lo, hi = prob.lo_s, prob.hi_s
    sel = np.zeros(prob.n, dtype=bool)
    sel[k] = True
    x, _ = separable_start(prob.objective, np.where(sel, lo, 0.5 * (lo + hi)),
                           np.where(sel, hi, 0.5 * (lo + hi)), points=points)
    return float(x[k])


_MU_MAX = 1e12  # fuel multiplier (money/kg) beyond which the budget is taken as out of reach


def _fuel_newton(prob: SpeedProblem, poly, ev: FrozenObjective, res0: FWResult,
                 gap_rel_tol: float, max_iter: int, fuel_tol_kg: float
                 ) -> tuple[FWResult | None, float, int]:
    """Smallest μ ≥ 0 whose Lagrangian minimiser meets the fuel budget (fuel decreases in μ):
    Newton's method on fuel(μ) = budget − tol/2, its slope from the in-face Newton system
    (d fuel/d μ = dfuel·dx/dμ, `planner.face_fw.face_response`), kept inside the bracket the
    solves have shown (else bisection, or a tenfold growth while no μ is known to meet it);
    each solve warm-started from the last one's durations."""
    budget = prob.fuel_budget_kg
    target = budget - 0.5 * fuel_tol_kg
    lo_mu, hi_mu = 0.0, np.inf
    best, best_mu = None, np.inf
    mu, r, its = 0.0, res0, 0
    for _ in range(80):
        if r.fuel_kg <= budget:
            if mu < best_mu:
                best, best_mu = r, mu
            hi_mu = min(hi_mu, mu)
            if r.fuel_kg >= budget - fuel_tol_kg:
                break
        else:
            lo_mu = max(lo_mu, mu)
        if np.isfinite(hi_mu) and hi_mu - lo_mu <= 1e-9 * hi_mu:
            break
        x = r.durations_s
        slope = fuel_slope(ev, poly, x, r.curvature, mu)
        new = mu + (r.fuel_kg - target) / -slope if slope < 0.0 else np.nan
        if not lo_mu < new < hi_mu:
            new = (0.5 * (lo_mu + hi_mu) if np.isfinite(hi_mu)
                   else max(10.0 * mu, prob.fuel_cost_per_kg, 1.0))
        if mu >= _MU_MAX:  # at the largest multiplier still above the budget: fuel short
            return None, mu, its
        mu = min(new, _MU_MAX)
        r = face_frank_wolfe(prob, poly, start_s=x, fuel_multiplier=mu, gap_rel_tol=gap_rel_tol,
                             max_iter=max_iter, objective=ev)
        its += r.iterations
    if best is None:
        return None, mu, its
    return best, best_mu, its


def _fuel_bisection(
    prob: SpeedProblem, poly, res0: FWResult, opts: dict, fuel_tol_kg: float
) -> tuple[FWResult | None, float, int]:
    """Smallest μ ≥ 0 whose Lagrangian minimiser meets the fuel budget (fuel decreases in μ)."""
    budget = prob.fuel_budget_kg
    lo_mu, hi_mu = 0.0, max(1.0, prob.fuel_cost_per_kg)
    active = res0.active
    its = 0
    while True:
        r = frank_wolfe(prob, poly, active=active, fuel_multiplier=hi_mu, **opts)
        its += r.iterations
        if r.fuel_kg <= budget:
            best = r
            break
        if hi_mu > 1e12:
            return None, hi_mu, its
        lo_mu, hi_mu, active = hi_mu, hi_mu * 10.0, r.active
    for _ in range(60):
        if best.fuel_kg >= budget - fuel_tol_kg:
            break
        mid = 0.5 * (lo_mu + hi_mu)
        r = frank_wolfe(prob, poly, active=best.active, fuel_multiplier=mid, **opts)
        its += r.iterations
        if r.fuel_kg <= budget:
            best, hi_mu = r, mid
        else:
            lo_mu = mid
        if hi_mu - lo_mu <= 1e-9 * hi_mu:
            break
    return best, hi_mu, its
