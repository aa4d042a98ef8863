"""Per-tank probes, the leaking tank's prediction, the bounded leak given to the planner and the
band that judges it, against closed forms (README "The leaking tank")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bench.onboard.awareness.estimate_band import EstimateBand, Figures
from bench.onboard.awareness.sensors import Sensors
from bench.onboard.awareness.settings import (
    EstimateBandSettings,
    FuelFilterSettings,
    SensorSpecs,
    TankSettings,
)
from bench.onboard.awareness.tanks import TankWatch
from bench.onboard.awareness.types import Truth
from planner.changes import DegradedPerformance

SPECS = SensorSpecs()


def _truth(t: float, tanks: tuple[float, ...], flow: float) -> Truth:
    return Truth(time_s=t, fuel_kg=sum(tanks), fuel_flow_kg_s=flow, tas_mps=45.0, gs_mps=45.0,
                 vs_mps=0.0, alt_m=3000.0, mass_kg=800.0, throttle=0.7, rpm=5000.0,
                 tank_fuel_kg=tanks)


def test_sum_of_probes_has_the_single_gauge_statistics():
    """The total (sum of two probes) at fixed contents: its spread over flights is the closed
    form of the per-probe figures, and that is the single gauge's within 5 %."""
    c = (75.0, 75.0)
    readings = np.array([Sensors(SPECS, np.random.default_rng(k)).measure(
        _truth(0.0, c, 0.004)).gauge_kg for k in range(4000)])
    s = SPECS
    var_probe = (s.tank_gauge_offset_sigma_kg ** 2 + (s.tank_gauge_scale_sigma * c[0]) ** 2
                 + s.tank_gauge_slosh_sigma_kg ** 2 + s.tank_gauge_white_sigma_kg ** 2)
    assert np.var(readings) == pytest.approx(2 * var_probe, rel=0.1)
    assert abs(np.mean(readings) - sum(c)) < 4 * math.sqrt(2 * var_probe / readings.size)
    single_no_scale = (s.gauge_offset_sigma_kg ** 2 + s.gauge_slosh_sigma_kg ** 2
                       + s.gauge_white_sigma_kg ** 2)
    probes_no_scale = 2 * (s.tank_gauge_offset_sigma_kg ** 2 + s.tank_gauge_slosh_sigma_kg ** 2
                           + s.tank_gauge_white_sigma_kg ** 2)
    assert probes_no_scale == pytest.approx(single_no_scale, rel=0.05)


def _drain(seed: int, *, leak_tank: int, leak_kg_s: float, flow_kg_s: float,
           fuel0_kg: float, onset_s: float, until_s: float):
    """Two tanks fed equally, a leak from one from `onset_s`: the watch fed with the probes,
    and the true contents at the end (closed form)."""
    sensors = Sensors(SPECS, np.random.default_rng(seed))
    watch = TankWatch(2, fuel0_kg, specs=SPECS, settings=TankSettings(),
                      tare_s=FuelFilterSettings().tare_s)
    c = [fuel0_kg / 2, fuel0_kg / 2]
    for k in range(int(until_s) + 1):
        t = float(k)
        if k:
            c = [x - flow_kg_s / 2 for x in c]
            if t > onset_s:
                c[leak_tank] -= leak_kg_s
        m = sensors.measure(_truth(t, tuple(c), flow_kg_s))
        watch.append(t, m.tank_gauge_kg, m.fuel_flow_kg_s, 1.0)
    return watch, c


@pytest.mark.parametrize("leak_tank", [0, 1])
def test_leaking_tank_located_and_its_dry_point_predicted(leak_tank):
    """40 kg/h from one tank, 14 kg/h burnt, 30 min after the onset: the tank is the right one
    in every flight, and the fuel at which it empties (closed form: the other tank's contents
    then, c_other − (f/2) · c_leak / (L + f/2)) is within 3 sigma; 2-sigma coverage >= 0.8."""
    leak, flow = 40.0 / 3600, 14.0 / 3600
    hits, n = 0, 24
    for seed in range(n):
        watch, c = _drain(seed, leak_tank=leak_tank, leak_kg_s=leak, flow_kg_s=flow,
                          fuel0_kg=120.0, onset_s=600.0, until_s=2400.0)
        fuel_now = sum(c)
        pred = watch.predict(onset_s=600.0, leak_kg_s=leak, fuel_now_kg=fuel_now,
                             flow_kg_s=flow)
        assert pred is not None and pred.tank == leak_tank
        other = c[1 - leak_tank]
        true_stop = other - (flow / 2) * c[leak_tank] / (leak + flow / 2)
        err = pred.stop_fuel_kg - true_stop
        assert abs(err) < 3 * pred.stop_fuel_std_kg, (seed, err, pred)
        hits += abs(err) < 2 * pred.stop_fuel_std_kg
    assert hits / n >= 0.8


