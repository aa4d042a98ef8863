"""Least squares of the gauge residual from running sums: the normal equations built from prefix
sums give the coefficients and (XᵀX)⁻¹ of an ordinary least-squares solve on the explicit design
matrix, for any mix of level, hinge and step columns, far beyond the first storage block."""

import numpy as np
import pytest

from bench.onboard.awareness.hinge import HINGE, LEVEL, STEP, Columns, ResidualSums, fit


def _design(t, kinds, taus):
    cols = []
    for kind, tau in zip(kinds, taus, strict=True):
        if kind == LEVEL:
            cols.append(np.ones_like(t))
        elif kind == HINGE:
            cols.append(np.maximum(0.0, t - tau))
        else:
            cols.append((t > tau).astype(float))
    return np.column_stack(cols)


@pytest.mark.parametrize("seed", range(5))
def test_fits_from_prefix_sums_match_lstsq_on_the_design_matrix(seed):
    rng = np.random.default_rng(seed)
    n = 9000  # beyond the first storage block (4096 samples)
    t = 1000.0 + np.arange(n) + rng.uniform(-0.2, 0.2, n)  # not starting at 0, uneven steps
    r = 250.0 + rng.normal(0.0, 1.0, n) - 0.01 * np.maximum(0.0, t - 5000.0)
    sums = ResidualSums()
    for ti, ri in zip(t, r, strict=True):
        sums.append(ti, ri, 0.0)
    first = int(rng.integers(0, 2000))
    m = 4
    knots = np.sort(rng.uniform(t[first] + 100.0, t[-1] - 100.0, (m, 3)), axis=1)
    kinds = [LEVEL, HINGE, HINGE, STEP, STEP]
    taus = np.column_stack([np.zeros(m), knots[:, :2], knots[:, 1:]])
    f = fit(sums, first, Columns.of(kinds, taus), noise_var_kg2=2.0)
    rr = r[first:] - sums.r0_kg  # the fits are of the residual from the first sample's
    for j in range(m):
        x = _design(t[first:], kinds, taus[j])
        coef, *_ = np.linalg.lstsq(x, rr, rcond=None)
        np.testing.assert_allclose(f.coef[j], coef, rtol=1e-6, atol=1e-9)
        cov = 2.0 * np.linalg.inv(x.T @ x)
        np.testing.assert_allclose(f.cov[j], cov, rtol=1e-6, atol=1e-9 * np.abs(cov).max())
        sse = float(np.sum((rr - x @ coef) ** 2))  # explained = |r|² - SSE
        # normal equations square the condition number: ~1e-8 relative, here 0.1 kg² of
        # 4e6, against the 2σ² = 80 kg² that the onset's weights are measured in
        assert f.explained[j] == pytest.approx(rr @ rr - sse, rel=1e-7)


def test_burnt_and_index_lookups():
    sums = ResidualSums()
    for k in range(10):
        sums.append(100.0 + k, 5.0, 0.5 * k)
    assert sums.last_time_s == 109.0 and sums.time_s(0) == 100.0
    assert int(sums.index_after(104.0)) == 5  # first sample later than 104 s
    assert sums.burnt_at(104.5) == 2.0  # the last sample not later than 104.5 s (104 s)
