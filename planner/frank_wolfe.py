"""Frank-Wolfe speed optimisation of a path (paper §3.1): away-step or pairwise, with its gap.

Atoms are vertices of the chain polytope, each stored with the linear objective c that produced
it, so that a warm start (parent's atoms, or atoms after a re-freeze of the bounds) re-creates
exact vertices of the new polytope by calling the combinatorial LMO again.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from planner.criterion import value_grad
from planner.lmo import ChainPolytope, linear_minimiser
from planner.path_problem import SpeedProblem

Atoms = tuple[tuple[np.ndarray, float], ...]  # (objective c that yields the vertex, weight)


@dataclass(frozen=True)
class FWResult:
    """Inner result: durations (s), Lagrangian value, fuel (kg), FW gap (money), iterations."""

    durations_s: np.ndarray
    value: float
    fuel_kg: float
    gap: float
    iterations: int
    atoms: Atoms


def box_decomposition(poly: ChainPolytope, x_s: np.ndarray) -> Atoms:
    """x (clipped to the box) as a convex combination of ≤ n+1 box vertices (staircase)."""
    width = poly.hi_s - poly.lo_s
    u = np.where(width > 0, (np.clip(x_s, poly.lo_s, poly.hi_s) - poly.lo_s)
                 / np.where(width > 0, width, 1.0), 0.0)
    levels = np.unique(np.concatenate([[0.0, 1.0], u]))[::-1]  # 1 = θ_0 > θ_1 > … > 0
    atoms = []
    for hi_level, lo_level in pairwise(levels):
        w = float(hi_level - lo_level)
        if w > 0:  # vertex: coordinates with u ≥ hi_level at hi, others at lo
            atoms.append((np.where(u >= hi_level, -1.0, 1.0), w))
    return tuple(atoms)


def _rebuild(poly: ChainPolytope, atoms: Atoms) -> dict[bytes, list]:
    """Vertices of this polytope for the stored objectives (one LMO per atom), weights kept."""
    out: dict[bytes, list] = {}
    total = sum(w for _, w in atoms)
    for c, w in atoms:
        v = linear_minimiser(poly, c)
        k = v.tobytes()
        if k in out:
            out[k][1] += w / total
        else:
            out[k] = [v, w / total, c]
    return out


def frank_wolfe(
    prob: SpeedProblem,
    poly: ChainPolytope,
    *,
    atoms: Atoms | None = None,
    start_s: np.ndarray | None = None,
    fuel_multiplier: float = 0.0,
    variant: str = "away",
    gap_rel_tol: float = 1e-8,
    max_iter: int = 2000,
    stall_iters: int = 50,
    stall_rel: float = 1e-12,
) -> FWResult:
    """Minimise g + μ·fuel over the chain polytope; start from atoms, else from LMO(∇g(start))."""
    if variant not in ("away", "pairwise", "vanilla"):
        raise ValueError(f"unknown Frank-Wolfe variant {variant!r}")
    if not atoms and start_s is not None and poly.box_only:
        atoms = box_decomposition(poly, start_s)
    if not atoms:
        x_ref = 0.5 * (poly.lo_s + poly.hi_s) if start_s is None else start_s
        _, g_ref, _ = value_grad(prob, x_ref, fuel_multiplier=fuel_multiplier)
        atoms = ((g_ref, 1.0),)
    act = _rebuild(poly, atoms)
    x = sum(a[1] * a[0] for a in act.values())
    f, grad, fuel = value_grad(prob, x, fuel_multiplier=fuel_multiplier)
    lip = None
    gap = np.inf
    it = 0
    history = [f]  # objective values, to stop when progress over stall_iters steps is nil
    for it in range(1, max_iter + 1):  # noqa: B007
        s = linear_minimiser(poly, grad)
        gap = float(grad @ (x - s))
        if gap <= gap_rel_tol * max(1.0, abs(f)):
            break
        if variant == "vanilla":
            d, gmax, mode, vkey = s - x, 1.0, "fw", None
        else:
            vkey = max(act, key=lambda k: float(grad @ act[k][0]))
            v, wv = act[vkey][0], act[vkey][1]
            if variant == "pairwise":
                d, gmax, mode = s - v, wv, "pw"
            elif gap >= float(grad @ (v - x)) or len(act) == 1:
                d, gmax, mode = s - x, 1.0, "fw"
            else:
                d, gmax, mode = x - v, wv / max(1.0 - wv, 1e-300), "away"
        c_s = grad
        slope = float(grad @ d)
        dd = float(d @ d)
        if slope >= 0 or dd == 0.0:
            break
        if lip is None:  # curvature estimate from a small probe step
            eps = 1e-4 * gmax
            _, g2, _ = value_grad(prob, x + eps * d, fuel_multiplier=fuel_multiplier)
            lip = max(float((g2 - grad) @ d) / (eps * dd), 1e-12)
        while True:  # backtracking on the quadratic upper model (adaptive step size)
            gamma = min(-slope / (lip * dd), gmax)
            xn = x + gamma * d
            fn, gn, fueln = value_grad(prob, xn, fuel_multiplier=fuel_multiplier)
            if fn <= f + gamma * slope + 0.5 * gamma**2 * lip * dd + 1e-13 * abs(f) or lip > 1e30:
                break
            lip *= 2.0
        lip *= 0.6
        x, f, grad, fuel = xn, fn, gn, fueln
        _update(act, mode, gamma, gmax, s, c_s, vkey)
        history.append(f)
        if len(history) > stall_iters and history[-stall_iters - 1] - f <= stall_rel * abs(f):
            break
    out_atoms = tuple((a[2], a[1]) for a in act.values())
    return FWResult(x, f, fuel, max(gap, 0.0), it, out_atoms)


def _update(act: dict, mode: str, gamma: float, gmax: float, s: np.ndarray, c: np.ndarray,
            vkey) -> None:
    skey = s.tobytes()
    if mode == "fw":
        if gamma >= 1.0:
            act.clear()
        for a in act.values():
            a[1] *= 1.0 - gamma
        act.setdefault(skey, [s.copy(), 0.0, c.copy()])[1] += gamma
    elif mode == "away":
        for a in act.values():
            a[1] *= 1.0 + gamma
        act[vkey][1] -= gamma
        if gamma >= gmax:
            del act[vkey]
    else:  # pairwise: move weight γ from v to s
        act[vkey][1] -= gamma
        act.setdefault(skey, [s.copy(), 0.0, c.copy()])[1] += gamma
        if gamma >= gmax:
            del act[vkey]
    for k in [k for k, a in act.items() if a[1] <= 1e-14]:
        del act[k]
