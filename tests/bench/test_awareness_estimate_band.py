"""What the planner is given after an alarm and when a refined estimate asks for a replan: each
figure moves only after its own alarm, the fuel-flow factor has a dead band, and the band's
hysteresis (significance, relative and fuel bands, confirmation, minimum interval) holds on
hand-made sequences and on the tracker's own estimates of a synthetic leak: no replan storm on
noise, one replan when the leak stops."""

import itertools
import math

import numpy as np
import pytest
from test_awareness_leak_tracker import feed, residual_samples, tracker

from bench.onboard.awareness import AlarmKind, Estimate, EstimateBandSettings
from bench.onboard.awareness.estimate_band import EstimateBand, Figures, figures_of

BAND = EstimateBandSettings()
KG_H = 1.0 / 3600.0


def _estimate(leak_kg_h=0.0, max_tas_factor=1.0, fuel_flow_factor=1.0):
    return Estimate(time_s=0.0, fuel_est_kg=100.0, fuel_std_kg=0.5,
                    leak_est_kg_s=leak_kg_h * KG_H, leak_std_kg_s=KG_H,
                    thrust_deficit_frac=0.0, max_tas_est_mps=50.0,
                    max_tas_factor=max_tas_factor, fuel_flow_factor=fuel_flow_factor, alarms=())


def test_each_figure_moves_only_after_its_own_alarm():
    est = _estimate(leak_kg_h=5.0, max_tas_factor=0.8, fuel_flow_factor=1.05)
    assert figures_of(est, set(), BAND) == Figures()
    assert figures_of(est, {AlarmKind.FUEL_LEAK}, BAND) == Figures(extra_flow_kg_s=5.0 * KG_H)
    assert figures_of(est, {AlarmKind.POWER_LOSS}, BAND) == Figures(
        max_tas_factor=0.8, fuel_flow_factor=1.05)
    # a negative leak estimate is no leak; a flow ratio inside the dead band is sensor bias
    assert figures_of(_estimate(leak_kg_h=-1.0), {AlarmKind.FUEL_LEAK}, BAND) == Figures()
    inside = 1.0 + 0.9 * BAND.flow_factor_dead_band
    assert figures_of(_estimate(fuel_flow_factor=inside), {AlarmKind.POWER_LOSS},
                      BAND).fuel_flow_factor == 1.0


def test_figures_of_a_performance_model():
    from aircraft.performance import PerformanceTable
    from planner.changes import DegradedPerformance

    table = PerformanceTable()
    assert Figures.of(table) == Figures()
    f = Figures(extra_flow_kg_s=0.01, max_tas_factor=0.9, fuel_flow_factor=1.1)
    assert Figures.of(DegradedPerformance(table, **f.as_dict())) == f


def _run(band, steps, assumed, current, sigma_kg_h=1.0, remaining_s=3600.0, t0=0.0):
    """Fire times (s) over `steps` 1 Hz checks with fixed figures."""
    return [t0 + k for k in range(steps)
            if band.check(t0 + k, assumed=assumed, current=current,
                          leak_std_kg_s=sigma_kg_h * KG_H, remaining_s=remaining_s)]


def test_a_leak_outside_the_band_fires_after_confirmation_and_not_again_within_the_interval():
    band = EstimateBand(BAND)
    band.restart(0.0)  # the alarm
    planned, now = Figures(extra_flow_kg_s=30 * KG_H), Figures(extra_flow_kg_s=40 * KG_H)
    fired = _run(band, 2000, planned, now, t0=1.0)
    # outside from the first step: confirmed after confirm_steps, but not before the interval
    first = max(BAND.confirm_steps, BAND.min_interval_s)
    assert fired[0] == pytest.approx(first)
    assert all(b - a >= BAND.min_interval_s for a, b in itertools.pairwise(fired))
    band.restart(0.0)
    assert _run(band, BAND.confirm_steps - 1, planned, now, t0=BAND.min_interval_s) == []


