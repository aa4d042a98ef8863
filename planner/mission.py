"""Mission graph G(N, A, W): typed nodes, partition with disjunctive subsets, objectives, zones."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from planner.flight_path import turn_radius_m
from planner.geometry import course_unit, flown_detour, leg_zone_fractions


class NodeType(Enum):
    """Waypoint types of the paper; IW is the start of a replan (a position, not a waypoint)."""

    TOW = "TOW"
    ENU = "ENU"
    EXU = "EXU"
    ENO = "ENO"
    EXO = "EXO"
    TW = "TW"
    LW = "LW"
    IW = "IW"


@dataclass(frozen=True)
class Node:
    """A waypoint: local ENU position (m) and arrival time window (s, mission clock)."""

    id: str
    type: NodeType
    pos_m: tuple[float, float, float]
    window_s: tuple[float, float] = (-math.inf, math.inf)
    in_station_range: bool = False  # an EXO in ground-station range transmits on arrival

    def __post_init__(self) -> None:
        if len(self.pos_m) != 3 or not all(math.isfinite(x) for x in self.pos_m):
            raise ValueError(f"node {self.id}: pos_m must be 3 finite metres, got {self.pos_m}")
        lo, hi = self.window_s
        if not lo <= hi:
            raise ValueError(f"node {self.id}: window_s {self.window_s} has start after end")


@dataclass(frozen=True)
class Subset:
    """A member W_i of the partition; disjunctive subsets are entered and left at most once."""

    id: str
    node_ids: tuple[str, ...]
    disjunctive: bool
    successors: tuple[str, ...]

    def __post_init__(self) -> None:
        if not self.node_ids:
            raise ValueError(f"subset {self.id}: no nodes")


@dataclass(frozen=True)
class Objective:
    """Observation of an area: leg ENO (entry subset) → EXO (exit subset) inside window_s."""

    id: str
    profit: float
    entry_subset: str
    exit_subset: str
    window_s: tuple[float, float] = (-math.inf, math.inf)

    def __post_init__(self) -> None:
        if not self.profit >= 0:
            raise ValueError(f"objective {self.id}: profit must be >= 0, got {self.profit}")
        if not self.window_s[0] <= self.window_s[1]:
            raise ValueError(f"objective {self.id}: window_s {self.window_s} is empty")


@dataclass(frozen=True)
class DangerZone:
    """Half-ball on the ground: centre (m, up = ground height), radius (m), kill rate λ (1/s)."""

    id: str
    centre_m: tuple[float, float, float]
    radius_m: float
    kill_rate_per_s: float

    def __post_init__(self) -> None:
        if not self.radius_m > 0:
            raise ValueError(f"zone {self.id}: radius_m must be > 0, got {self.radius_m}")
        if not self.kill_rate_per_s >= 0:
            raise ValueError(f"zone {self.id}: kill_rate_per_s must be >= 0")


@dataclass(frozen=True)
class Costs:
    """Criterion weights: system price, fuel cost per kg, time cost per s (same money unit)."""

    price: float = 1.0e6
    fuel_per_kg: float = 10.0
    time_per_s: float = 1.0

    def __post_init__(self) -> None:
        if min(self.price, self.fuel_per_kg, self.time_per_s) < 0:
            raise ValueError(f"costs must be >= 0, got {self}")


@dataclass(frozen=True)
class ArcTable:
    """Precomputed geometry of every arc i→j (arrays indexed by node index; zones on last axis)."""

    exists: np.ndarray  # (N, N) bool
    ground_m: np.ndarray  # horizontal length
    dz_m: np.ndarray  # altitude change (up positive)
    course: np.ndarray  # (N, N, 2) horizontal unit vector (east, north)
    zone_frac: np.ndarray  # (N, N, K) fraction of the leg inside each zone
    bypass_ground_m: np.ndarray  # ground length with every fully crossed zone bypassed (nan: none)
    bypass_zone_frac: np.ndarray  # (N, N, K) danger fractions left on the bypass variant
    # the bypass variant's first and last segments (flown detours; else the arc's own course
    # and length): where the fly-by turns at its ends join it
    bypass_u_start: np.ndarray | None = None  # (N, N, 2)
    bypass_d_start_m: np.ndarray | None = None
    bypass_u_end: np.ndarray | None = None
    bypass_d_end_m: np.ndarray | None = None


class PrecomputationTimeout(RuntimeError):
    """The arc table could not be built before the deadline: `rows_done` of `rows` source nodes
    done in `elapsed_s`."""

    def __init__(self, rows_done: int, rows: int, elapsed_s: float):
        super().__init__(f"arc table: {rows_done} of {rows} source nodes in {elapsed_s:.3g} s")
        self.rows_done, self.rows, self.elapsed_s = rows_done, rows, elapsed_s


def _arc_table(nodes, zones, succ_nodes, deadline: float | None = None, *,
               flown_turn_radius_m: float | None = None) -> ArcTable:
    n, k = len(nodes), len(zones)
    pos = np.array([nd.pos_m for nd in nodes], dtype=float)
    exists = np.zeros((n, n), dtype=bool)
    for i, js in enumerate(succ_nodes):
        exists[i, list(js)] = True
    np.fill_diagonal(exists, False)
    ground = np.linalg.norm(pos[None, :, :2] - pos[:, None, :2], axis=2)
    exists &= ground > 0.0
    dz = pos[None, :, 2] - pos[:, None, 2]
    course = np.zeros((n, n, 2))
    frac = np.zeros((n, n, k))
    by_ground = np.full((n, n), np.nan)
    by_frac = np.zeros((n, n, k))
    t_start, row = time.perf_counter(), -1
    for i, j in zip(*np.nonzero(exists), strict=True):
        if deadline is not None and i != row:
            row = i
            if time.perf_counter() > deadline:
                raise PrecomputationTimeout(int(i), n, time.perf_counter() - t_start)
        course[i, j] = course_unit(pos[i], pos[j])
        frac[i, j], by_ground[i, j], by_frac[i, j] = leg_zone_fractions(
            pos[i], pos[j], ground[i, j], zones)
    u_start, u_end = course.copy(), course.copy()
    d_start, d_end = ground.copy(), ground.copy()
    if flown_turn_radius_m is not None:  # price the detour guidance flies
        for i, j in zip(*np.nonzero(exists), strict=True):
            det = flown_detour(pos[i], pos[j], zones, flown_turn_radius_m)
            if det is None:
                by_ground[i, j], by_frac[i, j] = math.nan, frac[i, j]
                continue
            by_ground[i, j] = det.ground_m
            by_frac[i, j] = np.where(det.detoured, 0.0, frac[i, j]) * ground[i, j] / det.ground_m
            u_start[i, j], d_start[i, j] = det.u_start, det.d_start_m
            u_end[i, j], d_end[i, j] = det.u_end, det.d_end_m
    return ArcTable(exists, ground, dz, course, frac, by_ground, by_frac, u_start, d_start,
                    u_end, d_end)


@dataclass(frozen=True)
class Mission:
    """The planning problem's data; derived index maps and the arc table are built on creation."""

    nodes: tuple[Node, ...]
    subsets: tuple[Subset, ...]
    objectives: tuple[Objective, ...] = ()
    zones: tuple[DangerZone, ...] = ()
    wind_mps: tuple[float, float] = (0.0, 0.0)  # (east, north) air-mass velocity
    costs: Costs = field(default_factory=Costs)
    reserve_fuel_kg: float = 0.0
    #: Fly-by turns (`planner.flight_path`): flown at this bank (rad) at up to `turn_tas_mps`
    #: plus the wind; a bank of 0 prices sharp corners (legs as straight lines).
    turn_bank_rad: float = 0.0
    turn_tas_mps: float = 0.0
    #: the plan's speeds stay this fraction below the aircraft's maximum level speed: power in
    #: hand to accelerate onto a faster leg and to hold the speed in gusts
    speed_reserve_frac: float = 0.0
    #: method B prices the detour guidance flies (`planner.geometry.flown_detour`: a polygon
    #: round the zone's cross-section, fly-by turns at its vertices) instead of the paper's arc
    #: on the sphere
    flown_bypass: bool = False
    index: dict = field(init=False, repr=False, compare=False)
    subset_of: np.ndarray = field(init=False, repr=False, compare=False)
    succ_nodes: tuple = field(init=False, repr=False, compare=False)
    windows_s: np.ndarray = field(init=False, repr=False, compare=False)
    _arcs: ArcTable | None = field(init=False, repr=False, compare=False, default=None)
    #: what searches of this mission keep for the next ones, per kind and key
    #: (`planner.heuristics.kept_for_mission`): it lives and dies with the mission
    _search_tables: dict = field(init=False, repr=False, compare=False, default_factory=dict)

    def __post_init__(self) -> None:
        ids = [nd.id for nd in self.nodes]
        if len(set(ids)) != len(ids):
            raise ValueError("node ids must be unique")
        index = {nid: i for i, nid in enumerate(ids)}
        sub_ids = [s.id for s in self.subsets]
        if len(set(sub_ids)) != len(sub_ids):
            raise ValueError("subset ids must be unique")
        sub_index = {sid: i for i, sid in enumerate(sub_ids)}
        subset_of = np.full(len(ids), -1)
        for si, s in enumerate(self.subsets):
            for nid in s.node_ids:
                if nid not in index:
                    raise ValueError(f"subset {s.id}: unknown node {nid!r}")
                if subset_of[index[nid]] >= 0:
                    raise ValueError(f"node {nid} is in two subsets: W must be a partition")
                subset_of[index[nid]] = si
            for t in s.successors:
                if t not in sub_index:
                    raise ValueError(f"subset {s.id}: unknown successor subset {t!r}")
        missing = [ids[i] for i in np.nonzero(subset_of < 0)[0]]
        if missing:
            raise ValueError(f"nodes in no subset (W must be a partition): {missing}")
        if not any(nd.type is NodeType.LW for nd in self.nodes):
            raise ValueError("mission has no landing waypoint (LW)")
        windows = np.array([nd.window_s for nd in self.nodes], dtype=float).reshape(-1, 2)
        for ob in self.objectives:
            for key, want in ((ob.entry_subset, NodeType.ENO), (ob.exit_subset, NodeType.EXO)):
                if key not in sub_index:
                    raise ValueError(f"objective {ob.id}: unknown subset {key!r}")
                for nid in self.subsets[sub_index[key]].node_ids:
                    if self.nodes[index[nid]].type is not want:
                        raise ValueError(f"objective {ob.id}: {nid} in {key} is not {want.value}")
                    i = index[nid]
                    windows[i, 0] = max(windows[i, 0], ob.window_s[0])
                    windows[i, 1] = min(windows[i, 1], ob.window_s[1])
            if ob.exit_subset not in self.subsets[sub_index[ob.entry_subset]].successors:
                raise ValueError(f"objective {ob.id}: exit subset is not a successor of entry")
        if self.reserve_fuel_kg < 0:
            raise ValueError("reserve_fuel_kg must be >= 0")
        if not 0.0 <= self.speed_reserve_frac < 0.5:
            raise ValueError(f"speed_reserve_frac {self.speed_reserve_frac} outside [0, 0.5)")
        if not (0.0 <= self.turn_bank_rad < math.pi / 2 and self.turn_tas_mps >= 0.0):
            raise ValueError(f"turn bank {self.turn_bank_rad} rad / TAS {self.turn_tas_mps} m/s "
                             "out of range")
        succ = []
        for i in range(len(ids)):
            s = self.subsets[subset_of[i]]
            js = [index[nid] for t in s.successors for nid in self.subsets[sub_index[t]].node_ids]
            succ.append(tuple(j for j in js if j != i))
        object.__setattr__(self, "index", index)
        object.__setattr__(self, "subset_of", subset_of)
        object.__setattr__(self, "succ_nodes", tuple(succ))
        object.__setattr__(self, "windows_s", windows)

    @property
    def turn_radius_m(self) -> float:
        """Radius of the fly-by turns (m): the turn TAS plus the wind speed, at the turn bank
        (0: no turns)."""
        if self.turn_bank_rad <= 0.0 or self.turn_tas_mps <= 0.0:
            return 0.0
        return turn_radius_m(self.turn_tas_mps + math.hypot(*self.wind_mps), self.turn_bank_rad)

    @property
    def arcs(self) -> ArcTable:
        """The arc table, built on first use (so that a search's budget counts its cost)."""
        return self.build_arcs()

    def build_arcs(self, deadline: float | None = None) -> ArcTable:
        """The arc table, built once; with a `deadline` (time.perf_counter() value) the build
        stops at the first source row begun after it and raises PrecomputationTimeout."""
        if self._arcs is None:
            table = _arc_table(self.nodes, self.zones, self.succ_nodes, deadline,
                               flown_turn_radius_m=(self.turn_radius_m if self.flown_bypass
                                                    else None))
            object.__setattr__(self, "_arcs", table)
        return self._arcs

    @property
    def n_arcs(self) -> int:
        """Number of arcs i→j allowed by the partition (before removing zero-length ones)."""
        return sum(len(js) for js in self.succ_nodes)

    @property
    def n_nodes(self) -> int:
        """Number of nodes |N|."""
        return len(self.nodes)

    def node(self, node_id: str) -> Node:
        """The node with this id."""
        return self.nodes[self.index[node_id]]

    def objective_of_leg(self, i: int, j: int) -> int:
        """Index of the objective observed by leg i→j (ENO→EXO of one area), or -1."""
        if self.nodes[i].type is not NodeType.ENO or self.nodes[j].type is not NodeType.EXO:
            return -1
        si, sj = self.subsets[self.subset_of[i]].id, self.subsets[self.subset_of[j]].id
        for k, ob in enumerate(self.objectives):
            if ob.entry_subset == si and ob.exit_subset == sj:
                return k
        return -1

    def transmits(self, j: int) -> bool:
        """Whether arriving at node j transmits pending observations (TW, or EXO in range)."""
        nd = self.nodes[j]
        return nd.type is NodeType.TW or (nd.type is NodeType.EXO and nd.in_station_range)
