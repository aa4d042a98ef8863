"""Frank-Wolfe with in-face Newton steps (Freund, Grigas and Mazumder 2017, "An extended
Frank-Wolfe method with in-face directions") on the chain polytope of a path's durations.

The step is, first, a Newton step inside the face of the polytope the iterate lies on (bounds
held, arrival windows held as equalities, a bound or window released when its multiplier has
the wrong sign: the KKT system of the face, solved exactly for the diagonal Hessian of the
separable fuel and time terms), with a ratio test to the face's boundary; when that step does
not decrease f, the Frank-Wolfe step towards the vertex s = LMO(∇f) with its quadratic-model
step size. The Frank-Wolfe gap ∇f·(x − s), the certificate (f(x) − f* ≤ gap for a convex f) of
paper §3.1, is the stopping test: it is computed whenever the face's Newton decrement −∇f·d
has fallen below the tolerance (before that the iterate is not optimal: no LMO is needed to
say so) and at the end, so that every answer carries its gap. No atoms are kept: a warm start
is any feasible duration vector. The curvature is the objective's exact Hessian diagonal
(`planner.speed_eval`), so that on a problem without danger zones the steps are Newton's on
the KKT conditions and converge quadratically.

By default the solve runs compiled, in one call (`planner.face_kernel`, numba), where the
problem's flow curves give their cubic pieces (the JSBSim table's do); the Python code here is
the reference it agrees with and the path for other curves (`compiled=False`, or
`planner.speed_eval.COMPILED = False` for every solve).
"""

from __future__ import annotations

from itertools import accumulate

import numpy as np

from planner import speed_eval
from planner.frank_wolfe import FWResult
from planner.lmo import ChainPolytope, feasible_near, linear_minimiser
from planner.path_problem import SpeedProblem
from planner.speed_eval import FrozenObjective

_ARMIJO = 1e-4  # sufficient-decrease fraction of the Newton and FW steps' predicted slope
_BACKTRACKS = 6  # halvings of a Newton step before the FW step is taken instead
_ACTIVE_REL = 1e-9  # a bound or window within this fraction of the band counts as held


class _Face:
    """Per-solve constants of the face tests (as Python lists: the tests run leg by leg, and
    on a path's few legs plain floats beat array calls): bounds less their tolerance (s),
    arrival bounds less theirs, squared widths (s²)."""

    def __init__(self, poly: ChainPolytope):
        lo, hi = poly.lo_s, poly.hi_s
        width = hi - lo
        tol = _ACTIVE_REL * (width + 1.0)
        self.poly, self.lo, self.hi = poly, lo, hi
        self.lo_l, self.hi_l = lo.tolist(), hi.tolist()
        self.lo_t, self.hi_t = (lo + tol).tolist(), (hi - tol).tolist()
        self.width2 = width * width
        self.box_only = poly.box_only
        if not poly.box_only:
            tol_s = np.cumsum(tol)
            self.arr_lo, self.arr_hi = poly.arr_lo_s.tolist(), poly.arr_hi_s.tolist()
            self.arr_lo_t = (poly.arr_lo_s + tol_s).tolist()
            self.arr_hi_t = (poly.arr_hi_s - tol_s).tolist()


def _fixed(at_lo: list, at_hi: list, eff: list) -> list:
    """Legs held at a bound: at the bound their (effective) gradient pushes against."""
    return [(lo and e > 0.0) or (hi and e < 0.0) or (lo and hi)
            for lo, hi, e in zip(at_lo, at_hi, eff, strict=True)]


def _segment_prices(v: list, w: list, wins: list) -> list | None:
    """Per segment closed by a held window, the price λ that makes Σ_free (v + λ)/h vanish
    (w = 1/h on free legs, 0 on fixed ones), then 0 after the last; None with the index of a
    window that closes no free duration (implied by the one before) as (None, k)."""
    cw = list(accumulate(w))
    cv = list(accumulate(vi * wi for vi, wi in zip(v, w, strict=True)))
    lam, prev_v, prev_w = [], 0.0, 0.0
    for k, j in enumerate(wins):
        den = cw[j] - prev_w
        if den <= 0.0:
            return [None, k]
        lam.append(-(cv[j] - prev_v) / den)
        prev_v, prev_w = cv[j], cw[j]
    lam.append(0.0)
    return lam


def _priced(v: list, lam: list, wins: list) -> list:
    """v plus the price of each leg's segment."""
    eff, k = [], 0
    for i, vi in enumerate(v):
        eff.append(vi + lam[k])
        if k < len(wins) and i == wins[k]:
            k += 1
    return eff


