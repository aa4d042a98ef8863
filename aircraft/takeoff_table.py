"""The take-off's cost as flown in JSBSim: time, fuel and distance from the run-up on the
brakes to a climb-out height, against mass, runway elevation and the headwind along the runway.

`takeoff.csv` (beside the model) is written by `bench calibrate --takeoff`, which flies the
bench's own take-off (bench.sim.takeoff) over a grid; `TakeoffTable` reads it and interpolates
linearly on the regular grid (mass kg, elevation m, headwind m/s, height above the runway m).
The speeds the take-off is flown at are `takeoff_speeds`, from the performance table, so the
calibration and the bench use the same. SI throughout. Calm air; turbulence and crosswind are
not in the table (the bench's take-off still flies them)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aircraft.grid_table import GridTable
from aircraft.performance import PerformanceTable
from aircraft.sim import PROJECT_ROOT

FORMAT_VERSION = 1
COLUMNS = ("mass_kg", "elevation_m", "headwind_mps", "agl_m", "time_s", "fuel_kg", "along_m",
           "ground_roll_m", "liftoff_tas_mps", "vr_mps", "vy_mps")
AXES = ("mass_kg", "elevation_m", "headwind_mps", "agl_m")
VALUES = ("time_s", "fuel_kg", "along_m", "ground_roll_m", "liftoff_tas_mps")
#: Vr as a multiple of the 1-g stall at the take-off mass (the take-off controller's tests
#: showed the rotation lifts off at about 1.13 x the stall from this)
VR_OVER_STALL = 1.1


def takeoff_speeds(table: PerformanceTable, elevation_m: float, mass_kg: float,
                   n: int = 400) -> tuple[float, float]:
    """(Vr, Vy) in m/s TAS: Vr = `VR_OVER_STALL` x the 1-g stall; Vy the TAS of the best climb
    rate at max continuous power over the table's level band at the runway's elevation."""
    lo, hi = table.tas_limits_mps(elevation_m, mass_kg)
    tas = np.linspace(lo, hi, n)
    rates = [table.max_climb_rate_mps(float(v), elevation_m, mass_kg) for v in tas]
    return VR_OVER_STALL * table.stall_speed_mps(elevation_m, mass_kg), float(
        tas[int(np.argmax(rates))])


@dataclass(frozen=True)
class TakeoffCost:
    """Run-up to the climb-out point: duration (s), fuel (kg), distance from the threshold
    along the runway's heading (m), ground roll (m) and lift-off TAS (m/s)."""

    time_s: float
    fuel_kg: float
    along_m: float
    ground_roll_m: float
    liftoff_tas_mps: float


class TakeoffTable:
    """`takeoff.csv` interpolated on its grid; a query outside it is an error, not a guess."""

    def __init__(self, path: Path | None = None, *, model: str = "male"):
        self.path = Path(path) if path else PROJECT_ROOT / "aircraft" / model / "takeoff.csv"
        self._grid = GridTable(self.path, axes=AXES, values=VALUES, model=model,
                               regenerate="bench calibrate --takeoff")
        self.meta = self._grid.meta

    def limits(self) -> dict[str, tuple[float, float]]:
        """Each axis's range (its name -> (min, max))."""
        return self._grid.limits()

    def cost(self, *, mass_kg: float, elevation_m: float, headwind_mps: float,
             climb_out_agl_m: float) -> TakeoffCost:
        """The take-off's cost at this condition (linear in each axis)."""
        return TakeoffCost(**self._grid.at((mass_kg, elevation_m, headwind_mps,
                                            climb_out_agl_m)))
