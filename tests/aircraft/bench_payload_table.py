"""Accuracy of the table of a payload: random points of the loadings a flight can have (mass
from empty + payload + 5 kg of fuel to full tanks or MTOW, altitude 0-8,000 m, TAS inside the
band, climb rate 0, the profile's climb or its descent) re-trimmed in JSBSim with that payload
and fuel, compared with `PerformanceTable(payload_kg=...)` and with the nominal table (what the
planner used before the table knew the payload).

    python tests/aircraft/bench_payload_table.py [--points 80] [--seed 1] [--payloads 0,60,150]
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from aircraft.errors import TrimFailure
from aircraft.loading import EMPTY_MASS_KG
from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft
from aircraft.trim import trim


def measure(payload_kg: float, points: int, seed: int, nominal: PerformanceTable,
            ac: Aircraft) -> dict:
    """RMS and maximum relative fuel-flow error of both tables, and the worst point."""
    table = PerformanceTable(payload_kg=payload_kg)
    rng = np.random.default_rng(seed)
    lo_mass = max(600.0, EMPTY_MASS_KG + payload_kg + 5.0)
    hi_mass = min(1016.0, EMPTY_MASS_KG + payload_kg + ac.fuel_capacity_kg)
    errors, old, where = [], [], []
    while len(errors) < points:
        alt, mass = rng.uniform(0.0, 8000.0), rng.uniform(lo_mass, hi_mass)
        lo, hi = table.tas_limits_mps(alt, mass)
        tas = rng.uniform(lo, hi)
        vs = float(rng.choice([0.0, table.climb_rate_mps(tas, alt, mass),
                               -table.descent_rate_mps(tas, alt, mass)]))
        try:
            p = trim(ac, tas_mps=tas, alt_m=alt, fuel_kg=mass - EMPTY_MASS_KG - payload_kg,
                     payload_kg=payload_kg, vs_mps=vs)
        except TrimFailure:
            continue
        errors.append(float(table.fuel_flow_kg_s(tas, alt, mass, vs)) / p.fuel_flow_kg_s - 1)
        old.append(float(nominal.fuel_flow_kg_s(tas, alt, mass, vs)) / p.fuel_flow_kg_s - 1)
        where.append((round(tas, 2), round(alt), round(mass, 1), round(vs, 2)))
    e, o = np.abs(errors), np.abs(old)
    k = int(np.argmax(e))
    return {"payload_kg": payload_kg, "points": len(e), "rms_pct": 100 * float(np.sqrt(np.mean(
        e**2))), "max_pct": 100 * float(e[k]), "worst_tas_alt_mass_vs": where[k],
        "nominal_table_rms_pct": 100 * float(np.sqrt(np.mean(o**2))),
        "nominal_table_max_pct": 100 * float(o.max())}


def main() -> None:
    """Print one JSON line per payload."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=80)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--payloads", default="0,60,150,204,250,330,400")
    args = parser.parse_args()
    nominal, ac = PerformanceTable(), Aircraft()
    for payload in (float(v) for v in args.payloads.split(",")):
        print(json.dumps(measure(payload, args.points, args.seed, nominal, ac)), flush=True)


if __name__ == "__main__":
    main()
