"""The whole in-face Newton Frank-Wolfe solve of `planner.face_fw` in one compiled call (numba),
for frozen problems whose flow curves are cubic pieces per phase (`TableCurves`'
`kernel_arrays`).

The same algorithm as the Python reference, rule for rule and with the same tolerances: the
frozen objective of `planner.speed_eval.FrozenObjective` (wind triangle TAS, the level phase
and the vertical phase that moves with it, split legs' fixed vertical fuel, survival and its
10 % curvature floor, the 1e-9 relative floor), the separable start, the active face (held
bounds, held windows and their segment prices, released on a wrong-signed multiplier), the
ratio test, the Armijo backtracking of the Newton step, the Frank-Wolfe fallback step, the
gap certificate and the chain polytope's LMO (`planner.lmo`: backward DP, forward clip) and
`feasible_near`. Sums run in loop order where numpy's may pair them, so answers agree with the
Python path to rounding, hence to the certificate's tolerance, not bit for bit.

Compiled on first call (`cache=True`: the machine code is kept in __pycache__, so a fresh
process loads it instead of compiling); importing this module compiles nothing.

Per-leg data (`legs`, shaped (7, n)): ground (m), wind along (m/s), wind across (m/s), climb
time (s), vertical-phase TAS of split legs (m/s, NaN on one-TAS legs), exposure (1/s), transmit
profit (money). Scalars (`scal`): initial survival, price of the aircraft (money), fuel cost
(money/kg), time cost (money/s). Curves: the knots (m/s), `kp` = (uniform, first knot,
1/step, step, last piece index, pieces) and `derivs` (rows·pieces, 3, 4): per row (vertical
phases 0..n-1, level phases n..2n-1) and piece, the flow's, slope's and curvature's
coefficients along (1, dx, dx², dx³). Polytope (`pol`, (4, n)): duration bounds and
arrival-time bounds (s).
"""

from __future__ import annotations

import numpy as np
from numba import njit

_JIT = dict(cache=True, error_model="numpy", nogil=True)

_ARMIJO = 1e-4  # as planner.face_fw
_BACKTRACKS = 6
_ACTIVE_REL = 1e-9
_POINTS = 16  # the separable start's grid (planner.face_fw.separable_start's default)


@njit(**_JIT)
def _curve(r, v, knots, kp, derivs):
    """Flow, slope and curvature of curve row r at TAS v (the `TableCurves.values` lookup)."""
    n_pieces = int(kp[5])
    if kp[0] != 0.0:  # equally spaced knots: the piece by arithmetic
        u = (v - kp[1]) * kp[2]
        uc = min(max(u, 0.0), kp[4])
        k = int(uc) if uc >= 0.0 else 0
        dx = (u - k) * kp[3]
    else:  # searchsorted(inner knots, v, side="right")
        lo, hi = 0, n_pieces - 1
        while lo < hi:
            mid = (lo + hi) // 2
            if knots[mid + 1] <= v:
                lo = mid + 1
            else:
                hi = mid
        k = lo
        dx = v - knots[k]
    c = derivs[r * n_pieces + k]
    dx2 = dx * dx
    dx3 = dx2 * dx
    return (c[0, 0] + c[0, 1] * dx + c[0, 2] * dx2 + c[0, 3] * dx3,
            c[1, 0] + c[1, 1] * dx + c[1, 2] * dx2 + c[1, 3] * dx3,
            c[2, 0] + c[2, 1] * dx + c[2, 2] * dx2 + c[2, 3] * dx3)


