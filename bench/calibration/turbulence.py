"""What MIL-F-8785C turbulence costs the aircraft, flown in JSBSim through the bench's own
guidance and autopilot: the fuel flow against calm air at the same held TAS, the throttle
activity (so that the planner keeps throttle in hand) and the TAS lost at full throttle.

Gust loads swing the angle of attack by w/V (about 3 deg in moderate turbulence at 55 m/s),
and the induced drag, quadratic in lift, is higher on average than at the mean lift: the cost
is largest at low speed. The calm trim table cannot know it, so `bench calibrate --turbulence`
flies each grid point for `measure_s` after `settle_s`, in calm air once and in turbulence over
`seeds`, and `aircraft.turbulence` turns the rows into a performance model for the planner.

A 15-minute flight does not average turbulence out: the mean vertical gust over it (a sink or
a lift the altitude hold pays or banks) moves its fuel by several per cent. Each flight's fuel
is therefore corrected by its energy balance, the mean downward gust and the energy height
gained, each priced by the table's fuel flow per m/s of climb: a control variate of known mean
(zero), which leaves the cost of flying in turbulence and removes most of the seed-to-seed
spread (the uncorrected factor is kept beside it).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np

from aircraft.calibrate import model_hash
from aircraft.errors import TrimFailure
from aircraft.flight import start_trimmed
from aircraft.loading import EMPTY_MASS_KG, NOMINAL_PAYLOAD_KG
from aircraft.performance import PerformanceTable
from aircraft.sim import PROJECT_ROOT, Aircraft
from aircraft.turbulence import FILE_NAME, FORMAT_VERSION, SEVERITY_NAMES, THROTTLE_CAP
from aircraft.units import G0_MPS2, KG_PER_LB, M_PER_FT
from bench.sim.loop import FlightLoop
from guidance.flight_plan import FlightPlan, LegTarget, Waypoint
from guidance.guide import Guidance

GUIDANCE_HZ = 5.0  # as `bench run` (bench.run.RunSettings.guidance_hz)
WIND_20FT_MPS = 15.0  # as `bench run` (bench.sim.world.WorldSettings); no effect above 2,000 ft
START_LAT_DEG = 45.0
FLIGHTS_FILE_NAME = "turbulence_flights.csv"
MIN_CLIMB_MPS = 0.2  # points whose calm climb rate is below this fly no climb (ratio 1 kept)
CLIMB_SETTLE_S = 60.0


@dataclass(frozen=True)
class TurbulenceGrid:
    """Points flown: severities (JSBSim milspec index), altitudes (m), masses (kg), TAS as a
    fraction of the calm level band at (alt, mass), and the turbulence seeds."""

    severities: tuple[int, ...] = (3, 4, 6)
    alt_m: tuple[float, ...] = (1000.0, 3000.0, 5000.0)
    mass_kg: tuple[float, ...] = (750.0, 1000.0)
    tas_fraction: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0)
    seeds: tuple[int, ...] = (1, 2, 3)
    settle_s: float = 120.0
    measure_s: float = 900.0
    climb_measure_s: float = 600.0


@dataclass(frozen=True)
class PointFlight:
    """One flight at a held TAS set-point, measured after the settling time: fuel burned
    (kg) over `measure_s`, mean and standard deviation of the TAS (m/s) and of the throttle,
    and the fraction of guidance ticks with the throttle at its cap; the mean downward gust
    (m/s) and the energy height gained (m, h + V^2 / 2g) over the same time, the two terms of
    the energy balance that a finite flight does not average out."""

    severity: int
    seed: int
    alt_m: float
    mass_kg: float
    tas_cmd_mps: float
    measure_s: float
    fuel_kg: float
    tas_mean_mps: float
    tas_sd_mps: float
    throttle_mean: float
    throttle_sd: float
    throttle_capped_frac: float
    alt_sd_m: float
    turb_down_mean_mps: float
    energy_height_gain_m: float
    climb_cmd_mps: float = 0.0
    climb_mps: float = 0.0


def fly_point(*, severity: int, seed: int, alt_m: float, mass_kg: float, tas_mps: float,
              settle_s: float, measure_s: float, climb_cmd_mps: float = 0.0,
              payload_kg: float = NOMINAL_PAYLOAD_KG) -> PointFlight:
    """Trim at (alt, TAS, mass), fly north on one straight leg holding the TAS, and measure
    over `measure_s` after `settle_s` (severity 0: calm air). With `climb_cmd_mps` > 0 the
    leg climbs, the autopilot's climb-rate limit at that value, from below `alt_m` so that the
    measured climb is centred on it, and `climb_mps` is the climb rate achieved over the
    ground (m/s)."""
    ac = Aircraft()
    start_alt = alt_m - 0.5 * climb_cmd_mps * (settle_s + measure_s)
    end_alt = alt_m + (3000.0 if climb_cmd_mps > 0 else 0.0)
    for trim_tas in (tas_mps, 0.97 * tas_mps):  # the band's top may just miss a trim
        try:
            start_trimmed(ac, lat_rad=math.radians(START_LAT_DEG), lon_rad=0.0, alt_m=start_alt,
                          tas_mps=trim_tas, heading_rad=0.0,
                          fuel_kg=mass_kg - EMPTY_MASS_KG - payload_kg, payload_kg=payload_kg)
            break
        except TrimFailure:
            if trim_tas != tas_mps:
                raise
    if severity:
        ac.set_turbulence(severity=severity, wind_20ft_mps=WIND_20FT_MPS, seed=seed)
    run_m = 1.3 * tas_mps * (settle_s + measure_s) + 10_000.0
    plan = FlightPlan(
        waypoints=(Waypoint("A", START_LAT_DEG, 0.0, start_alt),
                   Waypoint("B", START_LAT_DEG + math.degrees(run_m / 6.371e6), 0.0, end_alt)),
        legs=(LegTarget(tas_mps=tas_mps, climb_rate_mps=climb_cmd_mps or 2.5),),
        turn_radius_m=0.0)
    guidance = Guidance(plan)
    loop = FlightLoop(ac, guidance_hz=GUIDANCE_HZ, record_hz=GUIDANCE_HZ)
    fuel = ac.node("propulsion/total-fuel-lbs")
    throttle = ac.node("fcs/throttle-pos-norm[0]")
    down = ac.node("atmosphere/turb-down-fps")
    loop.fly(guidance, until_time_s=loop.start_time_s + settle_s)
    fuel0, t0 = fuel.get_double_value(), loop.time_s
    s0 = loop.read()
    tas, thr, alt, w_down = [], [], [], []

    def sample(s, sp) -> bool:
        tas.append(s.tas_mps)
        thr.append(throttle.get_double_value())
        alt.append(s.alt_m)
        w_down.append(down.get_double_value() * M_PER_FT)
        return False

    loop.fly(guidance, until_time_s=t0 + measure_s, monitor=sample)
    s1 = loop.read()
    g = G0_MPS2
    tas_a, thr_a = np.asarray(tas), np.asarray(thr)
    return PointFlight(
        severity=severity, seed=seed, alt_m=alt_m, mass_kg=mass_kg, tas_cmd_mps=tas_mps,
        measure_s=loop.time_s - t0, fuel_kg=(fuel0 - fuel.get_double_value()) * KG_PER_LB,
        tas_mean_mps=float(tas_a.mean()), tas_sd_mps=float(tas_a.std()),
        throttle_mean=float(thr_a.mean()), throttle_sd=float(thr_a.std()),
        throttle_capped_frac=float(np.mean(thr_a >= THROTTLE_CAP - 1e-3)),
        alt_sd_m=float(np.std(alt)), turb_down_mean_mps=float(np.mean(w_down)),
        energy_height_gain_m=(s1.alt_m + s1.tas_mps ** 2 / (2 * g))
        - (s0.alt_m + s0.tas_mps ** 2 / (2 * g)),
        climb_cmd_mps=climb_cmd_mps, climb_mps=(s1.alt_m - s0.alt_m) / (loop.time_s - t0))


def _fly_job(job: dict) -> PointFlight:
    return fly_point(**job)


@dataclass(frozen=True)
class CostRow:
    """One row of `turbulence.csv`: at (severity, alt, mass, TAS fraction of the calm band),
    the commanded and the mean flown TAS (m/s), the fuel-flow factor against calm air at the
    flown TAS (mean over the seeds, and its standard deviation; corrected by each flight's
    energy balance, and raw), the throttle's mean and standard deviation, the TAS the
    turbulence lost against calm air
    (m/s, positive = slower) and the fraction of time at the throttle cap; the calm profile's
    climb rate (m/s) flown as the autopilot's limit, and the fraction of it achieved (mean
    over the seeds and its standard deviation; 1 where no climb was flown)."""

    severity: int
    alt_m: float
    mass_kg: float
    tas_fraction: float
    tas_cmd_mps: float
    tas_flown_mps: float
    fuel_factor: float
    fuel_factor_sd: float
    fuel_factor_raw: float
    fuel_factor_raw_sd: float
    throttle_mean: float
    throttle_sd: float
    tas_loss_mps: float
    throttle_capped_frac: float
    climb_cmd_mps: float
    climb_ratio: float
    climb_ratio_sd: float
    seeds: int


def _points(grid: TurbulenceGrid, table: PerformanceTable
            ) -> Iterator[tuple[float, float, float, float, float]]:
    """Every grid point: (alt m, mass kg, TAS fraction, TAS m/s, the TAS commanded and
    written, rounded to the mm/s that identifies the point's flights)."""
    for alt in grid.alt_m:
        for mass in grid.mass_kg:
            lo, hi = table.tas_limits_mps(alt, mass)
            for frac in grid.tas_fraction:
                tas = lo + frac * (hi - lo)
                yield alt, mass, frac, tas, round(tas, 3)


def _jobs(grid: TurbulenceGrid, table: PerformanceTable) -> list[dict]:
    jobs = []
    for alt, mass, _, tas, tas_cmd in _points(grid, table):
        climb = table.climb_rate_mps(tas, alt, mass)
        for sev, seed in [(0, 0)] + [(s, k) for s in grid.severities for k in grid.seeds]:
            jobs.append({"severity": sev, "seed": seed, "alt_m": alt, "mass_kg": mass,
                         "tas_mps": tas_cmd, "settle_s": grid.settle_s,
                         "measure_s": grid.measure_s})
            if climb >= MIN_CLIMB_MPS:  # the calm profile's climb, commanded
                jobs.append({**jobs[-1], "climb_cmd_mps": round(climb, 3),
                             "settle_s": CLIMB_SETTLE_S, "measure_s": grid.climb_measure_s})
    return jobs


def corrected_flow_kg_s(f: PointFlight, table: PerformanceTable) -> float:
    """A flight's mean fuel flow (kg/s) less what its energy balance paid: the mean downward
    gust and the energy height gained per second, at the table's fuel flow per m/s of climb."""
    k = table.climb_fuel_slope(f.tas_mean_mps, f.alt_m, f.mass_kg)
    return f.fuel_kg / f.measure_s - k * (f.turb_down_mean_mps
                                          + f.energy_height_gain_m / f.measure_s)


def _point_rows(point: dict[int, list[PointFlight]], severities: Iterable[int], alt: float,
                mass: float, frac: float, tas: float, table: PerformanceTable) -> list[CostRow]:
    """The rows of one (alt, mass, TAS) point: each severity's flights against the calm one."""
    level = {s: [f for f in fl if f.climb_cmd_mps == 0.0] for s, fl in point.items()}
    climbs = {s: [f for f in fl if f.climb_cmd_mps > 0.0] for s, fl in point.items()}
    calm = level[0][0]
    calm_flow = corrected_flow_kg_s(calm, table)
    calm_ref = float(table.fuel_flow_kg_s(calm.tas_mean_mps, alt, mass))
    rows = []
    for sev in severities:
        fl = level[sev]
        ratios = np.array([f.climb_mps / f.climb_cmd_mps for f in climbs.get(sev, [])])
        calm_at = [calm_flow * float(table.fuel_flow_kg_s(f.tas_mean_mps, alt, mass)) / calm_ref
                   for f in fl]
        pairs = list(zip(fl, calm_at, strict=True))
        factors = np.array([corrected_flow_kg_s(f, table) / c for f, c in pairs])
        raw = np.array([f.fuel_kg / f.measure_s / c for f, c in pairs])
        rows.append(CostRow(
            severity=sev, alt_m=alt, mass_kg=mass, tas_fraction=frac, tas_cmd_mps=tas,
            tas_flown_mps=float(np.mean([f.tas_mean_mps for f in fl])),
            fuel_factor=float(factors.mean()),
            fuel_factor_sd=float(factors.std(ddof=1)) if len(fl) > 1 else 0.0,
            fuel_factor_raw=float(raw.mean()),
            fuel_factor_raw_sd=float(raw.std(ddof=1)) if len(fl) > 1 else 0.0,
            throttle_mean=float(np.mean([f.throttle_mean for f in fl])),
            throttle_sd=float(np.mean([f.throttle_sd for f in fl])),
            tas_loss_mps=calm.tas_mean_mps - float(np.mean([f.tas_mean_mps for f in fl])),
            throttle_capped_frac=float(np.mean([f.throttle_capped_frac for f in fl])),
            climb_cmd_mps=climbs[0][0].climb_cmd_mps if climbs.get(0) else 0.0,
            climb_ratio=float(ratios.mean()) if len(ratios) else 1.0,
            climb_ratio_sd=float(ratios.std(ddof=1)) if len(ratios) > 1 else 0.0,
            seeds=len(fl)))
    return rows


def cost_rows(flights: Iterable[PointFlight], grid: TurbulenceGrid,
              table: PerformanceTable) -> list[CostRow]:
    """The cost rows of a calibration's flights: each turbulent flight's fuel flow against the
    calm flight of its point, moved by the table to the turbulent flight's mean TAS (what the
    planner's TAS stands for: guidance keeps the planned times, so the mean speed is the
    plan's); fuel per second, so that a flight a step longer does not count."""
    by_point: dict[tuple, dict[int, list[PointFlight]]] = {}
    for f in flights:
        by_point.setdefault((f.alt_m, f.mass_kg, f.tas_cmd_mps), {}).setdefault(
            f.severity, []).append(f)
    rows = []
    for alt, mass, frac, _, tas_cmd in _points(grid, table):
        rows += _point_rows(by_point[(alt, mass, tas_cmd)], grid.severities, alt, mass, frac,
                            tas_cmd, table)
    return rows


def write_costs(path: Path, rows: list[CostRow], grid: TurbulenceGrid, model: str) -> None:
    """`turbulence.csv`: comment lines of metadata (format, model hash, how it was flown),
    then one header line and the rows."""
    names = [f.name for f in fields(CostRow)]
    with open(path, "w", newline="", encoding="utf-8") as fh:
        fh.write(f"# format_version={FORMAT_VERSION}\n# model_sha256={model_hash(model)}\n")
        fh.write(f"# flown: {len(grid.seeds)} seeds per point, {grid.measure_s:g} s measured "
                 f"after {grid.settle_s:g} s, guidance at {GUIDANCE_HZ:g} Hz, "
                 f"payload {NOMINAL_PAYLOAD_KG:g} kg; severities "
                 + ", ".join(f"{s} = {SEVERITY_NAMES.get(s, '?')}" for s in grid.severities)
                 + "\n")
        w = csv.DictWriter(fh, fieldnames=names, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v)
                        for k, v in asdict(r).items()})


