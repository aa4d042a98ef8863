"""Small missions for the planner tests (local ENU metres, mission clock seconds)."""

from __future__ import annotations

import math

import numpy as np

from planner.mission import Costs, DangerZone, Mission, Node, NodeType, Objective, Subset


def two_area_mission(
    *,
    zones: bool = True,
    wind_mps: tuple[float, float] = (0.0, 0.0),
    window2_s: tuple[float, float] = (-math.inf, math.inf),
    fuel_per_kg: float = 10.0,
) -> Mission:
    """A paper-like mission: TOW, two entries, two objective areas (O2 needs a TW), exits, LWs."""
    km = 1000.0
    alt = 3000.0
    nodes = (
        Node("TOW", NodeType.TOW, (-30 * km, 0.0, 500.0)),
        Node("ENU1", NodeType.ENU, (20 * km, 10 * km, alt)),
        Node("ENU2", NodeType.ENU, (20 * km, -10 * km, alt)),
        Node("ENO11", NodeType.ENO, (50 * km, 20 * km, alt)),
        Node("EXO11", NodeType.EXO, (60 * km, 30 * km, alt), in_station_range=True),
        Node("EXO12", NodeType.EXO, (62 * km, 15 * km, alt), in_station_range=True),
        Node("ENO21", NodeType.ENO, (55 * km, -25 * km, alt)),
        Node("EXO21", NodeType.EXO, (70 * km, -30 * km, alt)),
        Node("TW1", NodeType.TW, (45 * km, -5 * km, alt)),
        Node("EXU1", NodeType.EXU, (25 * km, 25 * km, alt)),
        Node("EXU2", NodeType.EXU, (25 * km, -25 * km, alt)),
        Node("LW1", NodeType.LW, (-40 * km, 20 * km, 400.0)),
        Node("LW2", NodeType.LW, (-40 * km, -20 * km, 400.0)),
    )
    subsets = (
        Subset("W_TOW", ("TOW",), True, ("W_ENU",)),
        Subset("W_ENU", ("ENU1", "ENU2"), False, ("W_ENO1", "W_ENO2", "W_TW", "W_EXU")),
        Subset("W_ENO1", ("ENO11",), True, ("W_EXO1",)),
        Subset("W_EXO1", ("EXO11", "EXO12"), True, ("W_ENO2", "W_TW", "W_EXU")),
        Subset("W_ENO2", ("ENO21",), True, ("W_EXO2",)),
        Subset("W_EXO2", ("EXO21",), True, ("W_ENO1", "W_TW", "W_EXU")),
        Subset("W_TW", ("TW1",), False, ("W_ENO1", "W_ENO2", "W_EXU")),
        Subset("W_EXU", ("EXU1", "EXU2"), False, ("W_LW",)),
        Subset("W_LW", ("LW1", "LW2"), False, ()),
    )
    objectives = (
        Objective("O1", 30_000.0, "W_ENO1", "W_EXO1"),
        Objective("O2", 40_000.0, "W_ENO2", "W_EXO2", window2_s),
    )
    dz = (
        DangerZone("DG1", (40 * km, 20 * km, 0.0), 8 * km, 2e-5),
        DangerZone("DG2", (40 * km, -20 * km, 0.0), 7 * km, 3e-5),
    ) if zones else ()
    return Mission(nodes, subsets, objectives, dz, wind_mps,
                   Costs(price=1.0e6, fuel_per_kg=fuel_per_kg, time_per_s=1.0),
                   reserve_fuel_kg=20.0)


def random_chain_mission(rng: np.random.Generator, *, n_legs: int, zones: int = 0,
                         windows: bool = False) -> Mission:
    """A single chain TOW → P1 → … → LW with random positions, altitudes, zones and windows."""
    pts = np.cumsum(rng.uniform([15e3, -10e3, 0], [40e3, 10e3, 0], size=(n_legs + 1, 3)), axis=0)
    pts[:, 2] = 2500.0 + np.cumsum(rng.choice([-500.0, 0.0, 500.0], size=n_legs + 1))
    names = ["TOW"] + [f"P{i}" for i in range(1, n_legs)] + ["LW"]
    types = [NodeType.TOW] + [NodeType.TW] * (n_legs - 1) + [NodeType.LW]
    t_mean = np.cumsum(np.linalg.norm(np.diff(pts[:, :2], axis=0), axis=1) / 45.0)
    nodes = []
    for k, (nm, tp) in enumerate(zip(names, types, strict=True)):
        win = (-math.inf, math.inf)
        if windows and k > 0 and rng.random() < 0.4:
            c = t_mean[k - 1]
            win = (c * rng.uniform(0.8, 1.05), c * rng.uniform(1.1, 1.4))
        nodes.append(Node(nm, tp, tuple(pts[k]), win))
    subsets = tuple(Subset(f"W{k}", (nm,), True, (f"W{k + 1}",) if k < n_legs else ())
                    for k, nm in enumerate(names))
    zs = []
    for z in range(zones):
        c = pts[rng.integers(1, n_legs + 1)] * 0.5 + pts[rng.integers(0, n_legs)] * 0.5
        zs.append(DangerZone(f"Z{z}", (c[0], c[1], 0.0), rng.uniform(5e3, 12e3),
                             rng.uniform(1e-5, 1e-4)))
    return Mission(tuple(nodes), subsets, (), tuple(zs), (0.0, 0.0),
                   Costs(price=1.0e6, fuel_per_kg=10.0, time_per_s=1.0))