@njit(**_JIT)
def _prepare(legs, scal, knots, kp, derivs):
    """Duration-independent per-leg data (`FrozenObjective.__init__`), rows: level ground (m),
    time offset of the level phase (s), climb time (s), wind along (m/s), cross wind² (m²/s²),
    moving vertical phase (1/0), fixed fuel (kg), exposure (1/s), profit; and the flags."""
    n = legs.shape[1]
    out = np.zeros((9, n))
    calm = True
    danger = False
    tx_sum = 0.0
    for i in range(n):
        ground, along, cross, climb = legs[0, i], legs[1, i], legs[2, i], legs[3, i]
        vert = legs[4, i]
        if along != 0.0 or cross != 0.0:
            calm = False
        if legs[5, i] != 0.0:
            danger = True
        tx_sum += legs[6, i]
        split = np.isfinite(vert)
        if split:
            gs = along + np.sqrt(max(vert * vert - cross * cross, 0.0))
            out[0, i] = ground - gs * climb
            out[1, i] = climb
            out[6, i] = _curve(i, vert, knots, kp, derivs)[0] * climb
        else:
            out[0, i] = ground
        out[2, i] = climb
        out[3, i] = along
        out[4, i] = cross * cross
        out[5, i] = 1.0 if (climb > 0.0 and not split) else 0.0
        out[7, i] = legs[5, i]
        out[8, i] = legs[6, i]
    return out, calm, danger, -tx_sum * scal[0]


@njit(**_JIT)
def _leg(i, xi, second, pre, calm, knots, kp, derivs):
    """Fuel (kg) of leg i at duration xi (s), its first and (if `second`) second derivative."""
    n = pre.shape[1]
    dt = xi - pre[1, i]
    gs = pre[0, i] / dt
    dgs = -gs / dt
    if calm:
        tas, dv = gs, dgs
        d2v = -2.0 * dgs / dt if second else 0.0
    else:
        aa = gs - pre[3, i]
        tas = np.sqrt(aa * aa + pre[4, i])
        r = aa / tas
        dv = r * dgs
        d2v = (dgs * dgs * pre[4, i] / (tas * tas * tas) - 2.0 * r * dgs / dt) if second else 0.0
    level = xi - pre[2, i]
    m0, m1, m2 = _curve(n + i, tas, knots, kp, derivs)
    s0, s1, s2 = m0 * level, m1 * level, m2 * level
    if pre[5, i] != 0.0:
        climb = pre[2, i]
        v0, v1, v2 = _curve(i, tas, knots, kp, derivs)
        s0 += v0 * climb
        s1 += v1 * climb
        s2 += v2 * climb
    fuel = s0 + pre[6, i]
    dfuel = s1 * dv + m0
    d2fuel = s2 * dv * dv + (s1 * d2v + 2.0 * m1 * dv) if second else 0.0
    return fuel, dfuel, d2fuel


@njit(**_JIT)
def _evaluate(x, mu, second, pre, calm, danger, const, scal, knots, kp, derivs, g, h, tmp):
    """`FrozenObjective.evaluate`: (g + μ·fuel, fuel kg); the gradient into g, the floored
    Hessian diagonal into h (if `second`); tmp (3, n) scratch."""
    n = x.shape[0]
    total = 0.0
    sx = 0.0
    for i in range(n):
        fu, df, d2f = _leg(i, x[i], second, pre, calm, knots, kp, derivs)
        total += fu
        sx += x[i]
        tmp[0, i] = df
        tmp[1, i] = d2f
    p0, price, cf, ct = scal[0], scal[1], scal[2] + mu, scal[3]
    if not danger:
        f = const + cf * total + ct * sx
        for i in range(n):
            g[i] = cf * tmp[0, i] + ct
        if second:
            big = 0.0
            for i in range(n):
                h[i] = cf * tmp[1, i]
                big = max(big, abs(h[i]))
            floor = 1e-9 * big + 1e-300
            for i in range(n):
                if not h[i] >= floor:
                    h[i] = floor
        return f, total
    c = 0.0
    wsum = 0.0
    for i in range(n):  # survival P_i, then the weighted profit in tmp[2]
        c += pre[7, i] * x[i]
        tmp[2, i] = pre[8, i] * (p0 * np.exp(-c))
        wsum += tmp[2, i]
    p_end = p0 * np.exp(-c)
    f = -wsum + price * (p0 - p_end) + cf * total + ct * sx
    tail = 0.0
    for i in range(n - 1, -1, -1):
        tail += tmp[2, i]
        coup = pre[7, i] * (tail + price * p_end)
        g[i] = coup + cf * tmp[0, i] + ct
        if second:
            sep = cf * tmp[1, i]
            hi_ = sep - pre[7, i] * coup
            h[i] = max(hi_, 0.1 * sep)
    if second:
        big = 0.0
        for i in range(n):
            big = max(big, abs(h[i]))
        floor = 1e-9 * big + 1e-300
        for i in range(n):
            if not h[i] >= floor:
                h[i] = floor
    return f, total


