"""Thirty minutes of autopilot cruise at 3,000 m: held within 15 m and 1 kt, and the fuel
burned matches the performance table's prediction within 2 %."""

import numpy as np
import pytest

from aircraft.flight import start_trimmed
from aircraft.units import MPS_PER_KT


@pytest.mark.slow  # 30 simulated minutes
def test_thirty_minute_cruise_holds_and_burns_what_the_table_says(ac, table):
    start_trimmed(ac, lat_rad=0.75, lon_rad=0.05, alt_m=3000.0, tas_mps=42.0, heading_rad=2.0,
                  fuel_kg=300.0, payload_kg=204.0)
    fuel0 = ac.fuel_kg
    predicted_kg = 0.0
    alt_err, tas_err = [], []
    for _ in range(1800):
        mass = ac.mass_kg
        predicted_kg += float(table.fuel_flow_kg_s(42.0, 3000.0, mass))  # 1 s at this mass
        ac.step(120)
        s = ac.state()
        alt_err.append(s.alt_m - 3000.0)
        tas_err.append((s.tas_mps - 42.0) / MPS_PER_KT)
    burned = fuel0 - ac.fuel_kg
    assert np.max(np.abs(alt_err)) < 15.0, f"altitude error {np.max(np.abs(alt_err)):.2f} m"
    assert np.max(np.abs(tas_err)) < 1.0, f"airspeed error {np.max(np.abs(tas_err)):.3f} kt"
    assert abs(burned - predicted_kg) / predicted_kg < 0.02, (
        f"burned {burned:.3f} kg, table predicts {predicted_kg:.3f} kg")
