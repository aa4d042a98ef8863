"""Leg kinematics and fuel: wind triangle, duration ↔ airspeed, climb-then-level fuel (kg)."""

from __future__ import annotations

import numpy as np

from planner.performance import PerformanceModel, flows


def ground_speed_mps(
    tas_mps: np.ndarray, along_mps: np.ndarray, cross_mps: np.ndarray
) -> np.ndarray:
    """Ground speed (m/s) on a course with wind components along/across it (wind triangle)."""
    return along_mps + np.sqrt(np.maximum(tas_mps**2 - cross_mps**2, 0.0))


def tas_from_duration(
    ground_m: np.ndarray, duration_s: np.ndarray, along_mps: np.ndarray, cross_mps: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """True airspeed (m/s) that covers ground_m in duration_s, and d(tas)/d(duration) (m/s²)."""
    gs = ground_m / duration_s
    air_along = gs - along_mps
    tas = np.sqrt(air_along**2 + cross_mps**2)
    dtas_dt = -(air_along / tas) * gs / duration_s
    return tas, dtas_dt


def leg_fuel_kg(
    perf: PerformanceModel,
    duration_s: np.ndarray,
    tas_mps: np.ndarray,
    dtas_dt: np.ndarray,
    *,
    climb_s: np.ndarray,
    vs_mps: np.ndarray,
    alt_climb_m: np.ndarray,
    alt_level_m: np.ndarray,
    mass_kg: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Fuel per leg (kg) with frozen mass and climb time, and its derivative w.r.t. duration (kg/s).

    Vertical profile: climb/descent at vs_mps for climb_s at the leg's TAS, then level flight.
    """
    ffc = flows(perf, tas_mps, alt_climb_m, mass_kg, vs_mps)
    ffl = flows(perf, tas_mps, alt_level_m, mass_kg, np.zeros_like(vs_mps))
    sc = flows(perf, tas_mps, alt_climb_m, mass_kg, vs_mps, slope=True)
    sl = flows(perf, tas_mps, alt_level_m, mass_kg, np.zeros_like(vs_mps), slope=True)
    level_s = duration_s - climb_s
    fuel = ffc * climb_s + ffl * level_s
    dfuel = (sc * climb_s + sl * level_s) * dtas_dt + ffl
    return fuel, dfuel
