"""Generate the performance table of the JSBSim model by trimming it over a grid.

`bench calibrate` calls `calibrate()`; the output (`performance.csv`, `envelope.csv` beside
the model) is regenerated, never hand-edited, and carries the hash of the model files it
was computed from so that a stale table is refused by the loader.
"""

from __future__ import annotations

import csv
import hashlib
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aircraft.errors import TrimFailure
from aircraft.sim import PROJECT_ROOT, Aircraft
from aircraft.trim import TrimPoint, trim

FORMAT_VERSION = 1
EMPTY_MASS_KG = 512.0
NOMINAL_PAYLOAD_KG = 204.0
MIN_FUEL_KG = 5.0
STALL_MARGIN = 1.2  # minimum speed = 1.2 x 1-g stall speed (TAS)


@dataclass(frozen=True)
class Grid:
    """Axes of the steady-flight table (SI)."""

    tas_mps: tuple[float, ...] = tuple(float(v) for v in np.arange(24.0, 66.1, 3.0))
    alt_m: tuple[float, ...] = tuple(float(v) for v in np.arange(0.0, 8000.1, 500.0))
    mass_kg: tuple[float, ...] = (600.0, 660.0, 716.0, 800.0, 900.0, 1016.0)
    vs_mps: tuple[float, ...] = tuple(float(v) for v in np.arange(-3.0, 3.01, 0.5))


def loading_for_mass(mass_kg: float) -> tuple[float, float]:
    """(fuel_kg, payload_kg) giving `mass_kg`: nominal payload while fuel allows, then less."""
    payload = min(NOMINAL_PAYLOAD_KG, mass_kg - EMPTY_MASS_KG - MIN_FUEL_KG)
    if payload < 0:
        raise ValueError(f"mass {mass_kg} kg is below empty mass + minimum fuel")
    return mass_kg - EMPTY_MASS_KG - payload, payload


