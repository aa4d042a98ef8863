"""The committed performance table matches fresh trims of the model."""

import numpy as np
import pytest

from aircraft.calibrate import model_hash, trim_at_mass
from aircraft.errors import PerformanceTableError, TrimFailure
from aircraft.performance import PerformanceTable


def test_table_matches_retrimmed_points(ac, table):
    rng = np.random.default_rng(20261214)
    errors = []
    while len(errors) < 25:
        alt = rng.uniform(0.0, 8000.0)
        mass = rng.uniform(660.0, 1016.0)
        lo, hi = table.tas_limits_mps(alt, mass)
        tas = rng.uniform(lo, hi)
        vs = rng.choice([0.0, table.climb_rate_mps(tas, alt, mass),
                         -table.descent_rate_mps(tas, alt, mass)])
        try:
            point = trim_at_mass(ac, tas_mps=tas, alt_m=alt, mass_kg=mass, vs_mps=vs)
        except TrimFailure:
            continue
        predicted = float(table.fuel_flow_kg_s(tas, alt, mass, vs))
        errors.append((predicted - point.fuel_flow_kg_s) / point.fuel_flow_kg_s)
    errors = np.abs(errors)
    assert errors.max() < 0.01, f"worst relative fuel-flow error {errors.max():.4f} > 0.01"


def test_slope_is_the_derivative_of_the_flow(table):
    tas = np.linspace(38.0, 55.0, 9)
    h = 1e-4
    numeric = (table.fuel_flow_kg_s(tas + h, 3000.0, 900.0)
               - table.fuel_flow_kg_s(tas - h, 3000.0, 900.0)) / (2 * h)
    np.testing.assert_allclose(table.fuel_flow_slope(tas, 3000.0, 900.0), numeric, rtol=1e-5)


def test_limits_are_ordered_and_climb_policy_is_achievable(table):
    for alt in (0.0, 4000.0, 8000.0):
        lo, hi = table.tas_limits_mps(alt, 1016.0)
        assert lo < hi
        mid = 0.5 * (lo + hi)
        assert 0.0 <= table.climb_rate_mps(mid, alt, 1016.0) <= table.max_climb_rate_mps(
            mid, alt, 1016.0)


def test_table_is_refused_when_model_files_change(tmp_path):
    src = PerformanceTable.__init__.__globals__["PROJECT_ROOT"] / "aircraft" / "male"
    for name in ("performance.csv", "envelope.csv"):
        text = (src / name).read_text().replace(model_hash(), "0" * 64)
        (tmp_path / name).write_text(text)
    with pytest.raises(PerformanceTableError, match="regenerate with `bench calibrate`"):
        PerformanceTable(tmp_path)


def test_missing_table_names_the_file(tmp_path):
    with pytest.raises(PerformanceTableError, match=f"{tmp_path}/performance.csv: missing"):
        PerformanceTable(tmp_path)
