"""The leak after its alarm, on synthetic gauge residuals drawn from the sensors' own noise model
(correlated slosh, white read-out, per-flight gauge and flowmeter scale errors): the 2-sigma
interval holds the true leak in at least 85 % of draws at the alarm and an hour later (the
Monte Carlo's criterion is 90 % over JSBSim flights, README), a constant leak grows no new knot,
and a leak that stops (its tank runs dry) is seen as a new knot and estimated near zero."""

import math

import numpy as np
import pytest

from bench.onboard.awareness.fuel_filter import gauge_variance_kg2
from bench.onboard.awareness.hinge import ResidualSums
from bench.onboard.awareness.leak_tracker import LeakTracker
from bench.onboard.awareness.settings import LeakFitSettings, SensorSpecs

SPECS = SensorSpecs()
FLOW_KG_S = 15.0 / 3600.0


def residual_samples(rng, *, n_s: int, leaks: list[tuple[float, float]]):
    """1 Hz (t, gauge + ∫ flowmeter, ∫ flowmeter) of a flight burning FLOW_KG_S, with
    `leaks` = [(from_s, kg/s), ...] (each holds until the next), from the sensors' model."""
    t = np.arange(n_s, dtype=float)
    leak = np.zeros(n_s)
    for start_s, rate in leaks:
        leak[t >= start_s] = rate
    fuel = 250.0 - np.cumsum(FLOW_KG_S + leak) + FLOW_KG_S + leak[0]
    s_g = rng.normal(0.0, SPECS.gauge_scale_sigma)
    s_f = rng.normal(0.0, SPECS.flow_scale_sigma)
    rho = math.exp(-1.0 / SPECS.gauge_slosh_tau_s)
    slosh = np.zeros(n_s)
    for k in range(1, n_s):  # first-order Gauss-Markov, stationary sigma
        slosh[k] = rho * slosh[k - 1] + SPECS.gauge_slosh_sigma_kg * math.sqrt(1 - rho ** 2) \
            * rng.standard_normal()
    gauge = (fuel * (1 + s_g) + rng.normal(0.0, SPECS.gauge_offset_sigma_kg) + slosh
             + SPECS.gauge_white_sigma_kg * rng.standard_normal(n_s))
    flow = FLOW_KG_S * (1 + s_f + SPECS.flow_white_frac * rng.standard_normal(n_s))
    burnt = np.concatenate([[0.0], np.cumsum(flow[1:])])
    return t, gauge + burnt, burnt


def tracker():
    sums = ResidualSums()
    return sums, LeakTracker(sums, noise_var_kg2=gauge_variance_kg2(SPECS),
                             settings=LeakFitSettings(), specs=SPECS)


def feed(sums, samples, upto_s, done=0):
    t, r, b = samples
    k = done
    while k < t.size and t[k] <= upto_s:
        sums.append(t[k], r[k], b[k])
        k += 1
    return k


@pytest.mark.parametrize(("leak_kg_h", "alarm_after_s"), [(4.0, 1300.0), (40.0, 420.0)])
def test_the_two_sigma_interval_holds_the_leak_at_the_alarm_and_an_hour_later(
        leak_kg_h, alarm_after_s):
    onset, leak = 1800.0, leak_kg_h / 3600.0
    rng = np.random.default_rng(int(leak_kg_h))
    z_alarm, z_end = [], []
    for _ in range(30):
        samples = residual_samples(rng, n_s=int(onset + 3600), leaks=[(onset, leak)])
        sums, tr = tracker()
        done = feed(sums, samples, onset + alarm_after_s)
        track = tr.start()
        z_alarm.append((track.leak_kg_s - leak) / track.leak_std_kg_s)
        for t_s in np.arange(onset + alarm_after_s + 60.0, onset + 3600.0, 60.0):
            done = feed(sums, samples, t_s, done)
            track = tr.refresh()
        z_end.append((track.leak_kg_s - leak) / track.leak_std_kg_s)
        assert len(track.knots_s) == 1, track.knots_s  # a constant leak: no new knot
    for z in (np.array(z_alarm), np.array(z_end)):
        assert np.mean(np.abs(z) < 2.0) >= 0.85, z
        assert 0.5 < math.sqrt(np.mean(z ** 2)) < 1.3, z  # neither over- nor under-confident


def test_a_leak_that_stops_is_a_new_knot_and_reads_near_zero():
    onset, stop = 1800.0, 4000.0
    rng = np.random.default_rng(5)
    for _ in range(5):
        samples = residual_samples(rng, n_s=6600, leaks=[(onset, 40.0 / 3600), (stop, 0.0)])
        sums, tr = tracker()
        done = feed(sums, samples, onset + 420.0)
        tr.start()
        seen_s = None
        for t_s in np.arange(onset + 430.0, 6600.0, 10.0):
            done = feed(sums, samples, t_s, done)
            track = tr.refresh()
            if seen_s is None and len(track.knots_s) == 2:
                seen_s = t_s
        assert len(track.knots_s) == 2, track.knots_s
        assert abs(track.knots_s[1] - stop) < 200.0
        assert seen_s - stop < 600.0  # seen in 240-500 s (10 draws): 4.5 sigma, 3 refreshes
        assert abs(track.leak_kg_s) < 2.0 * track.leak_std_kg_s
        assert track.leak_std_kg_s * 3600 < 5.0  # 2,600 s of the dry tank: a few kg/h


def test_no_leak_fits_a_rate_near_zero_and_too_little_data_gives_nothing():
    samples = residual_samples(np.random.default_rng(7), n_s=1800, leaks=[])
    sums, tr = tracker()
    feed(sums, samples, 1800.0)
    track = tr.start()
    assert abs(track.leak_kg_s) < 3 * track.leak_std_kg_s
    sums, tr = tracker()
    feed(sums, samples, 100.0)  # fewer than min_after_s on both sides of any onset
    assert tr.start() is None
