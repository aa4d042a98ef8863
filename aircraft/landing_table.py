"""The landing's cost as flown in JSBSim: time and fuel from a height on the glide path (the
final-approach fix at the circuit's height, or below it) to a stop, against mass, runway
elevation, headwind and the glide path's angle; with the touchdown and the stop's distances.

`landing.csv` (beside the model) is written by `bench calibrate --landing`, which flies the
bench's own landing (bench.sim.landing) from the FAF at `REFERENCE_FAF_HEIGHT_M`, trimmed level
at Vref, over a grid; `LandingTable` interpolates linearly on the regular grid (mass kg,
elevation m, headwind m/s, glide path deg, height m). Vref is `landing_speed_mps`. SI; calm
air (turbulence and crosswind are flown, not priced)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from aircraft.grid_table import GridTable
from aircraft.performance import PerformanceTable
from aircraft.sim import PROJECT_ROOT

FORMAT_VERSION = 1
COLUMNS = ("mass_kg", "elevation_m", "headwind_mps", "glide_path_deg", "height_m", "time_s",
           "fuel_kg", "touchdown_along_m", "stop_along_m", "vref_mps")
AXES = ("mass_kg", "elevation_m", "headwind_mps", "glide_path_deg", "height_m")
VALUES = ("time_s", "fuel_kg", "touchdown_along_m", "stop_along_m")
#: the calibration's FAF: the default circuit height (ApproachSettings.pattern_height_m)
REFERENCE_FAF_HEIGHT_M = 300.0
#: Vref as a multiple of the 1-g stall at the landing mass (the usual 1.3)
VREF_OVER_STALL = 1.3


def landing_speed_mps(table: PerformanceTable, elevation_m: float, mass_kg: float) -> float:
    """Vref (m/s TAS): `VREF_OVER_STALL` x the 1-g stall at the runway's elevation."""
    return VREF_OVER_STALL * table.stall_speed_mps(elevation_m, mass_kg)


@dataclass(frozen=True)
class LandingCost:
    """From a height on the glide path to the stop: duration (s), fuel (kg), and where the
    wheels touched and the aircraft stopped (m from the threshold)."""

    time_s: float
    fuel_kg: float
    touchdown_along_m: float
    stop_along_m: float


class LandingTable:
    """`landing.csv` interpolated on its grid; a query outside it is an error, not a guess."""

    def __init__(self, path: Path | None = None, *, model: str = "male"):
        self.path = Path(path) if path else PROJECT_ROOT / "aircraft" / model / "landing.csv"
        self._grid = GridTable(self.path, axes=AXES, values=VALUES, model=model,
                               regenerate="bench calibrate --landing")
        self.meta = self._grid.meta

    def limits(self) -> dict[str, tuple[float, float]]:
        """Each axis's range (its name -> (min, max))."""
        return self._grid.limits()

    def cost(self, *, mass_kg: float, elevation_m: float, headwind_mps: float,
             glide_path_deg: float, height_m: float) -> LandingCost:
        """The landing's cost from `height_m` on the glide path at this condition."""
        return LandingCost(**self._grid.at((mass_kg, elevation_m, headwind_mps,
                                            glide_path_deg, height_m)))
