"""Cost-to-go estimates h for H1–H4 and their per-mission tables (backward searches to the LWs)."""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from planner.mission import Mission, NodeType
from planner.performance import PerformanceModel
from planner.plan import PlanState


@dataclass(frozen=True)
class HeuristicTables:
    """Economy speed and cost per ground metre, and node tables of distances/exposures to an LW."""

    econ_tas_mps: float
    cost_per_m: float  # lower bound of (c_fuel·fuel + c_time·time) per ground metre
    dist_to_lw_m: np.ndarray  # shortest ground distance to any LW (backward Dijkstra)
    exposure_to_lw: np.ndarray  # smallest ∫λ dt to any LW at maximum ground speed
    dist_m: np.ndarray  # all-pairs shortest ground distance (Floyd-Warshall)
    can_transmit: np.ndarray  # (N,) bool: a transmitting node (TW, EXO in range) lies ahead


def _backward_dijkstra(n: int, weight: np.ndarray, exists: np.ndarray, targets: list[int]):
    dist = np.full(n, math.inf)
    heap = [(0.0, t) for t in targets]
    for t in targets:
        dist[t] = 0.0
    while heap:
        d, j = heapq.heappop(heap)
        if d > dist[j]:
            continue
        for i in np.nonzero(exists[:, j])[0]:
            nd = d + weight[i, j]
            if nd < dist[i]:
                dist[i] = nd
                heapq.heappush(heap, (nd, int(i)))
    return dist


def build_tables(
    mission: Mission, state: PlanState, perf: PerformanceModel, *, bypass: bool, grid: int = 200
) -> HeuristicTables:
    """Tables for one search (mission, start state and whether bypass arcs exist)."""
    alts = sorted({nd.pos_m[2] for nd in mission.nodes})
    m_dry = state.mass_kg - state.fuel_kg + mission.reserve_fuel_kg
    wind = float(np.hypot(*mission.wind_mps))
    c = mission.costs
    best, best_v, vmax_all = math.inf, math.nan, 0.0
    for alt in alts:
        vmin, vmax = perf.tas_limits_mps(alt, m_dry)
        vmax_heavy = perf.tas_limits_mps(alt, state.mass_kg)[1]
        vmax_all = max(vmax_all, vmax, vmax_heavy)
        if not vmax > vmin:
            continue
        v = np.linspace(vmin, vmax, grid)
        ff = np.asarray(perf.fuel_flow_kg_s(v, alt, m_dry), dtype=float)
        sink = perf.descent_rate_mps(float(v[0]), alt, m_dry)  # a descent burns least per metre
        ff = np.minimum(ff, np.asarray(perf.fuel_flow_kg_s(v, alt, m_dry, -sink), dtype=float))
        per_m = (c.fuel_per_kg * ff + c.time_per_s) / (v + wind)
        k = int(np.argmin(per_m))
        if per_m[k] < best:
            best, best_v = float(per_m[k]), float(v[k])
    cost_per_m = 0.99 * best if math.isfinite(best) else 0.0  # grid minimum, made a safe bound
    arcs = mission.arcs
    lam = np.array([z.kill_rate_per_s for z in mission.zones])
    ground = np.where(arcs.exists, arcs.ground_m, math.inf)
    expo = (arcs.zone_frac @ lam if len(lam) else np.zeros_like(ground)) * arcs.ground_m / (
        vmax_all + wind)
    if bypass:
        expo = np.where(np.isfinite(arcs.bypass_ground_m),
                        np.minimum(expo, (arcs.bypass_zone_frac @ lam if len(lam) else 0.0)
                                   * arcs.bypass_ground_m / (vmax_all + wind)), expo)
    lws = [i for i, nd in enumerate(mission.nodes) if nd.type is NodeType.LW]
    n = mission.n_nodes
    d_lw = _backward_dijkstra(n, ground, arcs.exists, lws)
    x_lw = _backward_dijkstra(n, expo, arcs.exists, lws)
    dist = ground.copy()
    np.fill_diagonal(dist, 0.0)
    for k in range(n):
        dist = np.minimum(dist, dist[:, k:k + 1] + dist[k:k + 1, :])
    tx = np.array([mission.transmits(j) for j in range(n)], dtype=bool)
    reach0 = tx | np.isfinite(np.where(tx[None, :], dist, math.inf)).any(axis=1)
    can_tx = (arcs.exists & reach0[None, :]).any(axis=1)
    return HeuristicTables(best_v, cost_per_m, d_lw, x_lw, dist, can_tx)


