"""The landing cost table against a landing flown again by the bench's own code: a grid point
reproduces its row (the table is the code that flies, not an older version of it), and a
query outside the calibrated grid is refused."""

from __future__ import annotations

import pytest

from aircraft.errors import PerformanceTableError
from aircraft.landing_table import LandingTable


def test_outside_the_grid_is_refused():
    with pytest.raises(PerformanceTableError, match="headwind_mps -6 outside"):
        LandingTable().cost(mass_kg=850.0, elevation_m=0.0, headwind_mps=-6.0,
                            glide_path_deg=3.0, height_m=300.0)


@pytest.mark.slow
def test_a_grid_point_flown_again_is_its_row():
    from bench.calibration.landing import fly_point

    (row,) = fly_point(850.0, 0.0, 0.0, 3.0, (300.0,))
    c = LandingTable().cost(mass_kg=850.0, elevation_m=0.0, headwind_mps=0.0,
                            glide_path_deg=3.0, height_m=300.0)
    assert (c.time_s, c.fuel_kg, c.touchdown_along_m, c.stop_along_m) == pytest.approx(
        (row["time_s"], row["fuel_kg"], row["touchdown_along_m"], row["stop_along_m"]),
        abs=1e-6)