@njit(**_JIT)
def _coupling(x, pre, danger, scal, out):
    """`FrozenObjective.coupling` into out (zero without danger)."""
    n = x.shape[0]
    if not danger:
        for i in range(n):
            out[i] = 0.0
        return
    p0, price = scal[0], scal[1]
    p = np.empty(n)
    c = 0.0
    for i in range(n):
        c += pre[7, i] * x[i]
        p[i] = p0 * np.exp(-c)
    p_end = p[n - 1]
    tail = 0.0
    for i in range(n - 1, -1, -1):
        tail += pre[8, i] * p[i]
        out[i] = pre[7, i] * (tail + price * p_end)


@njit(**_JIT)
def _separable_start(lo, hi, price, mu, pre, calm, scal, knots, kp, derivs):
    """`planner.face_fw.separable_start`'s point (s): per leg, the first sign change of its
    slope on a 16-point grid of its box, then the secant's root inside the bracket."""
    n = lo.shape[0]
    pts = _POINTS
    cf, ct = scal[2] + mu, scal[3]
    slope = np.empty((pts, n))
    step = 1.0 / (pts - 1)
    for q in range(pts):
        u = q * step if q < pts - 1 else 1.0  # np.linspace's points
        for i in range(n):
            xi = lo[i] + (hi[i] - lo[i]) * u
            slope[q, i] = cf * _leg(i, xi, False, pre, calm, knots, kp, derivs)[1] + ct + price[i]
    x = np.empty(n)
    for i in range(n):
        k = 0
        for q in range(pts):
            if slope[q, i] < 0.0:
                k += 1
        kk = min(max(k, 1), pts - 1)
        s0, s1 = slope[kk - 1, i], slope[kk, i]
        w = hi[i] - lo[i]
        dt = w * (1.0 / (pts - 1))
        t0 = lo[i] + dt * (kk - 1)
        rise = s1 - s0
        ok = rise > 0.0 and dt > 0.0
        if k == 0:
            x[i] = lo[i]
        elif k == pts:
            x[i] = hi[i]
        elif ok:
            x[i] = min(max(t0 - s0 * dt / rise, t0), t0 + dt)
        else:
            x[i] = t0 + 0.5 * dt
    return x


@njit(**_JIT)
def _feasible_near(lo, hi, arr_lo, arr_hi, box, target, snap):
    """`planner.lmo.feasible_near`: a feasible point near target, values within snap of a
    bound put on it."""
    n = lo.shape[0]
    out = np.empty(n)
    s = 0.0
    for j in range(n):
        a, b = s + lo[j], s + hi[j]
        v = min(max(s + target[j], a), max(a, b))
        v = a if v - a < snap else (b if b - v < snap else v)
        if not box:
            a2, b2 = max(arr_lo[j], a), min(arr_hi[j], b)
            v = min(max(v, a2), max(a2, b2))
            v = a2 if v - a2 < snap else (b2 if b2 - v < snap else v)
        out[j] = v - s
        s = v
    return out


