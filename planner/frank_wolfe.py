"""Frank-Wolfe speed optimisation of a path (paper §3.1): away-step or pairwise, with its gap."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.criterion import value_grad
from planner.lmo import ChainPolytope, linear_minimiser
from planner.path_problem import SpeedProblem


@dataclass(frozen=True)
class FWResult:
    """Inner result: durations (s), Lagrangian value, fuel (kg), FW gap (money), iterations."""

    durations_s: np.ndarray
    value: float
    fuel_kg: float
    gap: float
    iterations: int


def frank_wolfe(
    prob: SpeedProblem,
    poly: ChainPolytope,
    x0_s: np.ndarray,
    *,
    fuel_multiplier: float = 0.0,
    variant: str = "away",
    gap_rel_tol: float = 1e-8,
    max_iter: int = 2000,
) -> FWResult:
    """Minimise g + μ·fuel over the chain polytope from a feasible x0 (atoms start at x0)."""
    if variant not in ("away", "pairwise", "vanilla"):
        raise ValueError(f"unknown Frank-Wolfe variant {variant!r}")
    x = np.array(x0_s, dtype=float)
    atoms: dict[bytes, list] = {x.tobytes(): [x.copy(), 1.0]}
    f, grad, fuel = value_grad(prob, x, fuel_multiplier=fuel_multiplier)
    lip = None
    gap = np.inf
    it = 0
    for it in range(1, max_iter + 1):  # noqa: B007
        s = linear_minimiser(poly, grad)
        gap = float(grad @ (x - s))
        if gap <= gap_rel_tol * max(1.0, abs(f)):
            break
        d_fw = s - x
        if variant == "vanilla":
            d, gmax, mode, vkey = d_fw, 1.0, "fw", None
        else:
            vkey = max(atoms, key=lambda k: float(grad @ atoms[k][0]))
            v, wv = atoms[vkey]
            if variant == "pairwise":
                d, gmax, mode = s - v, wv, "pw"
            elif gap >= float(grad @ (v - x)) or len(atoms) == 1:
                d, gmax, mode = d_fw, 1.0, "fw"
            else:
                d, gmax, mode = x - v, wv / max(1.0 - wv, 1e-300), "away"
        slope = float(grad @ d)
        dd = float(d @ d)
        if slope >= 0 or dd == 0.0:
            break
        if lip is None:  # curvature estimate from a small probe step
            eps = 1e-4 * gmax
            _, g2, _ = value_grad(prob, x + eps * d, fuel_multiplier=fuel_multiplier)
            lip = max(float((g2 - grad) @ d) / (eps * dd), 1e-12)
        while True:  # backtracking on the quadratic upper model (adaptive step)
            gamma = min(-slope / (lip * dd), gmax)
            xn = x + gamma * d
            fn, gn, fueln = value_grad(prob, xn, fuel_multiplier=fuel_multiplier)
            if fn <= f + gamma * slope + 0.5 * gamma**2 * lip * dd + 1e-12 * abs(f):
                break
            lip *= 2.0
            if lip > 1e30:
                break
        lip *= 0.6
        x, f, grad, fuel = xn, fn, gn, fueln
        _update_atoms(atoms, mode, gamma, gmax, s, vkey)
    return FWResult(x, f, fuel, max(gap, 0.0), it)


def _update_atoms(atoms: dict, mode: str, gamma: float, gmax: float, s: np.ndarray, vkey) -> None:
    skey = s.tobytes()
    if mode == "fw":
        for a in atoms.values():
            a[1] *= 1.0 - gamma
        atoms.setdefault(skey, [s.copy(), 0.0])[1] += gamma
        if gamma >= 1.0:
            atoms.clear()
            atoms[skey] = [s.copy(), 1.0]
    elif mode == "away":
        for a in atoms.values():
            a[1] *= 1.0 + gamma
        atoms[vkey][1] -= gamma
        if gamma >= gmax:
            del atoms[vkey]
    else:  # pairwise: move weight γ from v to s
        atoms[vkey][1] -= gamma
        atoms.setdefault(skey, [s.copy(), 0.0])[1] += gamma
        if gamma >= gmax:
            del atoms[vkey]
    for k in [k for k, a in atoms.items() if a[1] <= 1e-14]:
        del atoms[k]