def test_the_three_leak_bands_each_hold_a_replan_back():
    planned = Figures(extra_flow_kg_s=40 * KG_H)
    cases = {  # (current leak kg/h, sigma kg/h, remaining s) -> fires
        (46.0, 1.0, 3600.0): True,
        (46.0, 4.0, 3600.0): False,  # inside the 2-sigma interval
        (41.5, 0.1, 3600.0): False,  # significant but within 5 % of the plan's figure
        (46.0, 1.0, 200.0): False,  # 6 kg/h for 200 s is 0.33 kg: not worth a replan
    }
    for (leak, sigma, remaining), fires in cases.items():
        band = EstimateBand(BAND)
        fired = _run(band, 700, planned, Figures(extra_flow_kg_s=leak * KG_H), sigma,
                     remaining)
        assert bool(fired) is fires, (leak, sigma, remaining)


def test_power_figures_fire_beyond_their_bands():
    planned = Figures(max_tas_factor=0.85)
    for factor, fires in ((0.85 + 1.2 * BAND.max_tas_abs, True),
                          (0.85 + 0.8 * BAND.max_tas_abs, False)):
        band = EstimateBand(BAND)
        fired = _run(band, 700, planned, Figures(max_tas_factor=factor))
        assert bool(fired) is fires
    band = EstimateBand(BAND)
    assert band.check(0.0, assumed=planned, current=planned, leak_std_kg_s=KG_H,
                      remaining_s=3600.0) is None
    kinds = {band.check(float(k), assumed=planned, current=Figures(
        max_tas_factor=0.85, fuel_flow_factor=1.0 + 1.5 * BAND.flow_factor_abs),
        leak_std_kg_s=KG_H, remaining_s=3600.0) for k in range(700)}
    assert kinds == {None, AlarmKind.POWER_LOSS}


def _track_and_band(samples, alarm_s, end_s):
    """The tracker from `alarm_s`, the band checked every second against the plan in force
    (replaced by the current figure at each fire): fire times and figures (kg/h)."""
    sums, tr = tracker()
    done = feed(sums, samples, alarm_s)
    track = tr.start()
    band = EstimateBand(BAND)
    band.restart(alarm_s)
    planned = Figures(extra_flow_kg_s=max(track.leak_kg_s, 0.0))
    fires = []
    for t_s in np.arange(alarm_s + 1.0, end_s):
        done = feed(sums, samples, t_s, done)
        if t_s % 10.0 == 0.0:
            track = tr.refresh()
        now = Figures(extra_flow_kg_s=max(track.leak_kg_s, 0.0))
        if band.check(t_s, assumed=planned, current=now, leak_std_kg_s=track.leak_std_kg_s,
                      remaining_s=end_s - t_s):
            fires.append((t_s, now.extra_flow_kg_s / KG_H))
            planned = now
    return fires, planned, track


def test_no_replan_storm_on_a_steady_leak_and_one_replan_when_it_stops():
    onset, stop, end = 1800.0, 7200.0, 9000.0
    rng = np.random.default_rng(11)
    for _ in range(3):
        steady = residual_samples(rng, n_s=int(stop), leaks=[(onset, 10.0 * KG_H)])
        fires, planned, track = _track_and_band(steady, onset + 800.0, stop)
        # 1.5 h of a steady leak: the alarm's rough figure is refined at most twice
        assert len(fires) <= 2, fires
        assert abs(planned.extra_flow_kg_s - 10.0 * KG_H) < max(
            2.5 * track.leak_std_kg_s, BAND.leak_rel * planned.extra_flow_kg_s), fires
        stops = residual_samples(rng, n_s=int(end),
                                 leaks=[(onset, 10.0 * KG_H), (stop, 0.0)])
        fires, planned, _ = _track_and_band(stops, onset + 800.0, end)
        late = [f for f in fires if f[0] > stop]
        assert len(late) == 1, fires  # the stop, once
        # seen 730-1,060 s after the stop (10 kg/h: ~700 s to 4.5 sigma, then confirmations)
        assert late[0][0] - stop < 1200.0 and late[0][1] < 3.0, late
        assert math.isclose(planned.extra_flow_kg_s, late[0][1] * KG_H)
