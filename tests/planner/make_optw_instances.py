"""Write the OPTW instances of tests/planner/data/ (seeded; run once, files are committed).

Solomon-like: customers uniform in a 100 × 100 square around a central depot, service 10,
profits 1–40, start-of-service windows of random centre and width; the depot's closing time is
the route's time budget. Format: line 1 `k v N t`, line 2 `D Q`, then `i x y d S f a O C`.
Cordeau-like (`optw_pr*`, the `pr` family: travel times truncated to 2 decimals): customers in
an 80 × 80 square around the depot with 3-decimal coordinates, service 1–3, profits 1–25,
narrow windows, lines `i x y d S f a list… O C`. optw_pr12 is chosen so that its 1-decimal
optimum (65) is above its 2-decimal one (50): a solver on the wrong rule scores above the optimum.
`optw_optima.toml` holds the proven optima (exact subset DP, planner.optw_solver.exact_optw, at
each file's family truncation) of the instances small enough for it.
python tests/planner/make_optw_instances.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

HERE = Path(__file__).parent / "data"
# name: (customers, time budget, window width range, seed)
INSTANCES = {
    "optw_r10": (10, 160.0, (30.0, 90.0), 10),
    "optw_r14": (14, 200.0, (30.0, 120.0), 14),
    "optw_r30": (30, 230.0, (20.0, 120.0), 30),
    "optw_r100": (100, 230.0, (10.0, 100.0), 100),
    "optw_c100": (100, 1236.0, (60.0, 250.0), 101),
}

# name: (customers, time budget, window width range, seed)
CORDEAU_LIKE = {
    "optw_pr12": (12, 80.0, (2.0, 15.0), 14),
    "optw_pr48": (48, 200.0, (5.0, 40.0), 48),
}


def write_cordeau(name: str, n: int, budget: float, width: tuple[float, float],
                  seed: int) -> Path:
    rng = np.random.default_rng(seed)
    lines = [f"1 1 {n} 4", "0 0", f"0 0.000 0.000 0 0 0 0 0 {budget:.0f}"]
    xy = rng.uniform(-40.0, 40.0, size=(n, 2))
    for i in range(1, n + 1):
        x, y = xy[i - 1]
        direct = float(np.hypot(x, y))
        w = rng.uniform(*width)
        centre = rng.uniform(direct, max(direct + 1.0, budget - direct - 2.0))
        o, c = max(0.0, centre - w / 2), min(budget - direct - 2.0, centre + w / 2)
        c = max(c, o)
        a = int(rng.integers(1, 4))
        combos = " ".join(str(int(v)) for v in rng.integers(1, 16, size=a))
        lines.append(f"{i} {x:.3f} {y:.3f} {int(rng.integers(1, 4))} {int(rng.integers(1, 26))} "
                     f"1 {a} {combos} {o:.0f} {c:.0f}")
    path = HERE / f"{name}.txt"
    path.write_text("\n".join(lines) + "\n")
    return path


def write(name: str, n: int, budget: float, width: tuple[float, float], seed: int) -> Path:
    rng = np.random.default_rng(seed)
    lines = [f"1 {n} {n} 1", "0 0", f"0 50.0 50.0 0 0 0 0 0 {budget:.0f}"]
    xy = rng.uniform(0.0, 100.0, size=(n, 2))
    for i in range(1, n + 1):
        x, y = xy[i - 1]
        direct = float(np.hypot(x - 50.0, y - 50.0))
        w = rng.uniform(*width)
        centre = rng.uniform(direct, max(direct + 1.0, budget - direct - 10.0))
        o, c = max(0.0, centre - w / 2), min(budget - direct - 10.0, centre + w / 2)
        c = max(c, o)
        lines.append(f"{i} {x:.1f} {y:.1f} 10 {int(rng.integers(1, 41))} 0 0 {o:.0f} {c:.0f}")
    path = HERE / f"{name}.txt"
    path.write_text("\n".join(lines) + "\n")
    return path


if __name__ == "__main__":
    HERE.mkdir(exist_ok=True)
    for name, args in INSTANCES.items():
        print(write(name, *args))
    for name, args in CORDEAU_LIKE.items():
        print(write_cordeau(name, *args))
    import sys

    sys.path.insert(0, str(HERE.parents[2]))
    from planner.optw import read_optw
    from planner.optw_solver import exact_optw

    optima = ["# Proven optima (exact subset DP at the family's truncation), written by",
              "# tests/planner/make_optw_instances.py; instances of <= 14 customers only."]
    for f in sorted(HERE.glob("optw_*.txt")):
        inst = read_optw(f)
        if len(inst.profit) - 1 <= 14:
            optima.append(f"{inst.name} = {{ decimals = {inst.decimals}, "
                          f"optimum = {exact_optw(inst):g} }}")
    (HERE / "optw_optima.toml").write_text("\n".join(optima) + "\n")