def _active_face(x: np.ndarray, g: np.ndarray, h: np.ndarray, face: _Face
                 ) -> tuple[list, list, list, list]:
    """The face of x the Newton step keeps: (legs held at a bound, held windows, the
    segments' prices, 1/h), a bound or window whose multiplier would have the wrong sign
    released (projected-Newton rule)."""
    xl, gl = x.tolist(), g.tolist()
    inv = [1.0 / v for v in h.tolist()]
    at_lo = [a <= b for a, b in zip(xl, face.lo_t, strict=True)]
    at_hi = [a >= b for a, b in zip(xl, face.hi_t, strict=True)]
    fixed = _fixed(at_lo, at_hi, gl)
    if face.box_only:
        return fixed, [], [0.0], inv
    s = list(accumulate(xl))
    upl = [a >= b for a, b in zip(s, face.arr_hi_t, strict=True)]
    downl = [a <= b for a, b in zip(s, face.arr_lo_t, strict=True)]
    wins = [j for j, (u, d) in enumerate(zip(upl, downl, strict=True)) if u or d]
    lam = [0.0]
    for _ in range(2 * len(xl) + len(wins) + 2):  # until the held set and the free set agree
        if not wins:
            return _fixed(at_lo, at_hi, gl), [], [0.0], inv
        w = [0.0 if f else ii for f, ii in zip(fixed, inv, strict=True)]
        lam = _segment_prices(gl, w, wins)
        if lam[0] is None:  # no free duration since the last held window: implied, drop it
            wins.pop(lam[1])
            continue
        drop = None
        for k, j in enumerate(wins):  # a held window whose multiplier has the wrong sign
            if not (upl[j] and downl[j]):
                eta = lam[k] - lam[k + 1]
                if (upl[j] and eta < 0) or (downl[j] and eta > 0):
                    drop = k
                    break
        if drop is not None:
            wins.pop(drop)
            continue
        eff = [0.0 if abs(e) <= 1e-12 * abs(v) else e  # a price that cancels v: zero
               for e, v in zip(_priced(gl, lam, wins), gl, strict=True)]
        new_fixed = _fixed(at_lo, at_hi, eff)
        if new_fixed == fixed:
            break
        fixed = new_fixed
    return fixed, wins, lam, inv


def _in_face(v: list, fixed: list, wins: list, lam: list, inv: list) -> np.ndarray:
    """−(v + segment price)/h on the free legs, 0 on the held ones."""
    eff = _priced(v, lam, wins) if wins else v
    return np.array([0.0 if f else -e * ii for f, e, ii in zip(fixed, eff, inv, strict=True)])


def _face_direction(x: np.ndarray, g: np.ndarray, h: np.ndarray, face: _Face) -> np.ndarray:
    """Diagonal-Newton direction (s) in the face of x (`_active_face`): held bounds fixed,
    held windows kept as equalities on the arrival times. The Newton step of the face's KKT
    system."""
    fixed, wins, lam, inv = _active_face(x, g, h, face)
    return _in_face(g.tolist(), fixed, wins, lam, inv)


def face_response(x: np.ndarray, g: np.ndarray, h: np.ndarray, poly: ChainPolytope,
                  v: np.ndarray) -> np.ndarray:
    """How the in-face optimum at x moves (s per unit) when v is added to the gradient: −P·v/h
    on the face that x's gradient g holds (the Newton system's response, e.g. to the fuel
    multiplier with v = d fuel/d T)."""
    fixed, wins, _, inv = _active_face(x, g, h, _Face(poly))
    vl = v.tolist()
    lam = _segment_prices(vl, [0.0 if f else ii for f, ii in zip(fixed, inv, strict=True)],
                          wins) if wins else [0.0]
    if lam[0] is None:
        lam = [0.0] * (len(wins) + 1)
    return _in_face(vl, fixed, wins, lam, inv)


def fuel_slope(ev: FrozenObjective, poly: ChainPolytope, x: np.ndarray, h: np.ndarray,
               mu: float, *, compiled: bool | None = None) -> float:
    """d fuel/d μ (kg per money/kg) of the in-face optimum at x, h the solve's curvature:
    dfuel·(dx/dμ), dx/dμ the face's response to the fuel multiplier (`face_response` with
    v = d fuel/d T, on the face that the gradient at μ holds); compiled as
    `face_frank_wolfe` where it can be."""
    data = ev.kernel_data() if (speed_eval.COMPILED if compiled is None else compiled) else None
    if data is not None and ev.n:
        from planner.face_kernel import fuel_slope as kernel_fuel_slope

        return kernel_fuel_slope(*data, _polytope_arrays(poly), bool(poly.box_only),
                                 np.array(x, dtype=float), np.array(h, dtype=float), float(mu))
    _, g, _ = ev(x, mu)
    dfuel = ev._fuel(x)[1]
    return float(dfuel @ face_response(x, g, h, poly, dfuel))


