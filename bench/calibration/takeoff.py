"""The take-off's cost, flown: `bench calibrate --takeoff` flies the bench's own take-off
(bench.sim.takeoff.fly_takeoff, at `aircraft.takeoff_table.takeoff_speeds`) over a grid of
masses, runway elevations and headwinds, records the time, fuel and distance at each height of
the climb-out, and writes `takeoff.csv` beside the model, which `aircraft.takeoff_table` reads
for the planner. Calm air; loading by the nominal rule (aircraft.loading.loading_for_mass)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from aircraft.calibrate import write_table_csv
from aircraft.flight import start_on_runway
from aircraft.loading import loading_for_mass
from aircraft.performance import PerformanceTable
from aircraft.sim import PROJECT_ROOT, Aircraft
from aircraft.takeoff_table import COLUMNS, FORMAT_VERSION, takeoff_speeds
from bench.calibration.grid import fly_grid, table_header
from bench.sim.takeoff import fly_takeoff
from guidance.takeoff import Runway, TakeoffSettings

RUNWAY_LAT_DEG, RUNWAY_LON_DEG = 45.0, 0.0
RUNWAY_HEADING_RAD = math.radians(90.0)  # the wind blows from the east: a headwind


@dataclass(frozen=True)
class TakeoffGrid:
    """Points flown: masses (kg), runway elevations (m MSL), headwinds along the runway (m/s,
    negative: tailwind) and the heights above the runway recorded in each climb-out (m)."""

    mass_kg: tuple[float, ...] = (650.0, 750.0, 850.0, 950.0, 1016.0)
    elevation_m: tuple[float, ...] = (0.0, 1000.0, 2000.0, 3000.0)
    headwind_mps: tuple[float, ...] = (-5.0, 0.0, 5.0, 10.0, 15.0)
    agl_m: tuple[float, ...] = (50.0, 100.0, 150.0, 200.0, 300.0, 400.0, 500.0)


def fly_point(mass_kg: float, elevation_m: float, headwind_mps: float,
              agl_m: tuple[float, ...], model: str = "male") -> list[dict]:
    """One take-off, a row per recorded height."""
    fuel, payload = loading_for_mass(mass_kg)
    table = PerformanceTable(payload_kg=payload, model=model)
    vr, vy = takeoff_speeds(table, elevation_m, mass_kg)
    ac = Aircraft(model)
    start_on_runway(ac, lat_rad=math.radians(RUNWAY_LAT_DEG),
                    lon_rad=math.radians(RUNWAY_LON_DEG), elevation_m=elevation_m,
                    heading_rad=RUNWAY_HEADING_RAD, fuel_kg=fuel, payload_kg=payload)
    # a wind from the runway's heading: towards -heading
    ac.set_wind_ned(-headwind_mps * math.cos(RUNWAY_HEADING_RAD),
                    -headwind_mps * math.sin(RUNWAY_HEADING_RAD))
    runway = Runway(RUNWAY_LAT_DEG, RUNWAY_LON_DEG, elevation_m, RUNWAY_HEADING_RAD, 5000.0)
    flown = fly_takeoff(ac, runway, TakeoffSettings(vr_mps=vr, vy_mps=vy),
                        climb_out_agl_m=max(agl_m), record_heights_agl_m=agl_m)
    return [{"mass_kg": mass_kg, "elevation_m": elevation_m, "headwind_mps": headwind_mps,
             "agl_m": h, "time_s": round(t - flown.start_sim_s, 4),
             "fuel_kg": round(flown.fuel_start_kg - f, 5), "along_m": round(along, 2),
             "ground_roll_m": round(flown.ground_roll_m, 2),
             "liftoff_tas_mps": round(flown.liftoff_tas_mps, 3), "vr_mps": round(vr, 3),
             "vy_mps": round(vy, 3)} for h, t, f, along in flown.crossings]


def _fly(args: tuple) -> list[dict]:
    return fly_point(*args)


def calibrate_takeoff(out: Path | None = None, *, model: str = "male", jobs: int = 1,
                      grid: TakeoffGrid | None = None,
                      progress: Callable[[str], None] | None = None) -> Path:
    """Fly the grid and write `takeoff.csv` (in `out`, default beside the model)."""
    grid = grid or TakeoffGrid()
    points = [(m, e, w, grid.agl_m, model) for m in grid.mass_kg for e in grid.elevation_m
              for w in grid.headwind_mps]
    rows = fly_grid(_fly, points, jobs=jobs, progress=progress, describe=lambda p: (
        f"take-off: mass {p[0]:g} kg, elevation {p[1]:g} m, headwind {p[2]:g} m/s"))
    path = (Path(out) if out else PROJECT_ROOT / "aircraft" / model) / "takeoff.csv"
    header = table_header("bench calibrate --takeoff", FORMAT_VERSION, model, (
        "how: bench.sim.takeoff.fly_takeoff from rest on the runway (3 s run-up on the "
        "brakes at take-off power), rotation at vr_mps, climb-out at vy_mps "
        "(aircraft.takeoff_table.takeoff_speeds), calm air, a steady wind along the runway; "
        "loading by aircraft.loading.loading_for_mass",
        "time_s, fuel_kg, along_m: from the start of the run-up to the first step at agl_m "
        "above the runway; along_m from the start point along the runway heading",
        "units: SI"))
    write_table_csv(path, header, COLUMNS, rows)
    return path
