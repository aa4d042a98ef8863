"""The aircraft's performance card, computed from the model (trims) and the table."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from aircraft.calibrate import EMPTY_MASS_KG, NOMINAL_PAYLOAD_KG, loading_for_mass, trim_at_mass
from aircraft.errors import TrimFailure
from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft
from aircraft.units import MPS_PER_KT

MTOW_KG = EMPTY_MASS_KG + NOMINAL_PAYLOAD_KG + 300.0
CARD_ALT_M = 3000.0
CEILING_CLIMB_RATE_MPS = 0.5
MAX_CONTINUOUS_THROTTLE = 0.98
TAKE_OFF_THROTTLE = 1.0  # take-off boost, the 5-minute rating for take-off and initial climb


@dataclass(frozen=True)
class PerformanceCard:
    """Headline figures; speeds in kt (as published for the type), others in SI."""

    mass_kg: float
    stall_kt: float
    vmin_kt: float
    vmax_sl_kt: float
    vmax_3000m_kt: float
    v_endurance_kt: float
    fuel_flow_endurance_kg_h: float
    v_range_kt: float
    fuel_flow_range_kg_h: float
    endurance_h: float
    range_km: float
    ceiling_m: float
    climb_rate_sl_mps: float
    v_climb_sl_kt: float
    climb_rate_sl_mct_mps: float

    def as_dict(self) -> dict[str, float]:
        """Plain dictionary with rounded values (the `--json` output)."""
        return {k: round(v, 3) for k, v in asdict(self).items()}


def _best_climb(ac: Aircraft, alt_m: float, mass_kg: float, v_lo: float, v_hi: float,
                throttle: float = MAX_CONTINUOUS_THROTTLE) -> tuple[float, float]:
    """(best climb rate, its TAS) at `throttle`, by bounded scalar search over [v_lo, v_hi]."""
    def neg_climb(v: float) -> float:
        try:
            return -trim_at_mass(ac, tas_mps=v, alt_m=alt_m, mass_kg=mass_kg, vs_mps=None,
                                 throttle=throttle).vs_mps
        except TrimFailure:
            return 10.0
    res = minimize_scalar(neg_climb, bounds=(v_lo, v_hi), method="bounded",
                          options={"xatol": 0.05})
    return -float(res.fun), float(res.x)


def _ceiling(ac: Aircraft, table: PerformanceTable, mass_kg: float) -> float:
    """Altitude where the best climb rate at max continuous power falls to 0.5 m/s."""
    def excess(alt: float) -> float:
        lo, _ = table.tas_limits_mps(min(alt, 8000.0), mass_kg)
        rate, _ = _best_climb(ac, alt, mass_kg, lo, lo + 25.0)
        return rate - CEILING_CLIMB_RATE_MPS
    lo, hi = 0.0, 12000.0
    if excess(hi) > 0:
        return hi
    while hi - lo > 10.0:
        mid = 0.5 * (lo + hi)
        if excess(mid) > 0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _mission_at_speed_rule(table: PerformanceTable, speed_rule, fuel_kg: float,
                           alt_m: float) -> tuple[float, float]:
    """Integrate fuel burn at level flight, speed chosen by `speed_rule(mass)`, until the fuel
    is gone: (hours, km). One-minute steps; the mass falls as fuel burns."""
    mass = MTOW_KG
    fuel = fuel_kg
    t = dist = 0.0
    dt = 60.0
    while fuel > 0:
        v = speed_rule(mass)
        ff = float(table.fuel_flow_kg_s(v, alt_m, mass))
        step = min(dt, fuel / ff)
        fuel -= ff * step
        mass -= ff * step
        t += step
        dist += v * step
    return t / 3600.0, dist / 1000.0


def compute_card(
    ac: Aircraft | None = None, table: PerformanceTable | None = None
) -> PerformanceCard:
    """Card at MTOW (1,016 kg: empty 512 + payload 204 + fuel 300)."""
    ac = ac or Aircraft()
    table = table or PerformanceTable()
    mass = MTOW_KG
    fuel_kg, _ = loading_for_mass(mass)
    stall_sl = table.stall_speed_mps(0.0, mass)
    vmin_sl, vmax_sl = table.tas_limits_mps(0.0, mass)
    _, vmax_3000 = table.tas_limits_mps(CARD_ALT_M, mass)

    def endurance_speed(m: float) -> float:
        lo, hi = table.tas_limits_mps(CARD_ALT_M, m)
        grid = np.linspace(lo, hi, 200)
        return float(grid[np.argmin(table.fuel_flow_kg_s(grid, CARD_ALT_M, m))])

    def range_speed(m: float) -> float:
        lo, hi = table.tas_limits_mps(CARD_ALT_M, m)
        grid = np.linspace(lo, hi, 200)
        return float(grid[np.argmin(table.fuel_flow_kg_s(grid, CARD_ALT_M, m) / grid)])

    v_end = endurance_speed(mass)
    v_rng = range_speed(mass)
    endurance_h, _ = _mission_at_speed_rule(table, endurance_speed, fuel_kg, CARD_ALT_M)
    _, range_km = _mission_at_speed_rule(table, range_speed, fuel_kg, CARD_ALT_M)
    climb_sl, v_climb = _best_climb(ac, 0.0, mass, vmin_sl, vmax_sl, TAKE_OFF_THROTTLE)
    climb_sl_mct, _ = _best_climb(ac, 0.0, mass, vmin_sl, vmax_sl)
    ceiling = _ceiling(ac, table, mass)
    return PerformanceCard(
        mass_kg=mass,
        stall_kt=stall_sl / MPS_PER_KT,
        vmin_kt=vmin_sl / MPS_PER_KT,
        vmax_sl_kt=vmax_sl / MPS_PER_KT,
        vmax_3000m_kt=vmax_3000 / MPS_PER_KT,
        v_endurance_kt=v_end / MPS_PER_KT,
        fuel_flow_endurance_kg_h=float(table.fuel_flow_kg_s(v_end, CARD_ALT_M, mass)) * 3600,
        v_range_kt=v_rng / MPS_PER_KT,
        fuel_flow_range_kg_h=float(table.fuel_flow_kg_s(v_rng, CARD_ALT_M, mass)) * 3600,
        endurance_h=endurance_h,
        range_km=range_km,
        ceiling_m=ceiling,
        climb_rate_sl_mps=climb_sl,
        v_climb_sl_kt=v_climb / MPS_PER_KT,
        climb_rate_sl_mct_mps=climb_sl_mct,
    )