@njit(**_JIT)
def _lmo(c, lo, hi, big_l, big_u, box_only, out, lens, base):
    """`planner.lmo.linear_minimiser` into out: the box's vertex when it meets the windows,
    else the backward DP over convex piecewise-linear value functions (segments in lens/base,
    scratch of n + 2), then the forward clip."""
    n = c.shape[0]
    for i in range(n):
        out[i] = lo[i] if c[i] > 0 else hi[i]
    if box_only:
        return
    cum = 0.0
    inside = True
    for i in range(n):
        cum += out[i]
        if not (cum >= big_l[i] - 1e-9 and cum <= big_u[i] + 1e-9):
            inside = False
            break
    if inside:
        return
    argmins = np.empty(n)
    x0 = big_l[n - 1]
    lens[0] = big_u[n - 1] - big_l[n - 1]
    base[0] = 0.0
    m = 1
    off = c[n - 1]
    for j in range(n - 1, -1, -1):
        pos = x0
        k = 0
        while k < m and base[k] + off < 0.0:
            pos += lens[k]
            k += 1
        argmins[j] = pos
        if j == 0:
            break
        if hi[j] > lo[j]:  # insert the flat piece at k
            for q in range(m, k, -1):
                lens[q] = lens[q - 1]
                base[q] = base[q - 1]
            base[k] = -off
            lens[k] = hi[j] - lo[j]
            m += 1
        x0 -= hi[j]
        a, b = big_l[j - 1], big_u[j - 1]
        cut = a - x0
        while cut > 0.0 and m > 0:
            if lens[0] <= cut:
                cut -= lens[0]
                for q in range(m - 1):
                    lens[q] = lens[q + 1]
                    base[q] = base[q + 1]
                m -= 1
            else:
                lens[0] -= cut
                cut = 0.0
        x0 = a
        total = 0.0
        for q in range(m):
            total += lens[q]
        excess = total - max(b - a, 0.0)
        while excess > 0.0 and m > 0:
            if lens[m - 1] <= excess:
                excess -= lens[m - 1]
                m -= 1
            else:
                lens[m - 1] -= excess
                excess = 0.0
        off += c[j - 1] - c[j]
    s_prev = 0.0
    for j in range(n):
        a = max(big_l[j], s_prev + lo[j])
        b = min(big_u[j], s_prev + hi[j])
        s = min(max(argmins[j], a), max(a, b))
        out[j] = s - s_prev
        s_prev = s


@njit(**_JIT)
def _fixed(at_lo, at_hi, eff, out):
    """Legs held at a bound (`planner.face_fw._fixed`) into out; whether out changed."""
    changed = False
    for i in range(eff.shape[0]):
        v = (at_lo[i] and eff[i] > 0.0) or (at_hi[i] and eff[i] < 0.0) or (at_lo[i] and at_hi[i])
        if v != out[i]:
            changed = True
        out[i] = v
    return changed


@njit(**_JIT)
def _segment_prices(v, fixed, inv, wins, nw, lam):
    """`planner.face_fw._segment_prices` into lam (nw + 1 prices); -1, or the index of a held
    window that closes no free duration."""
    cw = 0.0
    cv = 0.0
    prev_v = 0.0
    prev_w = 0.0
    k = 0
    for i in range(v.shape[0]):
        wi = 0.0 if fixed[i] else inv[i]
        cw += wi
        cv += v[i] * wi
        if k < nw and i == wins[k]:
            den = cw - prev_w
            if den <= 0.0:
                return k
            lam[k] = -(cv - prev_v) / den
            prev_v, prev_w = cv, cw
            k += 1
    lam[nw] = 0.0
    return -1


@njit(**_JIT)
def _priced(v, lam, wins, nw, out):
    """v plus the price of each leg's segment (`planner.face_fw._priced`) into out."""
    k = 0
    for i in range(v.shape[0]):
        out[i] = v[i] + lam[k]
        if k < nw and i == wins[k]:
            k += 1


@njit(**_JIT)
def _pop(wins, nw, k):
    """Remove entry k of the first nw of wins; the new count."""
    for q in range(k, nw - 1):
        wins[q] = wins[q + 1]
    return nw - 1


