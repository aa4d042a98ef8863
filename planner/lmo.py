"""Linear minimisation over {lo ≤ T ≤ hi, A ≤ cumsum(T) ≤ B}, solved combinatorially (no LP solver).

The polytope is a chain of difference constraints on arrival times S_j = Σ_{i≤j} T_i; the linear
objective Σ c_i T_i = Σ_j (c_j − c_{j+1}) S_j is minimised by backward dynamic programming over
convex piecewise-linear value functions, then a forward clip of each stage's minimiser.
"""

from __future__ import annotations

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
    # on Python floats (indexing numpy arrays element by element costs more than the loop)
    lo, hi, w_lo, w_hi = (np.asarray(a, dtype=float).tolist()
                          for a in (lo_s, hi_s, win_lo_s, win_hi_s))
    big_l, big_u = [0.0] * n, [0.0] * n
    prev_l = prev_u = 0.0
    for j in range(n):
        a = max(w_lo[j], prev_l + lo[j])
        b = min(w_hi[j], prev_u + hi[j])
        if a > b + tol_s:
            return None
        big_l[j], big_u[j] = a, max(b, a)
        prev_l, prev_u = a, big_u[j]
    for j in range(n - 2, -1, -1):
        big_l[j] = max(big_l[j], big_l[j + 1] - hi[j + 1])
        big_u[j] = min(big_u[j], big_u[j + 1] - lo[j + 1])
    return ChainPolytope(lo_s, hi_s, np.array(big_l), np.array(big_u), False)


def feasible_near(poly: ChainPolytope, target_s: np.ndarray, *, snap_s: float = 1e-3) -> np.ndarray:
    """A feasible duration vector close to target_s; values within snap_s of a bound are put on it.

    Snapping puts a warm start exactly on the face it nearly touches, so that Frank-Wolfe's
    atoms (which start at this point) do not have to be shed geometrically to reach that face.
    """
    lo, hi = poly.lo_s.tolist(), poly.hi_s.tolist()
    target = np.asarray(target_s, dtype=float).tolist()
    box = poly.box_only
    arr_lo, arr_hi = (None, None) if box else (poly.arr_lo_s.tolist(), poly.arr_hi_s.tolist())
    out = [0.0] * len(target)
    s = 0.0
    for j, t in enumerate(target):
        a, b = s + lo[j], s + hi[j]
        if not box:  # the arrival window too, as a second clip and snap
            a2, b2 = max(arr_lo[j], a), min(arr_hi[j], b)
        v = min(max(s + t, a), max(a, b))
        v = a if v - a < snap_s else (b if b - v < snap_s else v)
        if not box:
            v = min(max(v, a2), max(a2, b2))
            v = a2 if v - a2 < snap_s else (b2 if b2 - v < snap_s else v)
        out[j] = v - s
        s = v
    return np.array(out)


def linear_minimiser(poly: ChainPolytope, c: np.ndarray) -> np.ndarray:
    """Vertex argmin_T c·T over the chain polytope (exact)."""
    box = np.where(c > 0, poly.lo_s, poly.hi_s)
    if poly.box_only:
        return box
    cum = np.cumsum(box)  # the box's minimiser is exact when it meets every arrival window
    if np.all(cum >= poly.arr_lo_s - 1e-9) and np.all(cum <= poly.arr_hi_s + 1e-9):
        return box
    n = len(c)
    cl = c.tolist()
    d = [cl[j] - cl[j + 1] for j in range(n - 1)] + [cl[-1]]
    big_l, big_u = poly.arr_lo_s.tolist(), poly.arr_hi_s.tolist()
    lo, hi = poly.lo_s.tolist(), poly.hi_s.tolist()
    # V_j(s), convex piecewise linear on [x0, x0 + Σ lens]: segments of increasing slope, stored
    # as base slopes plus a common offset (adding d_j·s to V shifts every slope by d_j)
    x0, lens, base, off = big_l[-1], [big_u[-1] - big_l[-1]], [0.0], d[-1]
    argmins = [0.0] * n
    for j in range(n - 1, -1, -1):
        pos, k = x0, 0
        while k < len(base) and base[k] + off < 0.0:
            pos += lens[k]
            k += 1
        argmins[j] = pos
        if j == 0:
            break
        # window minimum over [s + lo_j, s + hi_j]: decreasing part shifted by hi, increasing
        # part by lo, a flat piece of length hi − lo between them
        if hi[j] > lo[j]:
            base.insert(k, -off)
            lens.insert(k, hi[j] - lo[j])
        x0 -= hi[j]
        a, b = big_l[j - 1], big_u[j - 1]  # restrict to the (tightened) domain of S_{j-1}
        cut = a - x0
        while cut > 0.0 and lens:
            if lens[0] <= cut:
                cut -= lens.pop(0)
                base.pop(0)
            else:
                lens[0] -= cut
                cut = 0.0
        x0 = a
        excess = sum(lens) - max(b - a, 0.0)
        while excess > 0.0 and lens:
            if lens[-1] <= excess:
                excess -= lens.pop()
                base.pop()
            else:
                lens[-1] -= excess
                excess = 0.0
        off += d[j - 1]
    s_prev, out = 0.0, np.empty(n)
    for j in range(n):
        a = max(big_l[j], s_prev + lo[j])
        b = min(big_u[j], s_prev + hi[j])
        s = min(max(argmins[j], a), max(a, b))
        out[j] = s - s_prev
        s_prev = s
    return out