def test_no_leak_no_tank_located():
    """With no leak no tank falls faster than the other beyond 3 sigma (24 flights)."""
    located = 0
    for seed in range(24):
        watch, c = _drain(seed, leak_tank=0, leak_kg_s=0.0, flow_kg_s=14.0 / 3600,
                          fuel0_kg=120.0, onset_s=600.0, until_s=2400.0)
        located += watch.predict(onset_s=600.0, leak_kg_s=0.0, fuel_now_kg=sum(c),
                                 flow_kg_s=14.0 / 3600) is not None
    assert located <= 1


class _Flat:
    """A performance model of constant flow, for the bounded leak."""

    broadcasts_arguments = True

    def fuel_flow_kg_s(self, tas_mps, alt_m, mass_kg, vs_mps=0.0):
        return np.full(np.shape(tas_mps), 0.004)


def test_bounded_leak_stops_at_its_mass_and_integrates_to_the_closed_form():
    """Leak only above the stop mass; integrated with mass decreasing (as the evaluator does)
    the fuel lost to it is (m0 − m_stop) · L / (L + f)."""
    perf = DegradedPerformance(_Flat(), extra_flow_kg_s=0.01, extra_flow_min_mass_kg=780.0)
    assert float(perf.fuel_flow_kg_s(np.array([40.0]), 3000.0, 781.0)[0]) == pytest.approx(0.014)
    assert float(perf.fuel_flow_kg_s(np.array([40.0]), 3000.0, 779.0)[0]) == pytest.approx(0.004)
    m, leaked, h = 800.0, 0.0, 0.5
    for _ in range(20000):
        f = float(perf.fuel_flow_kg_s(np.array([40.0]), 3000.0, m)[0])
        leaked += h * (f - 0.004)
        m -= h * f
    assert leaked == pytest.approx(20.0 * 0.01 / 0.014, abs=0.01)
    fig = Figures.of(perf)
    assert fig.leak_fuel_kg(mass_kg=800.0, engine_flow_kg_s=0.004, within_s=1e6) == (
        pytest.approx(20.0 * 0.01 / 0.014))
    unbounded = DegradedPerformance(_Flat(), extra_flow_kg_s=0.01)
    assert float(unbounded.fuel_flow_kg_s(np.array([40.0]), 3000.0, 1.0)[0]) == (
        pytest.approx(0.014))


def _fires(assumed: Figures, current: Figures, **kw) -> bool:
    b = EstimateBand(EstimateBandSettings())
    b.restart(-1e9)
    return any(b.check(float(t), assumed=assumed, current=current, **kw) is not None
               for t in range(61))


def test_band_without_stops_is_the_rate_band():
    """No stop on either side: it fires exactly when |dL| > 2 sigma, > 5 % and |dL| · T > 0.5
    kg (the rule it generalises)."""
    for d_kgh, sig_kgh, rem_s in [(2.5, 0.5, 3600.0), (2.5, 1.5, 3600.0), (1.0, 0.1, 1000.0),
                                  (1.0, 0.1, 2000.0), (1.5, 0.2, 3600.0)]:
        a, c = Figures(extra_flow_kg_s=40 / 3600), Figures(extra_flow_kg_s=(40 + d_kgh) / 3600)
        expect = (d_kgh > 2 * sig_kgh and d_kgh > 0.05 * 40
                  and d_kgh / 3600 * rem_s > 0.5)
        assert _fires(a, c, leak_std_kg_s=sig_kgh / 3600, remaining_s=rem_s) == expect


def test_band_and_a_stop():
    """A plan that knows the stop is not replanned once the leak has stopped; one that does not
    know it is; a plan with the right stop and a wrong rate is."""
    kw = {"leak_std_kg_s": 1.0 / 3600, "remaining_s": 3600.0, "mass_kg": 770.0,
          "engine_flow_kg_s": 0.004, "stop_std_kg": 0.5}
    planned = Figures(extra_flow_kg_s=0.011, extra_flow_min_mass_kg=772.0)
    stopped = Figures(extra_flow_kg_s=0.0)
    assert not _fires(planned, stopped, **kw)
    assert _fires(Figures(extra_flow_kg_s=0.011), stopped, **kw)
    flowing = {**kw, "mass_kg": 800.0}
    assert not _fires(planned, Figures(extra_flow_kg_s=0.0111, extra_flow_min_mass_kg=772.0),
                      **flowing)
    assert _fires(planned, Figures(extra_flow_kg_s=0.0135, extra_flow_min_mass_kg=772.0),
                  **flowing)
