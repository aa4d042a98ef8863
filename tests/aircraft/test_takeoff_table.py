"""The take-off cost table against take-offs flown again: a grid point reproduces its row, an
off-grid point is interpolated within the spread of the grid's curvature, and a query outside
the calibrated grid is refused."""

from __future__ import annotations

import pytest

from aircraft.errors import PerformanceTableError
from aircraft.takeoff_table import TakeoffTable


@pytest.fixture(scope="module")
def table() -> TakeoffTable:
    return TakeoffTable()


def test_the_grid_is_full_and_physical(table):
    lim = table.limits()
    assert lim["mass_kg"] == (650.0, 1016.0) and lim["agl_m"] == (50.0, 500.0)
    light = table.cost(mass_kg=650.0, elevation_m=0.0, headwind_mps=0.0, climb_out_agl_m=150.0)
    heavy = table.cost(mass_kg=1016.0, elevation_m=0.0, headwind_mps=0.0, climb_out_agl_m=150.0)
    high = table.cost(mass_kg=1016.0, elevation_m=3000.0, headwind_mps=0.0,
                      climb_out_agl_m=150.0)
    head = table.cost(mass_kg=1016.0, elevation_m=0.0, headwind_mps=10.0, climb_out_agl_m=150.0)
    # heavier, higher: longer; a headwind shortens the ground roll by about (1 - w/V)^2
    assert light.ground_roll_m < heavy.ground_roll_m < high.ground_roll_m
    assert light.fuel_kg < heavy.fuel_kg < high.fuel_kg
    ratio = head.ground_roll_m / heavy.ground_roll_m
    assert (1 - 10.0 / heavy.liftoff_tas_mps) ** 2 == pytest.approx(ratio, rel=0.15)


def test_outside_the_grid_is_refused(table):
    with pytest.raises(PerformanceTableError, match="elevation_m 3500 outside"):
        table.cost(mass_kg=900.0, elevation_m=3500.0, headwind_mps=0.0, climb_out_agl_m=150.0)


@pytest.mark.slow
def test_flown_take_offs_against_the_table(table):
    from bench.calibration.takeoff import fly_point

    # a grid point, flown again: its rows exactly (same code, deterministic)
    rows = fly_point(850.0, 1000.0, 5.0, (100.0, 300.0))
    for r in rows:
        c = table.cost(mass_kg=850.0, elevation_m=1000.0, headwind_mps=5.0,
                       climb_out_agl_m=r["agl_m"])
        assert (c.time_s, c.fuel_kg, c.along_m) == pytest.approx(
            (r["time_s"], r["fuel_kg"], r["along_m"]), abs=1e-6)
    # off the grid in every axis: linear interpolation within 1.5 %
    (r,) = fly_point(900.0, 1500.0, 2.5, (175.0,))
    c = table.cost(mass_kg=900.0, elevation_m=1500.0, headwind_mps=2.5, climb_out_agl_m=175.0)
    assert c.time_s == pytest.approx(r["time_s"], rel=0.015)
    assert c.fuel_kg == pytest.approx(r["fuel_kg"], rel=0.015)
    assert c.along_m == pytest.approx(r["along_m"], rel=0.015)
    assert c.ground_roll_m == pytest.approx(r["ground_roll_m"], rel=0.03)
