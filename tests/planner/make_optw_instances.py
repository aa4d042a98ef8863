"""Write the OPTW instances of tests/planner/data/ (seeded; run once, files are committed).

Solomon-like: customers uniform in a 100 × 100 square around a central depot, service 10,
profits 1–40, start-of-service windows of random centre and width; the depot's closing time is
the route's time budget. Format: line 1 `k v N t`, line 2 `D Q`, then `i x y d S f a O C`.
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