def _max_step(x: np.ndarray, d: np.ndarray, face: _Face) -> float:
    """Largest α ≤ 1 keeping x + α·d in the polytope (ratio test on bounds and windows)."""
    alpha = 1.0
    xl, dl = x.tolist(), d.tolist()
    noise = 1e-9 * sum(abs(di) for di in dl)  # a component this small: a held equality's rounding
    for xi, di, lo, hi in zip(xl, dl, face.lo_l, face.hi_l, strict=True):
        if di > noise:
            r = (hi - xi) / di
        elif di < -noise:
            r = (lo - xi) / di
        else:
            continue
        if r < alpha:
            alpha = r
    if not face.box_only:
        s = ds = 0.0
        for xi, di, lo, hi in zip(xl, dl, face.arr_lo, face.arr_hi, strict=True):
            s += xi
            ds += di
            if abs(ds) <= noise:  # a held window, up to rounding
                continue
            r = ((hi if ds > 0.0 else lo) - s) / ds
            if r < alpha:
                alpha = r
    return max(alpha, 0.0)


def separable_start(ev: FrozenObjective, lo_s: np.ndarray, hi_s: np.ndarray, *,
                    price: np.ndarray | float = 0.0, mu: float = 0.0, points: int = 16
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Per-leg minimiser (s) over its duration box of the leg's own cost plus price·T (the
    separable part of the problem, its coupling frozen as `price`), and the curvature there
    (money/s²): the slopes on a grid of every leg's box in one evaluation, the first sign
    change bracketed, then the secant root inside the bracket. A start for the solvers."""
    n = len(lo_s)
    u = _GRIDS.get(points)
    if u is None:
        u = _GRIDS[points] = np.linspace(0.0, 1.0, points)[:, None]
    w = hi_s - lo_s
    slope = ev.leg_slopes(lo_s + w * u, mu) + price  # (points, n)
    k = np.count_nonzero(slope < 0.0, axis=0)  # slopes increase along a convex leg's box
    kk = np.minimum(np.maximum(k, 1), points - 1)
    flat = slope.ravel()
    i1 = kk * n + np.arange(n)
    s0, s1 = flat[i1 - n], flat[i1]
    dt = w * (1.0 / (points - 1))  # the grid's step on each leg (s)
    t0 = lo_s + dt * (kk - 1)
    rise = s1 - s0
    ok = (rise > 0.0) & (dt > 0.0)
    rise_ok = np.where(ok, rise, 1.0)
    x = np.minimum(np.maximum(t0 - s0 * dt / rise_ok, t0), t0 + dt)  # the secant's root
    x = np.where(k == 0, lo_s, np.where(k == points, hi_s, np.where(ok, x, t0 + 0.5 * dt)))
    h = rise_ok / np.maximum(dt, 1e-12)
    if not ok.all():  # a flat or non-convex bracket: its curvature from the whole box instead
        h = np.where(ok, h, (flat[-n:] - flat[:n]) / np.maximum(w, 1e-12))
    return x, np.maximum(h, 1e-12 * (np.abs(s0) + 1.0))


_GRIDS: dict[int, np.ndarray] = {}  # the separable start's grids on [0, 1], by size

_NO_START = np.empty(0)


def _polytope_arrays(poly: ChainPolytope) -> np.ndarray:
    """The polytope's duration and arrival bounds (4, n), s, stacked once and kept on it."""
    pol = poly.__dict__.get("_stacked")
    if pol is None:
        pol = np.array((poly.lo_s, poly.hi_s, poly.arr_lo_s, poly.arr_hi_s), dtype=float)
        object.__setattr__(poly, "_stacked", pol)
    return pol


def _compiled_solve(ev: FrozenObjective, poly: ChainPolytope, start_s, mu: float,
                    gap_rel_tol: float, max_iter: int) -> FWResult | None:
    """The solve in one compiled call (`planner.face_kernel.solve`, imported, hence numba,
    on first use), None when the problem's curves have no cubic pieces to give it."""
    data = ev.kernel_data() if isinstance(ev, FrozenObjective) else None
    if data is None or ev.n == 0:
        return None
    from planner.face_kernel import solve

    has_start = start_s is not None
    start = np.array(start_s, dtype=float) if has_start else _NO_START
    x, f, fuel, gap, it, h, evals = solve(*data, _polytope_arrays(poly), bool(poly.box_only),
                                          start, has_start, float(mu), float(gap_rel_tol),
                                          int(max_iter))
    ev.evaluations += evals
    return FWResult(x, f, fuel, gap, it, (), (), h)