def calibrate_turbulence(out: Path | None = None, *, model: str = "male", jobs: int = 1,
                         grid: TurbulenceGrid | None = None,
                         progress: Callable[[str], None] | None = None) -> Path:
    """Fly the grid (one fresh process per flight) and write `turbulence.csv` beside the model
    (or in `out`); returns its path."""
    grid = grid or TurbulenceGrid()
    table = PerformanceTable(model=model)
    todo = _jobs(grid, table)
    flights: list[PointFlight] = []
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        for k, f in enumerate(pool.map(_fly_job, todo), 1):
            flights.append(f)
            if progress and (k % 10 == 0 or k == len(todo)):
                progress(f"{k}/{len(todo)} flights")
    rows = cost_rows(flights, grid, table)
    folder = Path(out) if out else PROJECT_ROOT / "aircraft" / model
    write_costs(folder / FILE_NAME, rows, grid, model)
    write_flights(folder / FLIGHTS_FILE_NAME, flights)
    return folder / FILE_NAME


def write_flights(path: Path, flights: list[PointFlight]) -> None:
    """Every flight of a calibration, one row each: the evidence behind `turbulence.csv`."""
    names = [f.name for f in fields(PointFlight)]
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=names, lineterminator="\n")
        w.writeheader()
        for f in flights:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v)
                        for k, v in asdict(f).items()})


def read_flights(path: Path) -> list[PointFlight]:
    """The flights `write_flights` wrote (to recompute the rows without flying again)."""
    types = {f.name: f.type for f in fields(PointFlight)}
    with open(path, newline="", encoding="utf-8") as fh:
        return [PointFlight(**{k: (int(v) if types[k] == "int" else float(v))
                               for k, v in row.items()}) for row in csv.DictReader(fh)]