@njit(**_JIT)
def _face_direction(x, g, h, lo_t, hi_t, arr_lo_t, arr_hi_t, box, d, inv, eff, lam, at_lo,
                    at_hi, fixed, upl, downl, wins):
    """The diagonal-Newton direction in the face of x (`planner.face_fw._face_direction`:
    `_active_face`, then `_in_face`) into d; the other arrays are scratch."""
    n = x.shape[0]
    for i in range(n):
        inv[i] = 1.0 / h[i]
        at_lo[i] = x[i] <= lo_t[i]
        at_hi[i] = x[i] >= hi_t[i]
        fixed[i] = False
    _fixed(at_lo, at_hi, g, fixed)
    nw = 0
    lam[0] = 0.0
    if not box:
        s = 0.0
        for j in range(n):
            s += x[j]
            upl[j] = s >= arr_hi_t[j]
            downl[j] = s <= arr_lo_t[j]
            if upl[j] or downl[j]:
                wins[nw] = j
                nw += 1
        for _ in range(2 * n + nw + 2):  # until the held set and the free set agree
            if nw == 0:
                _fixed(at_lo, at_hi, g, fixed)
                lam[0] = 0.0
                break
            bad = _segment_prices(g, fixed, inv, wins, nw, lam)
            if bad >= 0:  # no free duration since the last held window: implied, drop it
                nw = _pop(wins, nw, bad)
                continue
            drop = -1
            for k in range(nw):  # a held window whose multiplier has the wrong sign
                j = wins[k]
                if not (upl[j] and downl[j]):
                    eta = lam[k] - lam[k + 1]
                    if (upl[j] and eta < 0) or (downl[j] and eta > 0):
                        drop = k
                        break
            if drop >= 0:
                nw = _pop(wins, nw, drop)
                continue
            _priced(g, lam, wins, nw, eff)
            for i in range(n):  # a price that cancels the gradient: zero, not its rounding
                if abs(eff[i]) <= 1e-12 * abs(g[i]):
                    eff[i] = 0.0
            if not _fixed(at_lo, at_hi, eff, fixed):
                break
    if nw > 0:
        _priced(g, lam, wins, nw, eff)
    else:
        for i in range(n):
            eff[i] = g[i]
    for i in range(n):
        d[i] = 0.0 if fixed[i] else -eff[i] * inv[i]
    return nw


@njit(**_JIT)
def _max_step(x, d, lo, hi, arr_lo, arr_hi, box):
    """Largest α ≤ 1 keeping x + α·d in the polytope (`planner.face_fw._max_step`)."""
    alpha = 1.0
    noise = 0.0
    for i in range(x.shape[0]):
        noise += abs(d[i])
    noise *= 1e-9  # a component this small is the rounding of a held equality
    for i in range(x.shape[0]):
        di = d[i]
        if di > noise:
            r = (hi[i] - x[i]) / di
        elif di < -noise:
            r = (lo[i] - x[i]) / di
        else:
            continue
        if r < alpha:
            alpha = r
    if not box:
        s = 0.0
        ds = 0.0
        for i in range(x.shape[0]):
            s += x[i]
            ds += d[i]
            if abs(ds) <= noise:  # a held window, up to rounding
                continue
            r = ((arr_hi[i] if ds > 0.0 else arr_lo[i]) - s) / ds
            if r < alpha:
                alpha = r
    return max(alpha, 0.0)


@njit(**_JIT)
def _dot(a, b):
    """Σ a·b in loop order."""
    t = 0.0
    for i in range(a.shape[0]):
        t += a[i] * b[i]
    return t


@njit(**_JIT)
def _step_to(x, d, step, lo, hi, out):
    """out = x + step·d clipped to the box."""
    for i in range(x.shape[0]):
        out[i] = min(max(x[i] + step * d[i], lo[i]), hi[i])


