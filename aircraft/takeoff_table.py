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
from scipy.interpolate import RegularGridInterpolator

from aircraft.calibrate import model_hash
from aircraft.errors import PerformanceTableError
from aircraft.performance import PerformanceTable
from aircraft.sim import PROJECT_ROOT
from aircraft.table_file import read_table_file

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
        self.meta, cols = read_table_file(self.path, COLUMNS)
        if self.meta.get("model_sha256") != model_hash(model):
            raise PerformanceTableError(f"{self.path}: made for another version of the model "
                                        f"{model!r}; regenerate with `bench calibrate --takeoff`")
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
             climb_out_agl_m: float) -> TakeoffCost:
        """The take-off's cost at this condition (linear in each axis)."""
        point = (mass_kg, elevation_m, headwind_mps, climb_out_agl_m)
        for name, x, (lo, hi) in zip(AXES, point, self.limits().values(), strict=True):
            if not lo - 1e-9 <= x <= hi + 1e-9:
                raise PerformanceTableError(
                    f"{self.path}: {name} {x:g} outside the calibrated {lo:g}..{hi:g}")
        clipped = tuple(min(max(x, ax[0]), ax[-1]) for x, ax in zip(point, self.axes,
                                                                      strict=True))
        q = np.array([clipped])
        v = {k: float(f(q)[0]) for k, f in self._interp.items()}
        return TakeoffCost(**v)