def model_hash(model: str = "male", root: Path = PROJECT_ROOT) -> str:
    """SHA-256 over the model's XML files, in a stable order."""
    folder = root / "aircraft" / model
    digest = hashlib.sha256()
    for path in sorted(folder.rglob("*.xml")):
        digest.update(path.relative_to(folder).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def trim_at_mass(ac: Aircraft, *, tas_mps: float, alt_m: float, mass_kg: float,
                 vs_mps: float | None = 0.0, throttle: float | None = None) -> TrimPoint:
    """Trim at a total mass (fuel and payload split by `loading_for_mass`)."""
    fuel, payload = loading_for_mass(mass_kg)
    return trim(ac, tas_mps=tas_mps, alt_m=alt_m, fuel_kg=fuel, payload_kg=payload,
                vs_mps=vs_mps, throttle=throttle)


def _bisect_speed(feasible: Callable[[float], bool], lo: float, hi: float, tol: float) -> float:
    """Boundary between feasible(lo) != feasible(hi), to `tol` m/s."""
    f_lo = feasible(lo)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if feasible(mid) == f_lo:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def stall_speed_mps(ac: Aircraft, alt_m: float, mass_kg: float) -> float:
    """Lowest TAS with a level trim at alpha below the stall (bisection, 0.05 m/s)."""
    def ok(v: float) -> bool:
        try:
            trim_at_mass(ac, tas_mps=v, alt_m=alt_m, mass_kg=mass_kg)
            return True
        except TrimFailure as exc:
            return "alpha would exceed" not in str(exc)
    return _bisect_speed(ok, 15.0, 60.0, 0.05)


def max_level_speed_mps(ac: Aircraft, alt_m: float, mass_kg: float, v_low: float) -> float:
    """Highest TAS with a level trim at or below max continuous power (0.05 m/s); NaN if none."""
    def ok(v: float) -> bool:
        try:
            trim_at_mass(ac, tas_mps=v, alt_m=alt_m, mass_kg=mass_kg)
            return True
        except TrimFailure:
            return False
    if not ok(v_low):
        return math.nan
    return _bisect_speed(ok, v_low, 90.0, 0.05)


STEADY_COLUMNS = ("kind", "tas_mps", "alt_m", "mass_kg", "vs_mps", "status", "throttle",
                  "alpha_deg", "elevator_norm", "blade_deg", "engine_rpm", "fuel_flow_kg_h",
                  "thrust_n", "shaft_power_kw")
ENVELOPE_COLUMNS = ("alt_m", "mass_kg", "stall_tas_mps", "min_tas_mps", "max_level_tas_mps")


def _row(kind: str, tas: float, alt: float, mass: float, vs: float | None,
         result: TrimPoint | TrimFailure) -> dict[str, str]:
    if isinstance(result, TrimFailure):
        reason = str(result).split(": ", 1)[-1]
        values = {c: "nan" for c in STEADY_COLUMNS}
        values.update(kind=kind, tas_mps=f"{tas:.3f}", alt_m=f"{alt:.1f}", mass_kg=f"{mass:.1f}",
                      vs_mps="nan" if vs is None else f"{vs:.3f}", status=reason)
        return values
    p = result
    return {
        "kind": kind, "tas_mps": f"{tas:.3f}", "alt_m": f"{alt:.1f}", "mass_kg": f"{mass:.1f}",
        "vs_mps": f"{p.vs_mps:.5f}", "status": "ok", "throttle": f"{p.throttle:.6f}",
        "alpha_deg": f"{math.degrees(p.alpha_rad):.5f}", "elevator_norm": f"{p.elevator_norm:.6f}",
        "blade_deg": f"{p.blade_deg:.5f}", "engine_rpm": f"{p.engine_rpm:.2f}",
        "fuel_flow_kg_h": f"{p.fuel_flow_kg_s * 3600:.6f}", "thrust_n": f"{p.thrust_n:.3f}",
        "shaft_power_kw": f"{p.shaft_power_w / 1000:.5f}",
    }


def _trim_altitude(model: str, grid: Grid, alt: float) -> tuple[list[dict], list[dict]]:
    """Every table row and envelope row of one altitude (one worker's share)."""
    ac = Aircraft(model)
    rows = []
    for mass in grid.mass_kg:
        for tas in grid.tas_mps:
            for vs in grid.vs_mps:
                try:
                    res: TrimPoint | TrimFailure = trim_at_mass(
                        ac, tas_mps=tas, alt_m=alt, mass_kg=mass, vs_mps=vs)
                except TrimFailure as exc:
                    res = exc
                rows.append(_row("steady", tas, alt, mass, vs, res))
            try:
                res = trim_at_mass(ac, tas_mps=tas, alt_m=alt, mass_kg=mass, vs_mps=None,
                                   throttle=0.98)
            except TrimFailure as exc:
                res = exc
            rows.append(_row("full_throttle", tas, alt, mass, None, res))
    envelope = []
    for mass in grid.mass_kg:
        v_stall = stall_speed_mps(ac, alt, mass)
        v_min = STALL_MARGIN * v_stall
        v_max = max_level_speed_mps(ac, alt, mass, v_min)
        envelope.append({"alt_m": f"{alt:.1f}", "mass_kg": f"{mass:.1f}",
                         "stall_tas_mps": f"{v_stall:.3f}", "min_tas_mps": f"{v_min:.3f}",
                         "max_level_tas_mps": f"{v_max:.3f}"})
    return rows, envelope


def calibrate(out_dir: Path | None = None, *, model: str = "male", grid: Grid | None = None,
              jobs: int = 1, progress: Callable[[str], None] | None = None) -> tuple[Path, Path]:
    """Trim the model over `grid` (altitudes spread over `jobs` processes) and write
    performance.csv and envelope.csv; returns their paths. Output order is fixed."""
    from concurrent.futures import ProcessPoolExecutor

    grid = grid or Grid()
    out_dir = Path(out_dir) if out_dir else PROJECT_ROOT / "aircraft" / model
    say = progress or (lambda _msg: None)
    rows: list[dict] = []
    envelope: list[dict] = []
    with ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [pool.submit(_trim_altitude, model, grid, alt) for alt in grid.alt_m]
        for alt, fut in zip(grid.alt_m, futures, strict=True):
            alt_rows, alt_env = fut.result()
            rows.extend(alt_rows)
            envelope.extend(alt_env)
            say(f"altitude {alt:.0f} m: {sum(r['status'] == 'ok' for r in alt_rows)} trims")
    header = _header(model)
    perf_path = out_dir / "performance.csv"
    env_path = out_dir / "envelope.csv"
    _write(perf_path, header, STEADY_COLUMNS, rows)
    _write(env_path, header, ENVELOPE_COLUMNS, envelope)
    return perf_path, env_path


def _header(model: str) -> list[str]:
    import jsbsim

    return [
        "# generated by `bench calibrate`: do not edit by hand",
        f"# format_version={FORMAT_VERSION}",
        f"# model={model}",
        f"# model_sha256={model_hash(model)}",
        f"# jsbsim={jsbsim.__version__}",
        "# units: SI except fuel_flow_kg_h (kg/h), shaft_power_kw (kW), angles in deg",
    ]


def _write(path: Path, header: list[str], columns: tuple[str, ...], rows: list[dict]) -> None:
    with path.open("w", newline="") as fh:
        for line in header:
            fh.write(line + "\n")
        writer = csv.DictWriter(fh, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
