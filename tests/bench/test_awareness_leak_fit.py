"""The leak's size at its alarm: the change-point fit recovers a known step leak from gauge
data with correlated slosh, within its stated sigma, where the slow filter lags."""

import math

import numpy as np
import pytest

from bench.onboard.awareness.fuel_filter import gauge_variance_kg2
from bench.onboard.awareness.leak_fit import fit_leak
from bench.onboard.awareness.settings import SensorSpecs


def _residual(rng, *, n_s, onset_s, leak_kg_s, specs):
    t = np.arange(n_s, dtype=float)
    rho = math.exp(-1.0 / specs.gauge_slosh_tau_s)
    slosh = np.zeros(n_s)
    for k in range(1, n_s):  # first-order Gauss-Markov, stationary sigma
        slosh[k] = rho * slosh[k - 1] + specs.gauge_slosh_sigma_kg * math.sqrt(1 - rho ** 2) \
            * rng.standard_normal()
    white = specs.gauge_white_sigma_kg * rng.standard_normal(n_s)
    return t, 100.0 - leak_kg_s * np.maximum(0.0, t - onset_s) + slosh + white


@pytest.mark.parametrize("leak_kg_h", [10.0, 40.0, 100.0])
def test_a_step_leak_is_sized_within_its_sigma(leak_kg_h):
    specs = SensorSpecs()
    rng = np.random.default_rng(int(leak_kg_h))
    z = []
    for _ in range(20):
        t, r = _residual(rng, n_s=1800, onset_s=1200.0, leak_kg_s=leak_kg_h / 3600, specs=specs)
        fit = fit_leak(t, r, noise_var_kg2=gauge_variance_kg2(specs))
        if leak_kg_h >= 40.0:  # a small leak's onset is not sharp after 10 minutes
            assert abs(fit.onset_s - 1200.0) < 200.0
        z.append((fit.leak_kg_s - leak_kg_h / 3600) / fit.leak_std_kg_s)
    assert np.sqrt(np.mean(np.square(z))) < 1.3  # the sigma is honest (not over-confident)
    assert abs(np.mean(z)) < 1.0


def test_no_leak_fits_a_rate_near_zero():
    specs = SensorSpecs()
    t, r = _residual(np.random.default_rng(7), n_s=1800, onset_s=0.0, leak_kg_s=0.0, specs=specs)
    fit = fit_leak(t, r, noise_var_kg2=gauge_variance_kg2(specs))
    assert abs(fit.leak_kg_s) < 3 * fit.leak_std_kg_s + 1e-4


def test_too_little_data_gives_no_fit():
    assert fit_leak(np.arange(50.0), np.zeros(50), noise_var_kg2=1.0) is None
