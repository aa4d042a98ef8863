"""Accuracy of the performance table over the whole envelope: random points (altitude
0-8,000 m, mass 600-1,016 kg, climb rate +-3 m/s, TAS inside the band) re-trimmed in JSBSim
and compared with the table's fuel flow.

    python -m bench.benchmarks.table_accuracy [--points 80] [--seed 1]
"""

from __future__ import annotations

import argparse

import numpy as np

from aircraft.calibrate import trim_at_mass
from aircraft.errors import TrimFailure
from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft


def measure(points: int, seed: int) -> dict[str, float]:
    """RMS and maximum relative fuel-flow error, and the worst point."""
    table, ac = PerformanceTable(), Aircraft()
    rng = np.random.default_rng(seed)
    errors, where = [], []
    for _ in range(points):
        alt, mass, vs = rng.uniform(0, 8000), rng.uniform(600, 1016), rng.uniform(-3, 3)
        lo, hi = table.tas_limits_mps(alt, mass)
        tas = rng.uniform(lo, hi)
        try:
            p = trim_at_mass(ac, tas_mps=tas, alt_m=alt, mass_kg=mass, vs_mps=vs)
        except TrimFailure:
            continue  # outside what the aircraft can fly (e.g. a climb beyond full power)
        errors.append(float(table.fuel_flow_kg_s(tas, alt, mass, vs)) / p.fuel_flow_kg_s - 1)
        where.append((tas, alt, mass, vs, p.throttle))
    e = np.abs(errors)
    k = int(np.argmax(e))
    return {"points": len(e), "rms": float(np.sqrt(np.mean(e**2))), "max": float(e[k]),
            "worst_tas_alt_mass_vs_throttle": where[k]}


def main() -> None:
    """Print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=80)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    print(measure(args.points, args.seed))


if __name__ == "__main__":
    main()
