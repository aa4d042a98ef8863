"""Mission changes that trigger a replan: threat, objective, window, wind, degraded aircraft,
and the fallback's mission (straight to a landing)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from planner.mission import DangerZone, Mission, Node, NodeType, Objective, Subset
from planner.performance import PerformanceModel, frozen_flows, select_rows, with_curvature


def add_threat(mission: Mission, zone: DangerZone) -> Mission:
    """The mission with one more danger zone (arc geometry recomputed)."""
    return dataclasses.replace(mission, zones=(*mission.zones, zone))


def set_wind(mission: Mission, wind_mps: tuple[float, float]) -> Mission:
    """The mission with a new constant wind (east, north) in m/s."""
    return dataclasses.replace(mission, wind_mps=(float(wind_mps[0]), float(wind_mps[1])))


def set_window(mission: Mission, node_id: str, window_s: tuple[float, float]) -> Mission:
    """The mission with a new arrival window (s) on one node."""
    nodes = tuple(dataclasses.replace(n, window_s=window_s) if n.id == node_id else n
                  for n in mission.nodes)
    return dataclasses.replace(mission, nodes=nodes)


def add_objective(
    mission: Mission,
    objective: Objective,
    *,
    entry: tuple[Node, ...],
    exit: tuple[Node, ...],
    reachable_from: tuple[str, ...],
    leads_to: tuple[str, ...],
) -> Mission:
    """The mission with a new objective area: its ENO/EXO subsets, linked into S(W)."""
    w_in = Subset(objective.entry_subset, tuple(n.id for n in entry), True,
                  (objective.exit_subset,))
    w_out = Subset(objective.exit_subset, tuple(n.id for n in exit), True, leads_to)
    subsets = tuple(dataclasses.replace(s, successors=(*s.successors, w_in.id))
                    if s.id in reachable_from else s for s in mission.subsets)
    return dataclasses.replace(mission, nodes=(*mission.nodes, *entry, *exit),
                               subsets=(*subsets, w_in, w_out),
                               objectives=(*mission.objectives, objective))


def landing_only(mission: Mission, start_node_id: str) -> Mission:
    """The mission in which the start node's subset leads to the subsets holding a landing
    waypoint (LW) and nowhere else: the fallback straight to a landing."""
    start = mission.subsets[mission.subset_of[mission.index[start_node_id]]]
    lw_subsets = tuple(s.id for s in mission.subsets
                       if any(mission.node(n).type is NodeType.LW for n in s.node_ids))
    subsets = tuple(dataclasses.replace(s, successors=lw_subsets) if s.id == start.id else s
                    for s in mission.subsets)
    return dataclasses.replace(mission, subsets=subsets)


@dataclass(frozen=True)
class DegradedPerformance:
    """A performance model after a failure: maximum speed and fuel flow scaled (e.g. 0.8, 1.2),
    plus a constant fuel loss (a leak, kg/s) that does not depend on the flight condition and
    flows while the mass is above `extra_flow_min_mass_kg` (a leaking tank that runs dry: its
    leak stops when the fuel on board has fallen to a known figure; 0, the default: never)."""

    base: PerformanceModel
    max_tas_factor: float = 1.0
    fuel_flow_factor: float = 1.0
    extra_flow_kg_s: float = 0.0
    extra_flow_min_mass_kg: float = 0.0

    def _extra_kg_s(self, mass_kg) -> np.ndarray | float:
        """The leak at `mass_kg` (kg/s)."""
        if self.extra_flow_min_mass_kg <= 0.0:
            return self.extra_flow_kg_s
        return np.where(np.asarray(mass_kg) > self.extra_flow_min_mass_kg,
                        self.extra_flow_kg_s, 0.0)

    @property
    def broadcasts_arguments(self) -> bool:
        """Same broadcasting ability as the base model."""
        return bool(getattr(self.base, "broadcasts_arguments", False))

    def tas_limits_mps(self, alt_m: float, mass_kg: float) -> tuple[float, float]:
        """Base band with its maximum scaled."""
        lo, hi = self.base.tas_limits_mps(alt_m, mass_kg)
        return lo, hi * self.max_tas_factor

    def fuel_flow_kg_s(self, tas_mps: ArrayLike, alt_m, mass_kg, vs_mps=0.0) -> np.ndarray:
        """Base fuel flow scaled, plus the leak (kg/s)."""
        return self.fuel_flow_factor * np.asarray(
            self.base.fuel_flow_kg_s(tas_mps, alt_m, mass_kg, vs_mps)) + self._extra_kg_s(mass_kg)

    def fuel_flow_slope(self, tas_mps: ArrayLike, alt_m, mass_kg, vs_mps=0.0) -> np.ndarray:
        """Base slope scaled (kg/s per m/s)."""
        return self.fuel_flow_factor * np.asarray(
            self.base.fuel_flow_slope(tas_mps, alt_m, mass_kg, vs_mps))

    def fuel_flow_and_slope(self, tas_mps: ArrayLike, alt_m, mass_kg, vs_mps=0.0):
        """Scaled flow (plus the leak) and slope in one call when the base model has it."""
        fn = getattr(self.base, "fuel_flow_and_slope", None)
        if fn is None:
            return (self.fuel_flow_kg_s(tas_mps, alt_m, mass_kg, vs_mps),
                    self.fuel_flow_slope(tas_mps, alt_m, mass_kg, vs_mps))
        ff, sl = fn(tas_mps, alt_m, mass_kg, vs_mps)
        return (self.fuel_flow_factor * np.asarray(ff) + self._extra_kg_s(mass_kg),
                self.fuel_flow_factor * np.asarray(sl))

    def frozen_flows(self, alt_m, mass_kg, vs_mps) -> _DegradedCurves:
        """The base model's curves of these phases (`planner.performance.frozen_flows`), flow
        and slope scaled, the leak at each phase's mass added to the flow."""
        mass = np.broadcast_to(np.asarray(mass_kg, dtype=float), np.shape(alt_m)).ravel()
        extra = np.broadcast_to(np.asarray(self._extra_kg_s(mass), dtype=float), mass.shape)
        return _DegradedCurves(frozen_flows(self.base, alt_m, mass_kg, vs_mps),
                               self.fuel_flow_factor, np.ascontiguousarray(extra))

    def climb_rate_mps(self, tas_mps: float, alt_m: float, mass_kg: float) -> float:
        """Base climb rate (m/s)."""
        return self.base.climb_rate_mps(tas_mps, alt_m, mass_kg)

    def climb_command_mps(self, rate_mps: float, tas_mps: float, alt_m: float,
                          mass_kg: float) -> float:
        """The base model's climb-rate limit that flies `rate_mps` (the rate itself if the
        base has no such rule)."""
        fn = getattr(self.base, "climb_command_mps", None)
        return rate_mps if fn is None else fn(rate_mps, tas_mps, alt_m, mass_kg)

    def descent_rate_mps(self, tas_mps: float, alt_m: float, mass_kg: float) -> float:
        """Base descent rate (m/s)."""
        return self.base.descent_rate_mps(tas_mps, alt_m, mass_kg)


