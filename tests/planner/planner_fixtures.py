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


def random_small_mission(rng: np.random.Generator, *, n_objectives: int = 2, zones: int = 1,
                         windows: bool = False) -> Mission:
    """Random paper-like mission small enough for exhaustive enumeration."""
    km = 1000.0
    alt = 3000.0
    nodes = [Node("TOW", NodeType.TOW, (-40 * km, rng.uniform(-10, 10) * km, 2500.0))]
    subsets = []
    n_enu = int(rng.integers(1, 3))
    enu = [f"ENU{i}" for i in range(n_enu)]
    for i, nid in enumerate(enu):
        nodes.append(Node(nid, NodeType.ENU, (5 * km, (-15 + 30 * i) * km * (n_enu > 1), alt)))
    objectives = []
    obj_subsets = []
    need_tw = False
    for k in range(n_objectives):
        c = np.array([rng.uniform(25, 70), rng.uniform(-35, 35)]) * km
        eno = f"ENO{k}"
        nodes.append(Node(eno, NodeType.ENO, (c[0] - 5 * km, c[1], alt)))
        exos = []
        for e in range(int(rng.integers(1, 3))):
            in_range = bool(rng.random() < 0.6)
            need_tw |= not in_range
            exo = f"EXO{k}{e}"
            off = rng.uniform(-6, 6) * km
            nodes.append(Node(exo, NodeType.EXO, (c[0] + 5 * km, c[1] + off, alt),
                              in_station_range=in_range))
            exos.append(exo)
        win = (-math.inf, math.inf)
        if windows and rng.random() < 0.5:
            start = rng.uniform(1000, 3000)
            win = (start, start + rng.uniform(600, 3000))
        objectives.append(Objective(f"O{k}", float(rng.uniform(5e3, 5e4)), f"W_ENO{k}",
                                    f"W_EXO{k}", win))
        obj_subsets.append((f"W_ENO{k}", (eno,), f"W_EXO{k}", tuple(exos)))
    tw = []
    if need_tw or rng.random() < 0.3:
        tw = ["TW1"]
        nodes.append(Node("TW1", NodeType.TW, (rng.uniform(10, 40) * km,
                                                rng.uniform(-20, 20) * km, alt)))
    n_exu = int(rng.integers(1, 3))
    exu = [f"EXU{i}" for i in range(n_exu)]
    for i, nid in enumerate(exu):
        nodes.append(Node(nid, NodeType.EXU, (10 * km, (-25 + 50 * i) * km * (n_exu > 1), alt)))
    n_lw = int(rng.integers(1, 3))
    lw = [f"LW{i}" for i in range(n_lw)]
    for i, nid in enumerate(lw):
        nodes.append(Node(nid, NodeType.LW, (-45 * km, (-20 + 40 * i) * km * (n_lw > 1), 2500.0)))
    eno_ids = [o[0] for o in obj_subsets]
    rest = [*eno_ids, *(["W_TW"] if tw else []), "W_EXU"]
    subsets.append(Subset("W_TOW", ("TOW",), True, ("W_ENU",)))
    subsets.append(Subset("W_ENU", tuple(enu), False, tuple(rest)))
    for k, (wen, en, wex, ex) in enumerate(obj_subsets):
        subsets.append(Subset(wen, en, True, (wex,)))
        others = [e for i, e in enumerate(eno_ids) if i != k]
        subsets.append(Subset(wex, ex, True, (*others, *(["W_TW"] if tw else []), "W_EXU")))
    if tw:
        subsets.append(Subset("W_TW", tuple(tw), False, (*eno_ids, "W_EXU")))
    subsets.append(Subset("W_EXU", tuple(exu), False, ("W_LW",)))
    subsets.append(Subset("W_LW", tuple(lw), False, ()))
    zs = tuple(DangerZone(f"DG{z}", (rng.uniform(0, 60) * km, rng.uniform(-30, 30) * km, 0.0),
                          rng.uniform(5, 12) * km, float(rng.uniform(1e-5, 6e-5)))
               for z in range(zones))
    return Mission(tuple(nodes), tuple(subsets), tuple(objectives), zs, (0.0, 0.0),
                   Costs(price=1.0e6, fuel_per_kg=100.0, time_per_s=0.2), reserve_fuel_kg=20.0)


def paper_size_mission() -> Mission:
    """About the paper's size (Fig. 3): 2 objective areas with 3 entries/3 exits, 25 nodes."""
    km = 1000.0
    alt = 3000.0
    nodes = [Node("TOW", NodeType.TOW, (-30 * km, 0.0, 500.0))]
    enu = [Node(f"ENU{i}", NodeType.ENU, (20 * km, y * km, alt))
           for i, y in enumerate((-15, 0, 15))]
    a1 = [Node(f"ENO1{i}", NodeType.ENO, (48 * km, (18 + 4 * i) * km, alt)) for i in range(3)]
    x1 = [Node(f"EXO1{i}", NodeType.EXO, (62 * km, (16 + 6 * i) * km, alt), in_station_range=True)
          for i in range(3)]
    a2 = [Node(f"ENO2{i}", NodeType.ENO, (52 * km, (-30 + 4 * i) * km, alt)) for i in range(3)]
    x2 = [Node(f"EXO2{i}", NodeType.EXO, (68 * km, (-34 + 6 * i) * km, alt)) for i in range(3)]
    tw = [Node("TW1", NodeType.TW, (45 * km, -5 * km, alt)),
          Node("TW2", NodeType.TW, (35 * km, 5 * km, alt))]
    exu = [Node(f"EXU{i}", NodeType.EXU, (25 * km, y * km, alt))
           for i, y in enumerate((-25, 0, 25))]
    lw = [Node(f"LW{i}", NodeType.LW, (-40 * km, y * km, 400.0))
          for i, y in enumerate((-20, 0, 20))]
    nodes += enu + a1 + x1 + a2 + x2 + tw + exu + lw
    ids = lambda ns: tuple(n.id for n in ns)  # noqa: E731
    subsets = (
        Subset("W_TOW", ("TOW",), True, ("W_ENU",)),
        Subset("W_ENU", ids(enu), False, ("W_ENO1", "W_ENO2", "W_TW", "W_EXU")),
        Subset("W_ENO1", ids(a1), True, ("W_EXO1",)),
        Subset("W_EXO1", ids(x1), True, ("W_ENO2", "W_TW", "W_EXU")),
        Subset("W_ENO2", ids(a2), True, ("W_EXO2",)),
        Subset("W_EXO2", ids(x2), True, ("W_ENO1", "W_TW", "W_EXU")),
        Subset("W_TW", ids(tw), False, ("W_ENO1", "W_ENO2", "W_EXU")),
        Subset("W_EXU", ids(exu), False, ("W_LW",)),
        Subset("W_LW", ids(lw), False, ()),
    )
    objectives = (Objective("O1", 30_000.0, "W_ENO1", "W_EXO1"),
                  Objective("O2", 40_000.0, "W_ENO2", "W_EXO2"))
    zones = (DangerZone("DG1", (40 * km, 20 * km, 0.0), 8 * km, 2e-5),
             DangerZone("DG2", (40 * km, -20 * km, 0.0), 7 * km, 3e-5))
    return Mission(tuple(nodes), subsets, objectives, zones, (0.0, 0.0),
                   Costs(price=1.0e6, fuel_per_kg=100.0, time_per_s=0.2), reserve_fuel_kg=20.0)
