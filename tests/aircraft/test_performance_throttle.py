"""The table's throttle and shaft power: through the calibrated points, and consistent along
the climb-rate axis with the fuel flow."""

import csv

import numpy as np
import pytest

from aircraft.loading import loading_for_mass
from aircraft.performance import PerformanceTable
from aircraft.sim import PROJECT_ROOT


def _ok_rows(payload_kg=None):
    """Trimmed steady rows of the nominal loading (None) or of one calibrated payload."""
    path = PROJECT_ROOT / "aircraft" / "male" / "performance.csv"
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    rows = [r for r in csv.DictReader(lines) if r["kind"] == "steady" and r["status"] == "ok"]
    if payload_kg is None:
        return [r for r in rows
                if float(r["payload_kg"]) == loading_for_mass(float(r["mass_kg"]))[1]]
    return [r for r in rows if float(r["payload_kg"]) == payload_kg]


@pytest.mark.parametrize("payload_kg", [None, 0.0, 300.0])
def test_throttle_and_power_pass_through_the_trimmed_points(table, payload_kg):
    rows = _ok_rows(payload_kg)
    if payload_kg is not None:
        table = PerformanceTable(payload_kg=payload_kg)
    rng = np.random.default_rng(7)
    for i in rng.choice(len(rows), size=60, replace=False):
        r = rows[i]
        args = (float(r["tas_mps"]), float(r["alt_m"]), float(r["mass_kg"]), float(r["vs_mps"]))
        assert float(table.throttle(*args)) == pytest.approx(float(r["throttle"]), abs=1e-9)
        assert float(table.shaft_power_w(*args)) == pytest.approx(
            float(r["shaft_power_kw"]) * 1000.0, rel=1e-9)


def test_climb_curves_agree_with_the_pointwise_methods(table):
    tas, alt, mass = 47.3, 2730.0, 905.0
    vs, thr, power, flow = table.climb_curves(tas, alt, mass)
    for k in (0, 5, 9, len(vs) - 1):
        assert thr[k] == pytest.approx(float(table.throttle(tas, alt, mass, vs[k])), rel=1e-12)
        assert power[k] == pytest.approx(float(table.shaft_power_w(tas, alt, mass, vs[k])),
                                         rel=1e-12)
        assert flow[k] == pytest.approx(float(table.fuel_flow_kg_s(tas, alt, mass, vs[k])),
                                        rel=1e-12)
    # more climb needs more throttle, more power and more fuel
    assert np.all(np.diff(thr) > 0) and np.all(np.diff(power) > 0) and np.all(np.diff(flow) > 0)
