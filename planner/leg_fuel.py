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
    alt2_m: np.ndarray,
    mass2_kg: np.ndarray,
    vs2_mps: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Fuel per leg (kg) with frozen mass and climb time, and its derivative w.r.t. duration (kg/s).

    Vertical profile: climb/descent for climb_s at the leg's TAS, then level flight. The phase
    arrays (alt2_m, mass2_kg, vs2_mps) stack the climb phase of every leg, then the level phase.
    """
    n = len(duration_s)
    v2 = np.concatenate([tas_mps, tas_mps])
    both = getattr(perf, "fuel_flow_and_slope", None)
    if both is not None and getattr(perf, "broadcasts_arguments", False):
        ff, sl = both(v2, alt2_m, mass2_kg, vs2_mps)
    else:  # one model call per phase: skip the climb phases of level legs (weight 0)
        sel = np.concatenate([climb_s > 0, np.ones(n, dtype=bool)])
        ff, sl = np.zeros(2 * n), np.zeros(2 * n)
        ff[sel] = flows(perf, v2[sel], alt2_m[sel], mass2_kg[sel], vs2_mps[sel])
        sl[sel] = flows(perf, v2[sel], alt2_m[sel], mass2_kg[sel], vs2_mps[sel], slope=True)
    level_s = duration_s - climb_s
    fuel = ff[:n] * climb_s + ff[n:] * level_s
    dfuel = (sl[:n] * climb_s + sl[n:] * level_s) * dtas_dt + ff[n:]
    return fuel, dfuel
