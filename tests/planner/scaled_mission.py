"""Paper-like missions of any size for the budget tests and benchmarks: `areas` objective areas
with `per_area` entries and exits each, 3 ENUs, 2 TWs, 3 EXUs, 3 LWs and `zones` danger zones."""

from __future__ import annotations

import numpy as np

from planner.mission import Costs, DangerZone, Mission, Node, NodeType, Objective, Subset

KM = 1000.0
ALT_M = 3000.0


def scaled_mission(areas: int, per_area: int, zones: int, seed: int = 0) -> Mission:
    """A mission of 11 + 2·areas·per_area waypoints (areas on a ring 40–90 km east)."""
    rng = np.random.default_rng(seed)
    nodes = [Node("TOW", NodeType.TOW, (-30 * KM, 0.0, 500.0))]
    enu = [Node(f"ENU{i}", NodeType.ENU, (20 * KM, y * KM, ALT_M)) for i, y in
           enumerate((-15, 0, 15))]
    tw = [Node("TW1", NodeType.TW, (45 * KM, -5 * KM, ALT_M)),
          Node("TW2", NodeType.TW, (35 * KM, 5 * KM, ALT_M))]
    exu = [Node(f"EXU{i}", NodeType.EXU, (25 * KM, y * KM, ALT_M)) for i, y in
           enumerate((-25, 0, 25))]
    lw = [Node(f"LW{i}", NodeType.LW, (-40 * KM, y * KM, 400.0)) for i, y in
          enumerate((-20, 0, 20))]
    area_nodes = []
    for a in range(areas):
        ang = np.pi * (a + 0.5) / areas - np.pi / 2
        cx, cy = (65 * KM + 25 * KM * rng.random()) * np.cos(ang), 70 * KM * np.sin(ang)
        eno = [Node(f"ENO{a}_{i}", NodeType.ENO, (cx - 6 * KM, cy + (i - per_area / 2) * KM,
                                                  ALT_M)) for i in range(per_area)]
        exo = [Node(f"EXO{a}_{i}", NodeType.EXO, (cx + 6 * KM, cy + (i - per_area / 2) * KM,
                                                  ALT_M), in_station_range=a % 2 == 0)
               for i in range(per_area)]
        area_nodes.append((eno, exo))
    nodes += enu + tw + exu + lw + [n for e, x in area_nodes for n in (*e, *x)]
    ids = lambda ns: tuple(n.id for n in ns)  # noqa: E731
    enos = tuple(f"W_ENO{a}" for a in range(areas))
    subsets = [Subset("W_TOW", ("TOW",), True, ("W_ENU",)),
               Subset("W_ENU", ids(enu), False, (*enos, "W_TW", "W_EXU")),
               Subset("W_TW", ids(tw), False, (*enos, "W_EXU")),
               Subset("W_EXU", ids(exu), False, ("W_LW",)),
               Subset("W_LW", ids(lw), False, ())]
    objectives = []
    for a, (eno, exo) in enumerate(area_nodes):
        others = tuple(e for e in enos if e != f"W_ENO{a}")
        subsets += [Subset(f"W_ENO{a}", ids(eno), True, (f"W_EXO{a}",)),
                    Subset(f"W_EXO{a}", ids(exo), True, (*others, "W_TW", "W_EXU"))]
        objectives.append(Objective(f"O{a}", float(rng.uniform(1e4, 4e4)), f"W_ENO{a}",
                                    f"W_EXO{a}"))
    dz = tuple(DangerZone(f"DG{z}", (rng.uniform(0, 80) * KM, rng.uniform(-60, 60) * KM, 0.0),
                          rng.uniform(4, 10) * KM, float(rng.uniform(1e-5, 4e-5)))
               for z in range(zones))
    return Mission(tuple(nodes), tuple(subsets), tuple(objectives), dz, (0.0, 0.0),
                   Costs(price=1.0e6, fuel_per_kg=100.0, time_per_s=0.2), reserve_fuel_kg=20.0)
