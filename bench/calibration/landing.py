"""The landing's cost, flown: `bench calibrate --landing` flies the bench's own landing
(bench.sim.landing.fly_landing at Vref, `aircraft.landing_table.landing_speed_mps`) from the
FAF at `REFERENCE_FAF_HEIGHT_M`, trimmed level at Vref on the runway's heading, over a grid of
masses, runway elevations, headwinds and glide paths, records the time and fuel from each
height of the final to the stop, and writes `landing.csv` beside the model. Calm air; loading
by the nominal rule (aircraft.loading.loading_for_mass)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from aircraft.calibrate import write_table_csv
from aircraft.flight import start_trimmed
from aircraft.landing_table import (
    COLUMNS,
    FORMAT_VERSION,
    REFERENCE_FAF_HEIGHT_M,
    landing_speed_mps,
)
from aircraft.loading import loading_for_mass
from aircraft.performance import PerformanceTable
from aircraft.sim import PROJECT_ROOT, Aircraft
from bench.calibration.grid import fly_grid, table_header
from bench.sim.landing import fly_landing
from guidance.landing import LandingSettings
from guidance.runway import Runway

RUNWAY_LAT_DEG, RUNWAY_LON_DEG = 45.0, 0.0
RUNWAY_HEADING_RAD = math.radians(90.0)
RUNWAY_LENGTH_M = 3000.0  # long enough for every grid point's rollout


@dataclass(frozen=True)
class LandingGrid:
    """Points flown: masses (kg), runway elevations (m MSL), headwinds along the runway (m/s,
    negative: tailwind), glide paths (deg) and the heights of the main wheels on the final
    recorded in each landing (m, at most the FAF's)."""

    mass_kg: tuple[float, ...] = (650.0, 850.0, 1016.0)
    elevation_m: tuple[float, ...] = (0.0, 1500.0, 3000.0)
    headwind_mps: tuple[float, ...] = (-5.0, 0.0, 7.5, 15.0)
    glide_path_deg: tuple[float, ...] = (2.5, 3.0, 4.0, 5.0)
    height_m: tuple[float, ...] = (150.0, 200.0, 250.0, 300.0)


def fly_point(mass_kg: float, elevation_m: float, headwind_mps: float, glide_path_deg: float,
              heights_m: tuple[float, ...], model: str = "male") -> list[dict]:
    """One landing from the FAF, a row per recorded height."""
    fuel, payload = loading_for_mass(mass_kg)
    table = PerformanceTable(payload_kg=payload, model=model)
    vref = landing_speed_mps(table, elevation_m, mass_kg)
    runway = Runway(RUNWAY_LAT_DEG, RUNWAY_LON_DEG, elevation_m, RUNWAY_HEADING_RAD,
                    RUNWAY_LENGTH_M)
    settings = LandingSettings(vref_mps=vref, glide_path_rad=math.radians(glide_path_deg))
    faf_along = settings.aim_point_m - REFERENCE_FAF_HEIGHT_M / math.tan(settings.glide_path_rad)
    lat, lon, alt = runway.geodetic_of(faf_along, 0.0,
                                       REFERENCE_FAF_HEIGHT_M + settings.gear_below_cg_m)
    ac = Aircraft(model)
    start_trimmed(ac, lat_rad=math.radians(lat), lon_rad=math.radians(lon), alt_m=alt,
                  tas_mps=vref, heading_rad=RUNWAY_HEADING_RAD, fuel_kg=fuel, payload_kg=payload)
    ac.set("position/terrain-elevation-asl-ft", elevation_m / 0.3048)
    # a wind from the runway's heading: towards -heading (east, north)
    wind = (-headwind_mps * math.sin(RUNWAY_HEADING_RAD),
            -headwind_mps * math.cos(RUNWAY_HEADING_RAD))
    ac.set_wind_ned(wind[1], wind[0])
    flown = fly_landing(ac, runway, settings, wind_en_mps=wind, record_heights_m=heights_m)
    if not flown.stopped:
        raise RuntimeError(f"calibration landing at mass {mass_kg} kg, elevation {elevation_m} m, "
                           f"headwind {headwind_mps} m/s, {glide_path_deg} deg did not stop: "
                           f"{flown.go_around_reason or flown.phases[-1][0]}")
    return [{"mass_kg": mass_kg, "elevation_m": elevation_m, "headwind_mps": headwind_mps,
             "glide_path_deg": glide_path_deg, "height_m": h,
             "time_s": round(flown.end_sim_s - t, 4), "fuel_kg": round(f - flown.fuel_end_kg, 5),
             "touchdown_along_m": round(flown.touchdown_along_m, 2),
             "stop_along_m": round(flown.stop_along_m, 2), "vref_mps": round(vref, 3)}
            for h, t, f in flown.crossings]


def _fly(args: tuple) -> list[dict]:
    return fly_point(*args)


def calibrate_landing(out: Path | None = None, *, model: str = "male", jobs: int = 1,
                      grid: LandingGrid | None = None,
                      progress: Callable[[str], None] | None = None) -> Path:
    """Fly the grid and write `landing.csv` (in `out`, default beside the model)."""
    grid = grid or LandingGrid()
    points = [(m, e, w, g, grid.height_m, model) for m in grid.mass_kg
              for e in grid.elevation_m for w in grid.headwind_mps for g in grid.glide_path_deg]
    rows = fly_grid(_fly, points, jobs=jobs, progress=progress, describe=lambda p: (
        f"landing: mass {p[0]:g} kg, elevation {p[1]:g} m, headwind {p[2]:g} m/s, "
        f"glide path {p[3]:g} deg"))
    path = (Path(out) if out else PROJECT_ROOT / "aircraft" / model) / "landing.csv"
    header = table_header("bench calibrate --landing", FORMAT_VERSION, model, (
        "how: bench.sim.landing.fly_landing from the FAF "
        f"{REFERENCE_FAF_HEIGHT_M:g} m above the runway, trimmed level at vref_mps "
        "(aircraft.landing_table.landing_speed_mps) on the runway heading, calm air, a steady "
        "wind along the runway; loading by aircraft.loading.loading_for_mass",
        "time_s, fuel_kg: from the first step at or below height_m (main wheels above the "
        "runway) to the stop; touchdown_along_m, stop_along_m from the threshold",
        "units: SI, angles in deg"))
    write_table_csv(path, header, COLUMNS, rows)
    return path
