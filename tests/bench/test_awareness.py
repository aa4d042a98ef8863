"""Situation awareness on synthetic flights with a known truth: the filter finds a known leak
within its sigma, nominal hours raise no alarm, faults raise theirs once, same seed gives the
same outputs, and the estimate is a valid /awareness message."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aircraft.performance import PerformanceTable
from bench.mcaplog import validate
from bench.onboard.awareness import ALARM_KINDS, Awareness, AwarenessSettings, Truth
from bench.onboard.awareness.fuel_filter import FuelFilter
from bench.onboard.awareness.monitor import first_persistent
from bench.onboard.awareness.power import MaxSpeed, power_sample
from bench.onboard.awareness.sensors import Sensors

FUEL0_KG, DRY_KG = 250.0, 716.0


@pytest.fixture(scope="module")
def table() -> PerformanceTable:
    return PerformanceTable()


def synthetic_flight(table, *, hours: float, tas_mps: float = 46.0, alt_m: float = 3000.0,
                     leak_kg_s: float = 0.0, power_fraction: float = 1.0,
                     stop_at_s: float | None = None, fault_at_s: float = 0.0):
    """Level flight that burns what the table says, with the throttle a healthy engine needs
    divided by `power_fraction` (read back from the table's power curve) after `fault_at_s`."""
    fuel, out = FUEL0_KG, []
    for k in range(int(hours * 3600)):
        t = float(k)
        mass = DRY_KG + fuel
        vs, thr, power, ff = table.climb_curves(tas_mps, alt_m, mass)
        flow = float(np.interp(0.0, vs, ff))
        needed = float(np.interp(0.0, vs, power))
        faulty = t >= fault_at_s
        frac = power_fraction if faulty else 1.0
        throttle = float(np.interp(needed / frac, power, thr))
        if stop_at_s is not None and t >= stop_at_s:
            flow = 0.0
        leak = leak_kg_s if faulty else 0.0
        out.append(Truth(time_s=t, fuel_kg=fuel, fuel_flow_kg_s=flow, tas_mps=tas_mps,
                         gs_mps=tas_mps, vs_mps=0.0, alt_m=alt_m, mass_kg=mass,
                         throttle=throttle, rpm=5000.0))
        fuel -= flow + leak
    return out


def run(table, truths, *, seed: int = 0, settings: AwarenessSettings | None = None):
    aw = Awareness(table, settings=settings or AwarenessSettings(), seed=seed,
                   fuel_kg0=FUEL0_KG)
    estimates, alarms = [], []
    for tr in truths:
        est, raised = aw.update(tr)
        estimates.append(est)
        alarms.extend(raised)
    return estimates, alarms


def test_filter_finds_a_known_leak_within_its_sigma():
    # 20 seeds, 2 h with a 6 kg/h leak from the start on a 14 kg/h burn, same noise model as
    # the filter assumes: the final error is within 2 sigma for most seeds, and the sigma is
    # neither much too small nor much too large (rms of error/sigma between 0.5 and 1.6)
    settings = AwarenessSettings()
    leak, flow, z = 6.0 / 3600, 14.0 / 3600, []
    for seed in range(20):
        sensors = Sensors(settings.sensors, np.random.default_rng(seed))
        kf = FuelFilter(FUEL0_KG, specs=settings.sensors, settings=settings.fuel_filter)
        fuel = FUEL0_KG
        for k in range(7200):
            m = sensors.measure(Truth(time_s=float(k), fuel_kg=fuel, fuel_flow_kg_s=flow,
                                      tas_mps=46.0, gs_mps=46.0, vs_mps=0.0, alt_m=3000.0,
                                      mass_kg=DRY_KG + fuel, throttle=0.75, rpm=5000.0))
            e = kf.step(m.time_s, m.fuel_flow_kg_s, m.gauge_kg)
            fuel -= flow + leak
        z.append((e.leak_kg_s - leak) / e.leak_std_kg_s)
        assert abs(e.fuel_kg - fuel) < 4 * e.fuel_std_kg
    z = np.array(z)
    assert np.mean(np.abs(z) < 2) >= 0.8, z
    assert 0.5 < math.sqrt(np.mean(z ** 2)) < 1.6, z


def test_no_alarm_over_hours_of_nominal_flight(table):
    for seed, tas in ((1, 44.0), (2, 52.0)):
        estimates, alarms = run(table, synthetic_flight(table, hours=3.0, tas_mps=tas),
                                seed=seed)
        assert alarms == [], [a.message for a in alarms]
        # sensor biases shift the deficit by a few per cent; it must sit well below the alarm
        deficit = np.mean([e.thrust_deficit_frac for e in estimates[60:]])
        assert abs(deficit) < AwarenessSettings().thresholds.deficit_frac / 2
        assert all(e.max_tas_factor == 1.0 for e in estimates)  # no alarm, no new limit


def test_a_leak_raises_one_latched_alarm_with_its_estimate(table):
    leak = 10.0 / 3600
    estimates, alarms = run(table, synthetic_flight(table, hours=1.5, leak_kg_s=leak,
                                                    fault_at_s=900.0), seed=3)
    assert [a.kind for a in alarms] == ["fuel_leak"]
    a = alarms[0]
    assert a.time_s > 900.0
    assert "kg/h" in a.message
    assert a.estimate.leak_est_kg_s > AwarenessSettings().thresholds.leak_floor_kg_s
    assert all("fuel_leak" in e.alarms for e in estimates if e.time_s >= a.time_s)


def test_a_power_loss_raises_power_loss_with_the_right_deficit(table):
    estimates, alarms = run(table, synthetic_flight(table, hours=0.5, power_fraction=0.7,
                                                    fault_at_s=600.0), seed=4)
    assert [a.kind for a in alarms] == ["power_loss"]
    assert alarms[0].time_s > 600.0
    assert estimates[-1].thrust_deficit_frac == pytest.approx(0.3, abs=0.05)
    assert estimates[-1].max_tas_factor < 1.0
    assert estimates[-1].fuel_flow_factor == pytest.approx(1.0, abs=0.05)


def test_engine_stop_is_raised_within_its_persistence(table):
    th = AwarenessSettings().thresholds
    _, alarms = run(table, synthetic_flight(table, hours=0.2, stop_at_s=400.0), seed=5)
    stop = [a for a in alarms if a.kind == "engine_stop"]
    assert len(stop) == 1
    assert 400.0 <= stop[0].time_s <= 400.0 + th.stop_steps


def test_same_seed_same_outputs_other_seed_other_noise(table):
    truths = synthetic_flight(table, hours=0.3, leak_kg_s=20.0 / 3600, fault_at_s=400.0)
    a, alarms_a = run(table, truths, seed=11)
    b, alarms_b = run(table, truths, seed=11)
    c, _ = run(table, truths, seed=12)
    assert a == b and alarms_a == alarms_b
    assert a != c


def test_estimate_is_a_valid_awareness_message(table):
    # an engine stop at 60 s: every message fits the schema and carries the estimate's own
    # values, and the alarms it lists are exactly the ones raised (latched) up to its time
    th = AwarenessSettings().thresholds
    estimates, alarms = run(table, synthetic_flight(table, hours=0.05, stop_at_s=60.0), seed=6)
    assert [a.kind for a in alarms] == ["engine_stop"]
    assert 60.0 <= alarms[0].time_s <= 60.0 + th.stop_steps
    for e in estimates:
        msg = e.as_log()
        validate("/awareness", "bench.Awareness", msg)
        assert (msg["time_s"], msg["fuel_est_kg"], msg["fuel_std_kg"], msg["leak_est_kg_s"]) == (
            e.time_s, e.fuel_est_kg, e.fuel_std_kg, e.leak_est_kg_s)
        raised = [a.kind for a in alarms if a.time_s <= e.time_s]
        assert msg["alarms"] == raised, (e.time_s, msg["alarms"], raised)
    assert set(ALARM_KINDS) >= {"engine_stop", "fuel_leak", "power_loss"}


def test_power_fraction_and_max_speed_against_the_table(table):
    tas, alt, mass = 45.0, 2500.0, 900.0
    # level flight at the throttle that would climb at 2 m/s: the fraction is their power ratio
    ps = power_sample(table, tas_mps=tas, alt_m=alt, mass_kg=mass, energy_rate_mps=0.0,
                      min_power_w=0.0,
                      throttle=float(table.throttle(tas, alt, mass, 2.0)))
    expected = float(table.shaft_power_w(tas, alt, mass, 0.0) / table.shaft_power_w(
        tas, alt, mass, 2.0))
    assert ps.power_fraction == pytest.approx(expected, rel=0.01)
    ms = MaxSpeed(table)
    v_max = table.tas_limits_mps(alt, mass)[1]
    assert ms.max_tas_mps(1.0, alt, mass) == pytest.approx(v_max, abs=0.3)
    p_max = float(table.shaft_power_w(v_max, alt, mass, 0.0))
    v = ms.max_tas_mps(0.6, alt, mass)
    assert float(table.shaft_power_w(v, alt, mass, 0.0)) <= 0.6 * p_max
    assert float(table.shaft_power_w(v + 0.3, alt, mass, 0.0)) > 0.6 * p_max


def test_first_persistent_against_brute_force():
    rng = np.random.default_rng(0)
    for _ in range(200):
        cond = rng.random(rng.integers(1, 40)) < 0.7
        n = int(rng.integers(1, 6))
        brute, run_len = None, 0
        for i, c in enumerate(cond):
            run_len = run_len + 1 if c else 0
            if run_len >= n:
                brute = i
                break
        assert first_persistent(cond, n) == brute


def test_bad_initial_fuel_is_refused(table):
    with pytest.raises(ValueError, match="fuel_kg0"):
        Awareness(table, fuel_kg0=-1.0)


def test_truth_from_state_reads_the_sensed_fields():
    from aircraft.sim import AircraftState

    st = AircraftState(time_s=12.0, lat_rad=0.7, lon_rad=0.1, alt_m=2500.0, tas_mps=45.0,
                       v_north_mps=30.0, v_east_mps=40.0, v_down_mps=-1.5, roll_rad=0.0,
                       pitch_rad=0.05, heading_rad=0.9, alpha_rad=0.05, beta_rad=0.0,
                       p_rad_s=0.0, q_rad_s=0.0, r_rad_s=0.0, fuel_kg=200.0, mass_kg=916.0,
                       fuel_flow_kg_s=0.004, throttle=0.75, engine_rpm=4900.0, thrust_n=650.0)
    tr = Truth.from_state(st)
    assert (tr.time_s, tr.fuel_kg, tr.fuel_flow_kg_s, tr.tas_mps) == (12.0, 200.0, 0.004, 45.0)
    assert tr.gs_mps == pytest.approx(50.0)  # hypot(30, 40)
    assert tr.vs_mps == pytest.approx(1.5)  # positive up
    assert (tr.alt_m, tr.mass_kg, tr.throttle, tr.rpm) == (2500.0, 916.0, 0.75, 4900.0)


def test_idle_and_descent_are_neither_a_stop_nor_a_power_loss(table):
    # JSBSim decelerating 56 -> 42 m/s idles at throttle 0.02 and 1.35 kg/h (measured); a
    # descent flies below the table's throttle range at this speed: no alarm from either
    from dataclasses import replace

    truths = synthetic_flight(table, hours=0.3)
    idle = [replace(tr, tas_mps=55.0, gs_mps=55.0, throttle=0.02, fuel_flow_kg_s=1.35 / 3600,
                    vs_mps=-2.0) if 400 <= tr.time_s < 700 else tr for tr in truths]
    _, alarms = run(table, idle, seed=8)
    assert alarms == [], [a.message for a in alarms]
