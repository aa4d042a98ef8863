"""The combinatorial linear-minimisation step against scipy's LP solver (HiGHS)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from planner.frank_wolfe import box_decomposition
from planner.lmo import chain_polytope, feasible_near, linear_minimiser


def random_chain(rng, n):
    lo = rng.uniform(10, 100, n)
    hi = lo + rng.uniform(0, 100, n)
    cl, ch = np.cumsum(lo), np.cumsum(hi)
    wl = np.where(rng.random(n) < 0.4, cl + rng.uniform(0, 1, n) * (ch - cl), -np.inf)
    wh = np.where(rng.random(n) < 0.4, cl + rng.uniform(0, 1, n) * (ch - cl)
                  + rng.uniform(0, 30, n), np.inf)
    return lo, hi, wl, wh


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 12))
def test_lmo_matches_linprog(seed, n):
    rng = np.random.default_rng(seed)
    lo, hi, wl, wh = random_chain(rng, n)
    c = rng.normal(size=n)
    tri = np.tril(np.ones((n, n)))
    rows, rhs = [], []
    for j in range(n):
        if np.isfinite(wh[j]):
            rows.append(tri[j])
            rhs.append(wh[j])
        if np.isfinite(wl[j]):
            rows.append(-tri[j])
            rhs.append(-wl[j])
    ref = linprog(c, A_ub=np.array(rows) if rows else None, b_ub=np.array(rhs) if rhs else None,
                  bounds=list(zip(lo, hi, strict=True)), method="highs")
    poly = chain_polytope(lo, hi, wl, wh)
    if poly is None:
        assert ref.status == 2  # infeasible for the LP too
        return
    assert ref.status == 0
    x = linear_minimiser(poly, c)
    cum = np.cumsum(x)
    assert np.all(x >= lo - 1e-7) and np.all(x <= hi + 1e-7)
    assert np.all(cum >= wl - 1e-6) and np.all(cum <= wh + 1e-6)
    assert c @ x <= ref.fun + 1e-7 * max(1.0, abs(ref.fun))
    y = feasible_near(poly, rng.uniform(0, 200, n))
    cy = np.cumsum(y)
    assert np.all(y >= lo - 1e-7) and np.all(y <= hi + 1e-7)
    assert np.all(cy >= wl - 1e-6) and np.all(cy <= wh + 1e-6)


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 12))
def test_staircase_decomposition_reproduces_the_point(seed, n):
    rng = np.random.default_rng(seed)
    lo = rng.uniform(10, 100, n)
    hi = lo + rng.uniform(0, 100, n)
    poly = chain_polytope(lo, hi, np.full(n, -np.inf), np.full(n, np.inf))
    x = rng.uniform(lo, hi)
    atoms = box_decomposition(poly, x)
    assert len(atoms) <= n + 1
    assert abs(sum(w for _, w in atoms) - 1.0) < 1e-12
    back = sum(w * linear_minimiser(poly, c) for c, w in atoms)
    assert np.allclose(back, x, rtol=1e-12, atol=1e-9)
