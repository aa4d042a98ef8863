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

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from aircraft.calibrate import model_hash
from aircraft.errors import PerformanceTableError
from aircraft.performance import PerformanceTable
from aircraft.sim import PROJECT_ROOT
from aircraft.table_file import read_table_file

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
        self.meta, cols = read_table_file(self.path, COLUMNS)
        if self.meta.get("model_sha256") != model_hash(model):
            raise PerformanceTableError(f"{self.path}: made for another version of the model "
                                        f"{model!r}; regenerate with `bench calibrate --landing`")
        self.axes = tuple(np.unique(cols[a]) for a in AXES)
        shape = tuple(len(a) for a in self.axes)
        if int(np.prod(shape)) != len(cols["mass_kg"]):
            raise PerformanceTableError(f"{self.path}: not a full regular grid over {AXES}")
        order = np.lexsort(tuple(cols[a] for a in reversed(AXES)))
        self._interp = {
            v: RegularGridInterpolator(self.axes, cols[v][order].reshape(shape),
                                       bounds_error=True) for v in VALUES}

    def limits(self) -> dict[str, tuple[float, float]]:
        """Each axis's range (its name -> (min, max))."""
        return {a: (float(ax[0]), float(ax[-1])) for a, ax in zip(AXES, self.axes, strict=True)}

    def cost(self, *, mass_kg: float, elevation_m: float, headwind_mps: float,
             glide_path_deg: float, height_m: float) -> LandingCost:
        """The landing's cost from `height_m` on the glide path at this condition."""
        point = (mass_kg, elevation_m, headwind_mps, glide_path_deg, height_m)
        for name, x, (lo, hi) in zip(AXES, point, self.limits().values(), strict=True):
            if not lo - 1e-9 <= x <= hi + 1e-9:
                raise PerformanceTableError(
                    f"{self.path}: {name} {x:g} outside the calibrated {lo:g}..{hi:g}")
        q = np.array([[min(max(x, ax[0]), ax[-1]) for x, ax in zip(point, self.axes,
                                                                     strict=True)]])
        return LandingCost(**{k: float(f(q)[0]) for k, f in self._interp.items()})
