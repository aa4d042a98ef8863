"""The thrust-deficit estimate prices the climb through the air mass, not over the ground: in a
downdraft the altitude hold climbs out of it, and a healthy engine's power spent there is not
a deficit (a false power-loss alarm in moderate turbulence, before: turbulence.toml seed 3)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aircraft.flight import start_trimmed
from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft
from bench.onboard.awareness.power import power_sample
from bench.onboard.awareness.types import Truth


def test_the_air_climb_is_the_ground_climb_in_a_horizontal_wind():
    """Closed form: with no vertical wind TAS x sin(air-path angle) is the inertial climb,
    banked, climbing and with a crosswind."""
    ac = Aircraft()
    start_trimmed(ac, lat_rad=math.radians(45.0), lon_rad=0.0, alt_m=3000.0, tas_mps=50.0,
                  heading_rad=0.0, fuel_kg=200.0, payload_kg=204.0)
    ac.set_wind_ned(5.0, -10.0)
    ac.set("ap/altitude-setpoint-m", 3300.0)
    ac.set("ap/heading-hold", 0)
    ac.set("ap/roll-setpoint-rad", 0.3)
    worst = 0.0
    for k in range(300):
        ac.step(12)
        t = Truth.from_state(ac.state())
        if k > 20:
            worst = max(worst, abs(t.air_vs_mps - t.vs_mps))
    assert worst < 1e-9


@pytest.mark.parametrize("w_down_mps", [0.5, 1.0])
def test_a_healthy_engine_holding_altitude_in_a_downdraft_shows_no_deficit(w_down_mps):
    """Level over the ground in a downdraft of w: the engine gives the power of a climb at w
    through the air. Priced at the ground's climb (0) that reads as a deficit; at the air's
    (w) it reads none."""
    table = PerformanceTable()
    tas, alt, mass = 50.0, 3000.0, 950.0
    vs, thr, _, _ = table.climb_curves(tas, alt, mass)
    throttle = float(np.interp(w_down_mps, vs, thr))  # what the autopilot sets, healthy
    kw = {"tas_mps": tas, "alt_m": alt, "mass_kg": mass, "throttle": throttle,
          "min_power_w": 0.0}
    ground = power_sample(table, energy_rate_mps=0.0, **kw)
    air = power_sample(table, energy_rate_mps=w_down_mps, **kw)
    assert 1.0 - ground.power_fraction > 0.05 * w_down_mps  # the old reading: a "deficit"
    assert abs(1.0 - air.power_fraction) < 0.01