@njit(**_JIT)
def solve(legs, scal, knots, kp, derivs, pol, box, start, has_start, mu, gap_rel_tol,
          max_iter):
    """`planner.face_fw.face_frank_wolfe` on the packed problem (module docstring): minimise
    g + μ·fuel over the chain polytope from a feasible point near `start` (when `has_start`,
    else the separable start), until the Frank-Wolfe gap is ≤ gap_rel_tol·max(1, |f|).
    Returns (durations s, value, fuel kg, gap, iterations, Hessian diagonal, evaluations)."""
    n = legs.shape[1]
    pre, calm, danger, const = _prepare(legs, scal, knots, kp, derivs)
    lo, hi, arr_lo, arr_hi = pol[0], pol[1], pol[2], pol[3]
    lo_t, hi_t, width2 = np.empty(n), np.empty(n), np.empty(n)
    arr_lo_t, arr_hi_t = np.empty(n), np.empty(n)
    tol_s = 0.0
    for i in range(n):  # the face tests' constants (planner.face_fw._Face)
        width = hi[i] - lo[i]
        tol = _ACTIVE_REL * (width + 1.0)
        lo_t[i], hi_t[i], width2[i] = lo[i] + tol, hi[i] - tol, width * width
        tol_s += tol
        arr_lo_t[i], arr_hi_t[i] = arr_lo[i] + tol_s, arr_hi[i] - tol_s
    if not has_start:  # the separable problem's minimiser, its coupling at mid-band frozen
        price, mid = np.empty(n), np.empty(n)
        for i in range(n):
            mid[i] = 0.5 * (lo[i] + hi[i])
        _coupling(mid, pre, danger, scal, price)
        start = _separable_start(lo, hi, price, mu, pre, calm, scal, knots, kp, derivs)
    if box:
        x = np.empty(n)
        for i in range(n):
            x[i] = min(max(start[i], lo[i]), hi[i])
    else:
        x = _feasible_near(lo, hi, arr_lo, arr_hi, box, start, 1e-3)
    g, h, tmp = np.empty(n), np.empty(n), np.empty((3, n))
    xn, gn, hn = np.empty(n), np.empty(n), np.empty(n)
    d, s = np.empty(n), np.empty(n)
    inv, eff, lam = np.empty(n), np.empty(n), np.empty(n + 1)
    at_lo, at_hi, fixed = np.empty(n, np.bool_), np.empty(n, np.bool_), np.empty(n, np.bool_)
    upl, downl, wins = np.empty(n, np.bool_), np.empty(n, np.bool_), np.empty(n, np.int64)
    lens, base = np.empty(n + 2), np.empty(n + 2)
    f, fuel = _evaluate(x, mu, True, pre, calm, danger, const, scal, knots, kp, derivs, g, h,
                        tmp)
    evals = 1
    gap = np.inf
    it = 0
    for k in range(1, max_iter + 1):
        it = k
        tol_f = gap_rel_tol * max(1.0, abs(f))
        _face_direction(x, g, h, lo_t, hi_t, arr_lo_t, arr_hi_t, box, d, inv, eff, lam, at_lo,
                        at_hi, fixed, upl, downl, wins)
        slope = _dot(g, d)
        have_s = False
        newton = slope < 0.0
        # In the right face, gap ≤ √(Newton decrement · Σ h·width²) (Cauchy-Schwarz): the LMO
        # is called when that bound no longer says the gap is above the tolerance.
        if -slope * _dot(h, width2) <= tol_f * tol_f:
            _lmo(g, lo, hi, arr_lo, arr_hi, box, s, lens, base)
            have_s = True
            gap = 0.0
            curv = 0.0
            for i in range(n):
                gap += g[i] * (x[i] - s[i])
            if gap <= tol_f:
                break
            for i in range(n):
                curv += h[i] * ((s[i] - x[i]) * (s[i] - x[i]))
            pred_fw = gap * gap / (2.0 * curv) if curv > gap else gap - 0.5 * curv
            newton = newton and -0.5 * slope >= pred_fw
        accepted = False
        fn = fueln = 0.0
        if newton:
            alpha = _max_step(x, d, lo, hi, arr_lo, arr_hi, box)
            for _ in range(_BACKTRACKS):
                if alpha <= 0.0:
                    break
                _step_to(x, d, alpha, lo, hi, xn)
                fn, fueln = _evaluate(xn, mu, True, pre, calm, danger, const, scal, knots, kp,
                                      derivs, gn, hn, tmp)
                evals += 1
                if fn <= f + _ARMIJO * alpha * slope:
                    accepted = True
                    break
                alpha *= 0.5
        if not accepted:  # the Frank-Wolfe step towards s, step from the curvature model
            if not have_s:
                _lmo(g, lo, hi, arr_lo, arr_hi, box, s, lens, base)
                gap = 0.0
                for i in range(n):
                    gap += g[i] * (x[i] - s[i])
            if gap <= tol_f:  # the Newton step stalled at a point the gap certifies
                break
            curv = 0.0
            for i in range(n):
                d[i] = s[i] - x[i]
                curv += h[i] * (d[i] * d[i])
            slope = -gap
            gamma = min(1.0, gap / curv) if curv > 0 else 1.0
            for _ in range(30):
                _step_to(x, d, gamma, lo, hi, xn)
                fn, fueln = _evaluate(xn, mu, True, pre, calm, danger, const, scal, knots, kp,
                                      derivs, gn, hn, tmp)
                evals += 1
                if fn <= f + _ARMIJO * gamma * slope:
                    accepted = True
                    break
                gamma *= 0.5
            if not accepted:
                break  # no decrease along the FW direction at machine precision: stalled
        x, xn = xn, x
        g, gn = gn, g
        h, hn = hn, h
        f, fuel = fn, fueln
        gap = np.inf
    if not np.isfinite(gap):  # out of iterations after a step: the gap of the last iterate
        _lmo(g, lo, hi, arr_lo, arr_hi, box, s, lens, base)
        gap = 0.0
        for i in range(n):
            gap += g[i] * (x[i] - s[i])
    return x, f, fuel, max(gap, 0.0), it, h, evals