def face_frank_wolfe(
    prob: SpeedProblem,
    poly: ChainPolytope,
    *,
    start_s: np.ndarray | None = None,
    fuel_multiplier: float = 0.0,
    gap_rel_tol: float = 1e-8,
    max_iter: int = 500,
    objective: FrozenObjective | None = None,
    curvature: np.ndarray | None = None,
    compiled: bool | None = None,
) -> FWResult:
    """Minimise g + μ·fuel over the chain polytope from a feasible point near start_s (default:
    the separable problem's minimiser); stop when the Frank-Wolfe gap is ≤ gap_rel_tol ·
    max(1, |f|). `curvature` is accepted for warm starts but the exact diagonal is used.
    `compiled` (default `planner.speed_eval.COMPILED`): the same algorithm in one compiled call
    (`planner.face_kernel`) where the curves allow it, else this Python code."""
    del curvature  # the evaluator's exact diagonal replaces a carried-over estimate
    ev = objective if objective is not None else prob.objective
    mu = fuel_multiplier
    if speed_eval.COMPILED if compiled is None else compiled:
        res = _compiled_solve(ev, poly, start_s, mu, gap_rel_tol, max_iter)
        if res is not None:
            return res
    lo, hi = poly.lo_s, poly.hi_s
    face = _Face(poly)
    if start_s is None:  # the separable problem's minimiser, its coupling at mid-band frozen
        price = ev.coupling(0.5 * (lo + hi))
        start_s = separable_start(ev, lo, hi, price=price, mu=mu)[0]
    x = (np.clip(start_s, lo, hi) if poly.box_only
         else feasible_near(poly, np.asarray(start_s, dtype=float)))
    f, g, fuel, h = ev.evaluate(x, mu)
    gap, it = np.inf, 0
    for it in range(1, max_iter + 1):  # noqa: B007
        tol_f = gap_rel_tol * max(1.0, abs(f))
        d = _face_direction(x, g, h, face)
        slope = float(g @ d)
        s = None
        newton = slope < 0.0
        # In the right face, gap ≤ √(Newton decrement · Σ h·width²) (Cauchy-Schwarz): the LMO
        # is called when that bound no longer says the gap is above the tolerance.
        if -slope * float(h @ face.width2) <= tol_f * tol_f:
            s = linear_minimiser(poly, g)
            gap = float(g @ (x - s))
            if gap <= tol_f:
                break
            dfw = s - x  # the step predicted to decrease f the more: Newton's or FW's
            curv = float(h @ (dfw * dfw))
            pred_fw = gap * gap / (2.0 * curv) if curv > gap else gap - 0.5 * curv
            newton = newton and -0.5 * slope >= pred_fw
        accepted = False
        if newton:
            alpha = _max_step(x, d, face)
            for _ in range(_BACKTRACKS):
                if alpha <= 0.0:
                    break
                xn = np.minimum(np.maximum(x + alpha * d, lo), hi)
                fn, gn, fueln, hn = ev.evaluate(xn, mu)
                if fn <= f + _ARMIJO * alpha * slope:
                    accepted = True
                    break
                alpha *= 0.5
        if not accepted:  # the Frank-Wolfe step towards s, step from the curvature model
            if s is None:
                s = linear_minimiser(poly, g)
                gap = float(g @ (x - s))
            if gap <= tol_f:  # the Newton step stalled at a point the gap certifies
                break
            d = s - x
            slope = -gap
            curv = float(h @ (d * d))
            gamma = min(1.0, gap / curv) if curv > 0 else 1.0  # > 0: the gap is above tol_f
            for _ in range(30):
                xn = np.minimum(np.maximum(x + gamma * d, lo), hi)
                fn, gn, fueln, hn = ev.evaluate(xn, mu)
                if fn <= f + _ARMIJO * gamma * slope:
                    accepted = True
                    break
                gamma *= 0.5
            if not accepted:
                break  # no decrease along the FW direction at machine precision: stalled
        x, f, g, fuel, h = xn, fn, gn, fueln, hn
        gap = np.inf
    if not np.isfinite(gap):  # out of iterations after a step: the gap of the last iterate
        gap = float(g @ (x - linear_minimiser(poly, g)))
    return FWResult(x, f, fuel, max(gap, 0.0), it, (), (), h)