def estimate(
    which: int,
    mission: Mission,
    tables: HeuristicTables,
    *,
    node: int,
    available: tuple[int, ...],
    pending_profit: float,
    p_alive: float,
    p_alive_max: float,
    p_alive_min: float,
    visited: frozenset[int] = frozenset(),
) -> float:
    """h (money) from node: H1 −E, H2 −E·P_max, H3 relaxed constant-speed detours, H4 bound.

    Pending observations count only when a transmitting node still lies ahead (else they are
    lost), which keeps H1, H2 and H4 lower bounds and makes all four sharper.
    """
    if not tables.can_transmit[node]:
        pending_profit = 0.0
    e_profit = pending_profit + sum(mission.objectives[k].profit for k in available)
    if which == 0:
        return 0.0
    if which == 1:
        return -e_profit
    if which == 2:
        return -e_profit * p_alive_max
    kappa = tables.cost_per_m
    base = kappa * float(tables.dist_to_lw_m[node])
    if which == 4:
        loss = mission.costs.price * p_alive_min * (1.0 - math.exp(-tables.exposure_to_lw[node]))
        return -_h4_gain(mission, tables, node, available, pending_profit, p_alive_max,
                         visited) + base + loss
    # H3: each remaining objective is worth p·P_alive minus the constant-speed cost of its detour
    d = tables.dist_m
    tw = [i for i in range(mission.n_nodes)  # transmitting nodes; paths are node-simple
          if mission.transmits(i) and i not in visited]
    gain = pending_profit * p_alive
    for k in available:
        ob = mission.objectives[k]
        enos = [mission.index[x] for x in mission.subsets[_sub(mission, ob.entry_subset)].node_ids]
        exos = [mission.index[x] for x in mission.subsets[_sub(mission, ob.exit_subset)].node_ids]
        best = math.inf
        for a in enos:
            for b in exos:
                tail = tables.dist_to_lw_m[b]
                if not mission.nodes[b].in_station_range and tw:
                    tail = min(d[b, t] + tables.dist_to_lw_m[t] for t in tw)
                best = min(best, d[node, a] + d[a, b] + tail)
        detour = best - tables.dist_to_lw_m[node]
        cost = kappa * detour
        if not math.isfinite(cost):  # no speed band (or no route): bound the gain by the profit
            cost = 0.0
        gain += max(0.0, ob.profit * p_alive - cost)
    return -gain + base


def _h4_gain(mission: Mission, tables: HeuristicTables, node: int, available: tuple[int, ...],
             pending_profit: float, p_max: float, visited: frozenset[int]) -> float:
    """Upper bound of the profit still to be earned net of the detours it needs (money).

    A route collecting a set S of objectives flies at least the largest of their shortest
    detours (ENO → EXO → [a transmitting node not yet visited: TW or EXO in range] → LW,
    against the shortest way to an LW), so the gain is at most
    max_S (Σ_S profit·P_max − κ·max_S detour): with objectives sorted by detour, S is a prefix.
    """
    d, kappa = tables.dist_m, tables.cost_per_m
    tw = [i for i in range(mission.n_nodes) if mission.transmits(i) and i not in visited]
    here = float(tables.dist_to_lw_m[node])
    items = []
    for k in available:
        ob = mission.objectives[k]
        enos = [mission.index[x] for x in mission.subsets[_sub(mission, ob.entry_subset)].node_ids]
        exos = [mission.index[x] for x in mission.subsets[_sub(mission, ob.exit_subset)].node_ids]
        best = math.inf
        for b in exos:
            tail = tables.dist_to_lw_m[b]
            if not mission.nodes[b].in_station_range:
                tail = min((d[b, t] + tables.dist_to_lw_m[t] for t in tw), default=math.inf)
            for a in enos:
                best = min(best, d[node, a] + mission.arcs.ground_m[a, b] + tail
                           if mission.arcs.exists[a, b] else math.inf)
        if math.isfinite(best):
            items.append((max(best - here, 0.0), ob.profit * p_max))
    items.sort()
    gain, total = 0.0, 0.0
    for detour, value in items:
        total += value
        gain = max(gain, total - kappa * detour)
    return gain + pending_profit * p_max


def _sub(mission: Mission, subset_id: str) -> int:
    for i, s in enumerate(mission.subsets):
        if s.id == subset_id:
            return i
    raise KeyError(subset_id)