class _DegradedCurves:
    """A base model's frozen flow curves scaled by the flow factor, plus a leak per phase."""

    def __init__(self, base, factor: float, extra_kg_s: np.ndarray):
        self._base, self._factor, self._extra = base, factor, extra_kg_s

    def __call__(self, tas_mps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(fuel flow kg/s, d flow/d TAS kg/s per m/s) per phase."""
        ff, sl = self._base(tas_mps)
        return self._factor * ff + self._extra, self._factor * sl

    def with_curvature(self, tas_mps: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Flow, slope and d² flow/d TAS² per phase (the base's, scaled)."""
        ff, sl, cv = with_curvature(self._base, tas_mps)
        return self._factor * ff + self._extra, self._factor * sl, self._factor * cv

    def kernel_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """The base curves' cubic pieces (`kernel_arrays`, for `planner.face_kernel`) scaled
        by the flow factor, the leak added to each row's flow; None when the base has none."""
        own = getattr(self._base, "kernel_arrays", None)
        base = own() if own is not None else None
        if base is None:
            return None
        knots, params, derivs = base
        scaled = self._factor * derivs
        scaled[:, 0, 0] += np.repeat(self._extra, derivs.shape[0] // len(self._extra))
        return knots, params, scaled

    def select(self, rows: np.ndarray) -> _DegradedCurves:
        """The curves of these phases only, in that order."""
        rows = np.asarray(rows, dtype=int)
        return _DegradedCurves(select_rows(self._base, rows), self._factor, self._extra[rows])
