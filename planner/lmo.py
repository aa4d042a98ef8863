"""Linear minimisation over {lo ≤ T ≤ hi, A ≤ cumsum(T) ≤ B}, solved combinatorially (no LP solver).

The polytope is a chain of difference constraints on arrival times S_j = Σ_{i≤j} T_i; the linear
objective Σ c_i T_i = Σ_j (c_j − c_{j+1}) S_j is minimised by backward dynamic programming over
convex piecewise-linear value functions, then a forward clip of each stage's minimiser.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ChainPolytope:
    """Duration box and tightened arrival-time intervals [L_j, U_j] (s, relative to the start)."""

    lo_s: np.ndarray
    hi_s: np.ndarray
    arr_lo_s: np.ndarray
    arr_hi_s: np.ndarray
    box_only: bool  # the arrival windows cut nothing off the box


def chain_polytope(
    lo_s: np.ndarray, hi_s: np.ndarray, win_lo_s: np.ndarray, win_hi_s: np.ndarray,
    *, tol_s: float = 1e-9,
) -> ChainPolytope | None:
    """Propagate windows forward and backward; None when some window is unreachable."""
    n = len(lo_s)
    cum_lo, cum_hi = np.cumsum(lo_s), np.cumsum(hi_s)
    if np.all(win_lo_s <= cum_lo + tol_s) and np.all(win_hi_s >= cum_hi - tol_s):
        return ChainPolytope(lo_s, hi_s, cum_lo, cum_hi, True)
    big_l, big_u = np.empty(n), np.empty(n)
    prev_l = prev_u = 0.0
    for j in range(n):
        big_l[j] = max(win_lo_s[j], prev_l + lo_s[j])
        big_u[j] = min(win_hi_s[j], prev_u + hi_s[j])
        if big_l[j] > big_u[j] + tol_s:
            return None
        big_u[j] = max(big_u[j], big_l[j])
        prev_l, prev_u = big_l[j], big_u[j]
    for j in range(n - 2, -1, -1):
        big_l[j] = max(big_l[j], big_l[j + 1] - hi_s[j + 1])
        big_u[j] = min(big_u[j], big_u[j + 1] - lo_s[j + 1])
    return ChainPolytope(lo_s, hi_s, big_l, big_u, False)


def feasible_near(poly: ChainPolytope, target_s: np.ndarray, *, snap_s: float = 1e-3) -> np.ndarray:
    """A feasible duration vector close to target_s; values within snap_s of a bound are put on it.

    Snapping puts a warm start exactly on the face it nearly touches, so that Frank-Wolfe's
    atoms (which start at this point) do not have to be shed geometrically to reach that face.
    """
    def snap(v: float, a: float, b: float) -> float:
        v = min(max(v, a), max(a, b))
        if v - a < snap_s:
            return a
        if b - v < snap_s:
            return b
        return v

    out = np.empty(len(target_s))
    s = 0.0
    for j in range(len(target_s)):
        a = s + poly.lo_s[j]
        b = s + poly.hi_s[j]
        nxt = snap(s + target_s[j], a, b)
        if not poly.box_only:
            a2, b2 = max(poly.arr_lo_s[j], a), min(poly.arr_hi_s[j], b)
            nxt = snap(nxt, a2, b2)
        out[j] = nxt - s
        s = nxt
    return out


def _interp(xs: list[float], ys: list[float], x: float) -> float:
    k = bisect.bisect_left(xs, x)
    if k <= 0:
        return ys[0]
    if k >= len(xs):
        return ys[-1]
    x0, x1 = xs[k - 1], xs[k]
    if x1 <= x0:
        return ys[k]
    return ys[k - 1] + (ys[k] - ys[k - 1]) * (x - x0) / (x1 - x0)


def linear_minimiser(poly: ChainPolytope, c: np.ndarray) -> np.ndarray:
    """Vertex argmin_T c·T over the chain polytope (exact)."""
    if poly.box_only:
        return np.where(c > 0, poly.lo_s, poly.hi_s)
    n = len(c)
    d = np.append(c[:-1] - c[1:], c[-1])
    big_l, big_u, lo, hi = poly.arr_lo_s, poly.arr_hi_s, poly.lo_s, poly.hi_s
    xs = [float(big_l[-1]), float(big_u[-1])]
    ys = [d[-1] * xs[0], d[-1] * xs[1]]
    argmins = [0.0] * n
    for j in range(n - 1, -1, -1):
        m = ys.index(min(ys))
        argmins[j] = xs[m]
        if j == 0:
            break
        # window minimum of V_j over [s + lo_j, s + hi_j]: left branch shifted by hi, right by lo
        wx = [x - hi[j] for x in xs[: m + 1]] + [x - lo[j] for x in xs[m:]]
        wy = ys[: m + 1] + ys[m:]
        a, b = float(big_l[j - 1]), float(big_u[j - 1])
        ya, yb = _interp(wx, wy, a), _interp(wx, wy, b)
        inner = [(x, y) for x, y in zip(wx, wy, strict=True) if a < x < b]
        xs = [a] + [p[0] for p in inner] + [b]
        ys = [ya] + [p[1] for p in inner] + [yb]
        dj = float(d[j - 1])
        ys = [y + dj * x for x, y in zip(xs, ys, strict=True)]
    s_prev, out = 0.0, np.empty(n)
    for j in range(n):
        a = max(big_l[j], s_prev + lo[j])
        b = min(big_u[j], s_prev + hi[j])
        s = min(max(argmins[j], a), max(a, b))
        out[j] = s - s_prev
        s_prev = s
    return out