@njit(**_JIT)
def fuel_slope(legs, scal, knots, kp, derivs, pol, box, x, h, mu):
    """d fuel/d μ (kg per money/kg) of the in-face optimum at x (`planner.face_fw.fuel_slope`):
    dfuel · (−P·dfuel/h), P the face that x's gradient at μ holds, h the solve's curvature."""
    n = legs.shape[1]
    pre, calm, danger, const = _prepare(legs, scal, knots, kp, derivs)
    lo, hi, arr_lo, arr_hi = pol[0], pol[1], pol[2], pol[3]
    lo_t, hi_t = np.empty(n), np.empty(n)
    arr_lo_t, arr_hi_t = np.empty(n), np.empty(n)
    tol_s = 0.0
    for i in range(n):
        tol = _ACTIVE_REL * (hi[i] - lo[i] + 1.0)
        lo_t[i], hi_t[i] = lo[i] + tol, hi[i] - tol
        tol_s += tol
        arr_lo_t[i], arr_hi_t[i] = arr_lo[i] + tol_s, arr_hi[i] - tol_s
    g, tmp = np.empty(n), np.empty((3, n))
    _evaluate(x, mu, False, pre, calm, danger, const, scal, knots, kp, derivs, g, g, tmp)
    v = tmp[0].copy()  # d fuel/d T per leg (kg/s)
    d, inv, eff, lam = np.empty(n), np.empty(n), np.empty(n), np.empty(n + 1)
    at_lo, at_hi, fixed = np.empty(n, np.bool_), np.empty(n, np.bool_), np.empty(n, np.bool_)
    upl, downl, wins = np.empty(n, np.bool_), np.empty(n, np.bool_), np.empty(n, np.int64)
    nw = _face_direction(x, g, h, lo_t, hi_t, arr_lo_t, arr_hi_t, box, d, inv, eff, lam,
                         at_lo, at_hi, fixed, upl, downl, wins)
    if nw > 0:
        if _segment_prices(v, fixed, inv, wins, nw, lam) >= 0:
            for k in range(nw + 1):
                lam[k] = 0.0
        _priced(v, lam, wins, nw, eff)
    else:
        for i in range(n):
            eff[i] = v[i]
    slope = 0.0
    for i in range(n):
        if not fixed[i]:
            slope += v[i] * (-eff[i] * inv[i])
    return slope


@njit(**_JIT)
def leg_fuel(legs, scal, knots, kp, derivs, x):
    """Fuel per leg (kg) at durations x (s) (`FrozenObjective.leg_fuel_kg`)."""
    n = legs.shape[1]
    pre, calm, _, _ = _prepare(legs, scal, knots, kp, derivs)
    out = np.empty(n)
    for i in range(n):
        out[i] = _leg(i, x[i], False, pre, calm, knots, kp, derivs)[0]
    return out
