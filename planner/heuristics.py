"""Cost-to-go estimates h for H1–H4, the admissible route bound of the pruning rules, and their
per-mission tables (backward searches to the LWs, all-pairs distances, fly-by turn cuts).

The route bound b (`RouteBound.bound`) is the one the default E1/E2 rules prune on; H3 is the
same relaxed route problem (per-arc least costs, no danger) valued at the current survival: a
guide, not a bound, as the paper says of H3. The paper's H3 (`h3_paper`, each objective's
detour priced alone and summed) is kept for the '-paper' rules.
"""

from __future__ import annotations

import functools
import heapq
import math
from dataclasses import dataclass, field

import numpy as np

from planner.mission import Mission, NodeType
from planner.performance import (
    PerformanceModel,
    climb_rates_many,
    flow_rows,
    profile_rate_mps,
    tas_limits_many,
)
from planner.plan import PlanState

#: Share of the grid minimum of the cost per metre kept as the bound κ: the grid of 200 TAS
#: values misses the true minimum of a smooth convex-like curve by far less than 1 %.
KAPPA_SAFETY = 0.99


@dataclass(frozen=True)
class HeuristicTables:
    """Economy speed and cost per ground metre, and node tables of distances/exposures to an LW.

    The `lb_*` tables are the route bound's: arc lengths less the largest fly-by turn cut at
    either end (a lower bound of any flown leg), shortest paths over them, and exposures to an
    LW counted on level arcs only (climb-first profiles change a sloping leg's exposure)."""

    econ_tas_mps: float
    cost_per_m: float  # lower bound of (c_fuel·fuel + c_time·time) per ground metre
    dist_to_lw_m: np.ndarray  # shortest ground distance to any LW (backward Dijkstra)
    exposure_to_lw: np.ndarray  # smallest ∫λ dt to any LW at maximum ground speed
    dist_m: np.ndarray  # all-pairs shortest ground distance (Floyd-Warshall)
    can_transmit: np.ndarray  # (N,) bool: a transmitting node (TW, EXO in range) lies ahead
    econ_cost_per_m: float = 0.0  # cost per metre at the economy TAS (H3's relaxed problem)
    fast_gs_mps: float = math.inf  # upper bound of any ground speed (top TAS + wind speed)
    slow_gs_mps: float = 1.0  # lower bound of any ground speed (lowest TAS − wind, ≥ 1 m/s)
    marginal_cost_per_m: float = 0.0  # upper bound of d(g)/d(length) of a leg (money/m)
    cut_end_m: np.ndarray | None = None  # (N, N) largest turn cut of arc i→j at j
    lb_ground_m: np.ndarray | None = None  # (N, N) arc-length lower bounds (inf: no arc)
    lb_dist_m: np.ndarray | None = None  # (N, N) shortest paths over arc-length lower bounds
    lb_dist_to_lw_m: np.ndarray | None = None
    lb_exposure_to_lw: np.ndarray | None = None
    transmitters: tuple[int, ...] = ()
    arc_cost: np.ndarray | None = None  # (N, N) C of `arc_cost_bounds`, both largest cuts off
    line: LineGraph | None = None  # None above LINE_GRAPH_MAX_ARCS arcs
    #: the line graph with each arc's least danger loss added (`DANGER_X_MAX`): valid for a
    #: node whose survival is at least `danger_p_floor`, for routes of exposure ≤ DANGER_X_MAX
    line_danger: LineGraph | None = None
    danger_p_floor: float = 1.0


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


def _floyd(weight: np.ndarray) -> np.ndarray:
    dist = weight.copy()
    np.fill_diagonal(dist, 0.0)
    for k in range(len(dist)):
        np.minimum(dist, dist[:, k:k + 1] + dist[k:k + 1, :], out=dist)
    return dist


def turn_cuts_m(mission: Mission, *, bypass: bool) -> tuple[np.ndarray, np.ndarray, dict]:
    """(cut_start, cut_end, pairs): cut_start and cut_end (N, N) the largest shortening a
    fly-by turn at i (start) or at j (end) can make to arc i→j, over every arc before or after
    it (m; 0 without turns); pairs[j] = (incoming tails, outgoing heads, shortening of each
    pair i→j→k, the largest over the bypass variants; 0 for k = i, never flown).

    A turn of course change θ at radius R shortens both adjacent legs by R(tan(θ/2) − θ/2), R
    reduced where a lead would exceed `LEAD_FRACTION_MAX` of a leg (`planner.flight_path`):
    the same rule, evaluated on every pair of arcs through the node (and their bypass ends)."""
    from planner.flight_path import LEAD_FRACTION_MAX, STRAIGHT_THROUGH_RAD

    arcs = mission.arcs
    n = mission.n_nodes
    cut_start, cut_end = np.zeros((n, n)), np.zeros((n, n))
    pairs: dict = {}
    radius = mission.turn_radius_m
    if radius <= 0.0:
        return cut_start, cut_end, pairs
    exists = arcs.exists
    for j in range(n):
        ins, outs = np.nonzero(exists[:, j])[0], np.nonzero(exists[j, :])[0]
        if not len(ins) or not len(outs):
            continue
        # variants: (arc index, direction, length) of each incoming and outgoing end
        vin = [(i, arcs.course[i, j], arcs.ground_m[i, j]) for i in ins]
        vout = [(k, arcs.course[j, k], arcs.ground_m[j, k]) for k in outs]
        if bypass and arcs.bypass_u_end is not None:
            vin += [(i, arcs.bypass_u_end[i, j], arcs.bypass_d_end_m[i, j]) for i in ins
                    if math.isfinite(arcs.bypass_ground_m[i, j])]
            vout += [(k, arcs.bypass_u_start[j, k], arcs.bypass_d_start_m[j, k]) for k in outs
                     if math.isfinite(arcs.bypass_ground_m[j, k])]
        ia = np.array([v[0] for v in vin])
        ka = np.array([v[0] for v in vout])
        u_in = np.array([v[1] for v in vin], dtype=float)
        u_out = np.array([v[1] for v in vout], dtype=float)
        d_in = np.array([v[2] for v in vin], dtype=float)
        d_out = np.array([v[2] for v in vout], dtype=float)
        dot = np.clip(u_in @ u_out.T, -1.0, 1.0)
        cross = u_in[:, 1:2] * u_out[None, :, 0] - u_in[:, 0:1] * u_out[None, :, 1]
        theta = np.abs(np.arctan2(cross, dot))
        half_tan = np.tan(0.5 * theta)
        room = LEAD_FRACTION_MAX * np.minimum(d_in[:, None], d_out[None, :])
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.minimum(radius, np.where(half_tan > 0, room / half_tan, radius))
            s = np.where(theta < STRAIGHT_THROUGH_RAD, 0.0, r * half_tan - 0.5 * r * theta)
        s = np.where(ia[:, None] == ka[None, :], 0.0, np.maximum(s, 0.0))  # no i→j→i
        s_in, s_out = s.max(axis=1), s.max(axis=0)
        np.maximum.at(cut_end[:, j], ia, s_in)
        np.maximum.at(cut_start[j, :], ka, s_out)
        pos_i = {int(x): r for r, x in enumerate(ins)}
        pos_k = {int(x): r for r, x in enumerate(outs)}
        pair = np.zeros((len(ins), len(outs)))
        np.maximum.at(pair, (np.array([pos_i[int(x)] for x in ia])[:, None],
                             np.array([pos_k[int(x)] for x in ka])[None, :]), s)
        pairs[j] = (ins, outs, pair)
    return cut_start, cut_end, pairs


#: Safety kept on the grid minima of the per-arc costs (64 TAS values per altitude band).
ARC_COST_SAFETY = 0.999
#: Largest number of arcs for which the route bound runs on the line graph (arcs as states,
#: all-pairs by Floyd-Warshall in O(A³): ≈ 5·10⁻⁹ s per A³ on the reference machine, 80 ms at
#: this limit); above it, on nodes with κ per metre.
LINE_GRAPH_MAX_ARCS = 250
LINE_GRAPH_S_PER_ARC3 = 5e-9
#: The danger-aware route bound: a route of exposure X ≤ X̄ = DANGER_X_MAX from a node of
#: survival P ≥ P_floor = P_alive(start)·exp(−X̄) loses price·P·(1 − exp(−X)) ≥
#: price·P_floor·φ·X with φ = (1 − exp(−X̄))/X̄ (the chord under the concave 1 − exp(−X)),
#: which is additive over arcs; a route of more exposure loses at least price·P·(1 − e^(−X̄)).
DANGER_X_MAX = 0.05


def arc_cost_bounds(mission: Mission, state: PlanState, perf: PerformanceModel,
                    cut_start: np.ndarray, cut_end: np.ndarray, *, grid: int = 64,
                    vectorised: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(C, q), each (N, N): C a lower bound of c_fuel·fuel + c_time·time of arc i→j flown in
    any path (money; inf: no arc), q its cost per metre when the arc is level (money/m; 0 on
    sloping arcs, whose C already has both largest turn cuts taken off).

    Level arc of length L: at the lightest mass flown, every TAS of the altitude's band (at both
    masses) and the arc's own wind, the cost per metre is at least q = min over TAS of
    (c_fuel·flow + c_time)/ground speed, so C = q·L and a turn cut s lowers it by exactly q·s.
    Sloping arc: the level phase at the end altitude and the climb phase (flow at a climb above
    the level flow at the mid altitude) cost at least L·min(q(end), q(mid)); a descent phase
    at most covers top ground speed × |dz| / (least descent rate) metres, at the descent flow's
    cost per metre q_d at the mid altitude. Assumptions (physical; the tests check them on the
    tables): flow grows with mass and with climb rate, and the grid minimum is within
    `ARC_COST_SAFETY` of the band's minimum. `vectorised` (the default) finds every arc's
    level q at its end altitude in one array operation per altitude, the same floating
    operations as the arc-by-arc path (False), so the same bits."""
    arcs = mission.arcs
    n = mission.n_nodes
    c = mission.costs
    m_dry = state.mass_kg - state.fuel_kg + mission.reserve_fuel_kg
    masses = (state.mass_kg, m_dry)
    alt = np.array([nd.pos_m[2] for nd in mission.nodes])
    ii, jj = np.nonzero(arcs.exists)
    a0, a1 = alt[ii], alt[jj]
    mid = 0.5 * (a0 + a1)
    we, wn = mission.wind_mps
    u = arcs.course[ii, jj]
    along = we * u[:, 0] + wn * u[:, 1]
    cross = we * u[:, 1] - wn * u[:, 0]
    per_alt: dict = {}

    def per_metre(a: float, descent: bool) -> tuple[np.ndarray, np.ndarray]:
        key = (a, descent)
        if key not in per_alt:
            lims = [perf.tas_limits_mps(a, m) for m in masses]
            vmin, vmax = max(x[0] for x in lims), min(x[1] for x in lims)
            if not vmax > vmin:
                per_alt[key] = (np.array([]), np.array([]))
                return per_alt[key]
            v = np.linspace(vmin, vmax, grid)
            if descent:
                sinks = [perf.descent_rate_mps(float(x), a, m) for x in v[::grid // 4]
                         for m in masses]
                ff = flow_rows(perf, np.stack((v, v)), a, m_dry,
                               np.array([-max(sinks), -min(sinks)]))
                ff = np.minimum(ff[0], ff[1])
            else:
                ff = flow_rows(perf, v[None, :], a, m_dry)[0]
            per_alt[key] = (v, c.fuel_per_kg * ff + c.time_per_s)
        return per_alt[key]

    def q_of(a: float, al: float, cr: float, descent: bool = False) -> float:
        v, cost_s = per_metre(a, descent)
        if not len(v):
            return 0.0
        gs = al + np.sqrt(np.maximum(v * v - cr * cr, 0.0))
        ok = gs > 0
        return ARC_COST_SAFETY * float(np.min(cost_s[ok] / gs[ok])) if ok.any() else 0.0

    def q_many(a: np.ndarray, al: np.ndarray, cr: np.ndarray) -> np.ndarray:
        """`q_of` (level) of several arcs at once, per altitude: the same operations per arc."""
        out = np.zeros(len(a))
        for x in np.unique(a).tolist():
            rows = np.nonzero(a == x)[0]
            v, cost_s = per_metre(x, False)
            if not len(v):
                continue
            c = cr[rows, None]
            gs = al[rows, None] + np.sqrt(np.maximum(v * v - c * c, 0.0))
            ok = gs > 0
            with np.errstate(divide="ignore", invalid="ignore"):
                least = np.min(np.where(ok, cost_s / gs, math.inf), axis=1)
            out[rows] = np.where(ok.any(axis=1), ARC_COST_SAFETY * least, 0.0)
        return out

    big_c, big_q = np.full((n, n), math.inf), np.zeros((n, n))
    fast = max(perf.tas_limits_mps(float(x), m)[1] for x in set(alt) for m in masses) + math.hypot(
        we, wn)
    q_ends = q_many(a1, along, cross) if vectorised else None
    for r in range(len(ii)):
        i, j = int(ii[r]), int(jj[r])
        length = float(arcs.ground_m[i, j])
        q_end = (float(q_ends[r]) if q_ends is not None
                 else q_of(float(a1[r]), float(along[r]), float(cross[r])))
        if a0[r] == a1[r]:
            big_c[i, j], big_q[i, j] = q_end * length, q_end
            continue
        length = max(length - float(cut_start[i, j] + cut_end[i, j]), 0.0)
        q_mid = q_of(float(mid[r]), float(along[r]), float(cross[r]))
        cost = length * min(q_end, q_mid)
        if a1[r] < a0[r]:
            q_d = q_of(float(mid[r]), float(along[r]), float(cross[r]), descent=True)
            sink = min(perf.descent_rate_mps(float(v), float(mid[r]), m)
                       for v in np.linspace(*perf.tas_limits_mps(float(mid[r]), m_dry), 5)
                       for m in masses)
            ground_desc = min(length, fast * float(a0[r] - a1[r]) / max(0.95 * sink, 1e-3))
            cost = min(cost, q_end * (length - ground_desc) + min(q_d, q_end) * ground_desc)
        one = _one_tas_leg_cost(perf, c, float(a0[r]), float(a1[r]), length, float(along[r]),
                                float(cross[r]), masses, m_dry, grid)
        if one is not None:  # the leg flown at one TAS: the planner's profile, per TAS
            cost = max(cost, one)
        big_c[i, j] = max(cost, 0.0)
    return big_c, big_q


def _one_tas_leg_cost(perf: PerformanceModel, costs, a0: float, a1: float, length: float,
                      along: float, cross: float, masses: tuple[float, float], m_dry: float,
                      grid: int) -> float | None:
    """Least c_fuel·fuel + c_time·time (money) of a sloping leg flown at one TAS of the band of
    both its altitudes, by the planner's profile (climb or descent first at the mid altitude,
    then level), at the lightest mass: a climb at the fastest rate (its fuel per metre climbed
    falls with the rate, the level rest is cheaper), a descent at the slowest one (the longest
    cheap phase), rates sampled at 5 TAS and taken 3 % beyond the samples; `ARC_COST_SAFETY`
    of the grid minimum. None when the leg cannot be flown at one TAS (a split leg)."""
    lims = [perf.tas_limits_mps(a, m) for a in (a0, a1) for m in masses]
    vmin, vmax = max(x[0] for x in lims), min(x[1] for x in lims)
    if not vmax > vmin or length <= 0.0:
        return None
    v = np.linspace(vmin, vmax, grid)
    gs = along + np.sqrt(np.maximum(v * v - cross * cross, 0.0))
    if not np.all(gs > 0):
        return None
    mid, dz = 0.5 * (a0 + a1), abs(a1 - a0)
    xs = np.linspace(vmin, vmax, 5)
    if a1 > a0:  # `profile_rate_mps` of a climb: the smaller rate of its two ends
        both = climb_rates_many(perf, xs[:, None, None], np.array([a0, a1])[None, None, :],
                                np.array(masses)[None, :, None])
        lowest, highest = float(both.min(axis=2).min()), float(both.min(axis=2).max())
    else:
        rates = [profile_rate_mps(perf, float(x), a0, a1, m)[0] for x in xs for m in masses]
        lowest, highest = min(rates), max(rates)
    if lowest <= 0:
        return None
    rate = 1.03 * highest if a1 > a0 else 0.97 * lowest
    vs = rate if a1 > a0 else -rate
    t = length / gs
    tc = np.minimum(dz / rate, t)
    ff_v, ff_l = flow_rows(perf, np.stack((v, v)), np.array([mid, a1]), m_dry,
                           np.array([vs, 0.0]))
    total = costs.fuel_per_kg * (ff_v * tc + ff_l * (t - tc)) + costs.time_per_s * t
    return ARC_COST_SAFETY * float(np.min(total))


@dataclass(frozen=True)
class LineGraph:
    """Arcs as states: `dist[a, b]` the least cost (money, `arc_cost_bounds`) from having flown
    arc a to having flown arc b, through turns whose cuts are the pair's own (exact per pair
    i→j→k, not the largest at j); `to_lw[a]` from having flown a to having landed."""

    src: np.ndarray  # (A,) arc tails
    dst: np.ndarray  # (A,) arc heads
    arc_id: np.ndarray  # (N, N) arc index, −1 where no arc
    cost: np.ndarray  # (A,) C of each arc
    q: np.ndarray  # (A,) per-metre cost of level arcs (0 on sloping ones)
    dist: np.ndarray  # (A, A)
    to_lw: np.ndarray  # (A,)
    pairs: dict  # node → (incoming tails, outgoing heads, shortening per pair), m
    mu: np.ndarray  # (A,) upper bound of the cost of one metre of an optimised leg on the arc

    def cut(self, prev: int, node: int, nxt: int) -> float:
        """Shortening (m) of both legs by the turn prev → node → nxt (0 without turns)."""
        if node not in self.pairs:
            return 0.0
        ins, outs, s = self.pairs[node]
        r, c = np.nonzero(ins == prev)[0], np.nonzero(outs == nxt)[0]
        return float(s[r[0], c[0]]) if len(r) and len(c) else 0.0


def line_graph(mission: Mission, big_c: np.ndarray, big_q: np.ndarray, pairs: dict,
               marginal_per_m: float, p_alive: float, slow_gs_mps: float) -> LineGraph:
    """The line graph of the mission's arcs with turn-aware transition costs: flying b = j→k
    after a = i→j costs C_b − s(i, j, k)·(q_a + q_b) (both legs lose the cut s). μ per arc:
    `marginal_per_m` plus the danger of a metre flown at the slowest ground speed in every
    zone the arc may touch (all zones on a sloping arc)."""
    exists = mission.arcs.exists
    src, dst = np.nonzero(exists)
    a_n = len(src)
    arc_id = np.full(exists.shape, -1)
    arc_id[src, dst] = np.arange(a_n)
    cost, q = big_c[src, dst], big_q[src, dst]
    w = np.full((a_n, a_n), math.inf)
    for j in range(mission.n_nodes):
        ins, outs = np.nonzero(exists[:, j])[0], np.nonzero(exists[j, :])[0]
        if not len(ins) or not len(outs):
            continue
        a_in, b_out = arc_id[ins, j], arc_id[j, outs]
        s = pairs[j][2] if j in pairs else np.zeros((len(ins), len(outs)))
        block = cost[b_out][None, :] - s * (q[a_in][:, None] + q[b_out][None, :])
        block = np.where(ins[:, None] == outs[None, :], math.inf, np.maximum(block, 0.0))
        w[np.ix_(a_in, b_out)] = block
    dist = w
    np.fill_diagonal(dist, 0.0)
    for k in range(a_n):
        np.minimum(dist, dist[:, k:k + 1] + dist[k:k + 1, :], out=dist)
    lw_arc = np.array([mission.nodes[int(x)].type is NodeType.LW for x in dst])
    to_lw = np.where(lw_arc, 0.0, np.min(np.where(lw_arc[None, :], dist, math.inf), axis=1,
                                          initial=math.inf))
    lam = np.array([z.kill_rate_per_s for z in mission.zones])
    if len(lam):
        alt = np.array([nd.pos_m[2] for nd in mission.nodes])
        touch = mission.arcs.zone_frac[src, dst] > 0
        touch |= (alt[src] != alt[dst])[:, None]
        danger = touch.astype(float) @ lam
    else:
        danger = np.zeros(a_n)
    mu = marginal_per_m + mission.costs.price * p_alive * danger / slow_gs_mps
    return LineGraph(src, dst, arc_id, cost, q, dist, to_lw, pairs, mu)


def build_tables(
    mission: Mission, state: PlanState, perf: PerformanceModel, *, bypass: bool, grid: int = 200,
    time_s: float = math.inf,
) -> HeuristicTables:
    """Tables for one search (mission, start state and whether bypass arcs exist).

    κ (`cost_per_m`) is the smallest (c_fuel·flow + c_time)/ground speed over the TAS bands at
    every waypoint altitude and every arc's mid altitude (where a sloping leg's climb phase is
    priced), at the lightest mass flown (empty + payload + reserve), level or descending, with
    the wind's whole speed as a tailwind; `KAPPA_SAFETY` of the grid minimum. The line graph
    is built when its estimated time is within `time_s` (s)."""
    arcs = mission.arcs
    node_alts = np.array([nd.pos_m[2] for nd in mission.nodes])
    mids = 0.5 * (node_alts[:, None] + node_alts[None, :])[arcs.exists]
    alts = sorted({float(a) for a in node_alts} | {float(a) for a in mids})
    m_dry = state.mass_kg - state.fuel_kg + mission.reserve_fuel_kg
    wind = float(np.hypot(*mission.wind_mps))
    c = mission.costs
    best, best_v, worst = math.inf, math.nan, 0.0
    alt_a = np.array(alts, dtype=float)
    vmin_a, vmax_a = tas_limits_many(perf, alt_a, m_dry)
    vmin_h, vmax_h = tas_limits_many(perf, alt_a, state.mass_kg)
    vmax_all = max(0.0, float(np.max(vmax_a, initial=0.0)), float(np.max(vmax_h, initial=0.0)))
    ok = vmax_a > vmin_a
    if ok.any():  # all altitudes at once: one flow call per grid
        v = np.linspace(vmin_a[ok], vmax_a[ok], grid, axis=1)
        a_ok = alt_a[ok]
        sink = np.array([perf.descent_rate_mps(float(x), a, m_dry)  # a descent burns least
                         for x, a in zip(v[:, 0].tolist(), a_ok.tolist(), strict=True)])
        ff = np.minimum(flow_rows(perf, v, a_ok, m_dry), flow_rows(perf, v, a_ok, m_dry, -sink))
        per_m = (c.fuel_per_kg * ff + c.time_per_s) / (v + wind)
        k = np.argmin(per_m, axis=1)
        row = int(np.argmin(per_m[np.arange(len(k)), k]))  # the first altitude of the least
        best, best_v = float(per_m[row, k[row]]), float(v[row, k[row]])
    heavy = vmax_h > vmin_h
    if heavy.any():  # marginal cost of a metre more, heavy and slow
        vh = np.linspace(vmin_h[heavy], vmax_h[heavy], 20, axis=1)
        ffh = flow_rows(perf, vh, alt_a[heavy], state.mass_kg)
        worst = max(worst, float(np.max((c.fuel_per_kg * ffh + c.time_per_s)
                                        / np.maximum(vh - wind, 1.0))))
    cost_per_m = KAPPA_SAFETY * best if math.isfinite(best) else 0.0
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
    dist = _floyd(ground)
    tx = np.array([mission.transmits(j) for j in range(n)], dtype=bool)
    reach0 = tx | np.isfinite(np.where(tx[None, :], dist, math.inf)).any(axis=1)
    can_tx = (arcs.exists & reach0[None, :]).any(axis=1)
    # the route bound's tables: flown lengths at least the arc less its largest cuts
    cut_start, cut_end, pairs = turn_cuts_m(mission, bypass=bypass)
    lb_ground = np.where(arcs.exists, np.maximum(arcs.ground_m - cut_start - cut_end, 0.0),
                         math.inf)
    lb_dist = _floyd(lb_ground)
    lb_d_lw = _backward_dijkstra(n, lb_ground, arcs.exists, lws)
    level = node_alts[:, None] == node_alts[None, :]
    lam_touch = (arcs.zone_frac > 0) @ lam if len(lam) else np.zeros_like(ground)
    lb_expo = np.where(level, np.maximum(expo - lam_touch * (cut_start + cut_end) / (
        vmax_all + wind), 0.0), 0.0)
    lb_x_lw = _backward_dijkstra(n, np.where(arcs.exists, lb_expo, math.inf), arcs.exists, lws)
    slow = max(1.0, float(min(np.min(vmin_a), np.min(vmin_h))) - wind)
    marginal = worst  # the danger part is the arc's own (the search adds it)
    line, line_danger, p_floor, arc_cost = None, None, 1.0, lb_ground * cost_per_m
    if _wants_line_graph(mission, time_s):
        big_c, big_q = arc_cost_bounds(mission, state, perf, cut_start, cut_end)
        arc_cost = np.where(big_q > 0, np.maximum(big_c - big_q * (cut_start + cut_end), 0.0),
                            big_c)
        line = line_graph(mission, big_c, big_q, pairs, worst, state.p_alive, slow)
        if len(lam) and c.price > 0:
            x_max = DANGER_X_MAX
            p_floor = state.p_alive * math.exp(-x_max)
            chord = (1.0 - math.exp(-x_max)) / x_max
            danger = np.where(arcs.exists, c.price * p_floor * chord * lb_expo, 0.0)
            line_danger = line_graph(mission, big_c + danger, big_q, pairs, worst,
                                     state.p_alive, slow)
    return HeuristicTables(best_v, cost_per_m, d_lw, x_lw, dist, can_tx,
                           econ_cost_per_m=best if math.isfinite(best) else 0.0,
                           fast_gs_mps=vmax_all + wind, slow_gs_mps=slow,
                           marginal_cost_per_m=marginal,
                           cut_end_m=cut_end, lb_ground_m=lb_ground, lb_dist_m=lb_dist,
                           lb_dist_to_lw_m=lb_d_lw, lb_exposure_to_lw=lb_x_lw,
                           transmitters=tuple(int(j) for j in np.nonzero(tx)[0]),
                           arc_cost=arc_cost, line=line, line_danger=line_danger,
                           danger_p_floor=p_floor)


def _wants_line_graph(mission: Mission, time_s: float) -> bool:
    """Whether `build_tables` builds the line graph: at most `LINE_GRAPH_MAX_ARCS` arcs, and
    its estimated time (s) within `time_s`."""
    n_arcs = int(mission.arcs.exists.sum())
    return n_arcs <= LINE_GRAPH_MAX_ARCS and LINE_GRAPH_S_PER_ARC3 * n_arcs**3 <= time_s


#: Entries of each kind kept per mission (the latest searches' keys); older ones are dropped.
SEARCH_TABLES_KEPT = 4


def kept_for_mission(mission: Mission, kind: str, key: tuple, owner: object, build):
    """The value cached on the mission under (kind, key), built by `build()` when missing or
    when its entry's `owner` (the model it was computed with) is not `owner` itself; the
    `SEARCH_TABLES_KEPT` most recent keys of each kind are kept. The entry holds `owner`, so
    an id(owner) inside `key` cannot be reused by another object while the entry lives."""
    kept = mission._search_tables.setdefault(kind, {})
    hit = kept.pop(key, None)
    if hit is None or hit[0] is not owner:
        hit = (owner, build())
    kept[key] = hit  # the most recent last
    while len(kept) > SEARCH_TABLES_KEPT:
        kept.pop(next(iter(kept)))
    return hit[1]


def search_tables(mission: Mission, state: PlanState, perf: PerformanceModel, *, bypass: bool,
                  time_s: float = math.inf) -> tuple[HeuristicTables, RouteBound]:
    """`build_tables` and its `RouteBound` (with the route problems it has solved), cached on
    the mission across searches (`kept_for_mission`).

    The key is everything `build_tables` reads besides the mission: the model (by identity:
    the models are immutable), the state's mass, fuel and survival (its time, node and ledger
    are not read: windows and observations enter the search elsewhere), `bypass`, and whether
    the line graph is built (`time_s`). The mission is immutable (a changed mission is a new
    object with an empty cache); the route problems depend on the tables and the mission
    only."""
    key = (id(perf), float(state.mass_kg), float(state.fuel_kg), float(state.p_alive),
           bool(bypass), _wants_line_graph(mission, time_s))

    def build() -> tuple[HeuristicTables, RouteBound]:
        tables = build_tables(mission, state, perf, bypass=bypass, time_s=time_s)
        return tables, RouteBound(mission, tables)
    return kept_for_mission(mission, "tables", key, perf, build)


@dataclass
class RouteBound:
    """The relaxed route problem from a node, solved exactly over the objectives still open.

    For a set S of objectives (and, as one more item, the observations pending), C(S) is the
    least cost (c_fuel·fuel + c_time·time, money) of a route from the node that flies each of
    S's observation arcs ENO → EXO in some order, the pending ones through a transmitting node,
    then reaches an LW, through a transmitting node not yet visited after the last observation
    unless its EXO is in range. Routes run on the line graph (`LineGraph`: arc costs
    `arc_cost_bounds`, each turn's cut its own), nodes may repeat (a relaxation): so every
    real route earning S costs at least C(S). Without a line graph (large missions) C(S) is
    κ × the shortest length over arc lengths less their largest cuts.
    Dynamic programming over (items flown, last item, its arc), cached per (node, last arc,
    items, transmitters visited): a search meets few distinct keys."""

    mission: Mission
    tables: HeuristicTables
    cache: dict = field(default_factory=dict)
    _items: dict = field(default_factory=dict)
    tx_set: frozenset[int] = frozenset()  # the transmitting nodes

    def __post_init__(self) -> None:
        self.tx_set = frozenset(self.tables.transmitters)

    def _objective_arcs(self, k: int) -> np.ndarray:
        """Indices (line graph) or (entry, exit) node pairs of objective k's observation arcs."""
        it = self._items.get(k)
        if it is None:
            m = self.mission
            ob = m.objectives[k]
            subs = {s.id: s for s in m.subsets}
            enos = [m.index[x] for x in subs[ob.entry_subset].node_ids]
            exos = [m.index[x] for x in subs[ob.exit_subset].node_ids]
            it = np.array([(a, b) for a in enos for b in exos if m.arcs.exists[a, b]],
                          dtype=int).reshape(-1, 2)
            self._items[k] = it
        return it

    def costs(self, node: int, last_arc: int, available: tuple[int, ...], pending: bool,
              visited_tx: frozenset[int], danger: bool = False
              ) -> tuple[np.ndarray, np.ndarray]:
        """(C per subset mask, money, inf when no route; membership matrix masks × items):
        items are `available` objectives then, when `pending`, the pending observations.
        last_arc: the line-graph index of the arc that reached the node (−1 at the start);
        danger: on the danger-aware line graph (`HeuristicTables.line_danger`)."""
        key = (node, last_arc, available, pending, visited_tx, danger)
        hit = self.cache.get(key)
        if hit is not None:
            return hit
        t = self.tables
        txs = [x for x in t.transmitters if x not in visited_tx and x != node]
        if t.line is not None:
            out = self._costs_line(t.line_danger if danger else t.line, node, last_arc,
                                   available, pending, txs)
        else:
            out = self._costs_nodes(node, available, pending, txs)
        self.cache[key] = out
        return out

    def _costs_line(self, lg, node, last_arc, available, pending, txs):
        items, back, lw_arcs, cols = self._core(lg, available, pending, tuple(txs))
        outs, c0 = self._first_arcs(lg, node, last_arc)
        m = len(items)
        cost = np.full(1 << m, math.inf)
        if not len(outs):
            return cost, _bits(m)
        start = np.min(c0[:, None] + lg.dist[np.ix_(outs, cols)], axis=0)
        cost[0] = float(np.min(start[:len(lw_arcs)], initial=math.inf))
        firsts, at = [], len(lw_arcs)
        for it in items:
            firsts.append(start[at:at + len(it[0])])
            at += len(it[0])
        for mask in range(1, 1 << m):
            best = math.inf
            for i in range(m):
                if mask >> i & 1 and len(firsts[i]):
                    best = min(best, float(np.min(firsts[i] + back[mask ^ 1 << i][i])))
            cost[mask] = best
        return cost, _bits(m)

    def _first_arcs(self, lg, node: int, last_arc: int) -> tuple[np.ndarray, np.ndarray]:
        """(arcs out of the node, the cost of each as the route's first: its C less the turn's
        cut from last_arc, inf back along it); cached per (graph, node, last arc)."""
        key = ("first", id(lg), node, last_arc)
        hit = self.cache.get(key)
        if hit is not None:
            return hit
        outs = np.nonzero(lg.src == node)[0]
        c0 = lg.cost[outs]
        if len(outs) and last_arc >= 0 and node in lg.pairs:
            ins, heads, shorten = lg.pairs[node]
            row = int(np.nonzero(ins == lg.src[last_arc])[0][0])
            col = np.searchsorted(heads, lg.dst[outs])  # heads are sorted (np.nonzero)
            s = shorten[row, col]
            # both legs lose the cut: the new one (q) and the prefix's last (its μ)
            c0 = np.where(lg.dst[outs] == lg.src[last_arc], math.inf,
                          c0 - s * (lg.q[outs] + lg.mu[last_arc]))
        out = self.cache[key] = (outs, c0)
        return out

    def _transmitting_arcs(self, lg, txs: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
        """(arcs ending at a transmitter of txs, in order; per arc the least cost from having
        flown it to transmit there and land, inf without one); cached per (graph, txs)."""
        key = ("tx", id(lg), txs)
        hit = self.cache.get(key)
        if hit is None:
            at_tx = np.zeros(self.mission.n_nodes, dtype=bool)
            at_tx[list(txs)] = True
            tx_arcs = np.nonzero(at_tx[lg.dst])[0]
            tx_tail = (np.min(lg.dist[:, tx_arcs] + lg.to_lw[tx_arcs][None, :], axis=1)
                       if len(tx_arcs) else np.full(len(lg.src), math.inf))
            hit = self.cache[key] = (tx_arcs, tx_tail)
        return hit

    def _line_items(self, lg, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Objective k's observation arcs on the line graph, whether each ends in station
        range, and the cost to land after each; cached per (graph, objective)."""
        key = ("item", id(lg), k)
        hit = self.cache.get(key)
        if hit is None:
            pairs = self._objective_arcs(k)
            arcs = lg.arc_id[pairs[:, 0], pairs[:, 1]] if len(pairs) else np.array([], int)
            ranged = np.array([self.mission.transmits(int(b)) for b in lg.dst[arcs]], bool)
            hit = self.cache[key] = (arcs, ranged, lg.to_lw[arcs])
        return hit

    def _core(self, lg, available, pending, txs):
        """Items (states = arcs, cost to land after each) and the backward table: back[R][i]
        the least cost from having flown item i (at each of its arcs) to fly the items of R in
        some order and land; cached per (graph, items, transmitters left)."""
        key = ("core", id(lg), available, pending, txs)
        hit = self.cache.get(key)
        if hit is not None:
            return hit
        dist = lg.dist
        tx_arcs, tx_tail = self._transmitting_arcs(lg, txs)
        items = []  # (arcs, tail after each)
        for k in available:
            arcs, ranged, landing = self._line_items(lg, k)
            items.append((arcs, np.where(ranged, landing, tx_tail[arcs])))
        if pending:
            items.append((tx_arcs, lg.to_lw[tx_arcs]))
        m = len(items)
        between = [[dist[np.ix_(items[i][0], items[j][0])] for j in range(m)] for i in range(m)]
        back: list = [[None] * m for _ in range(1 << m)]
        for i in range(m):
            back[0][i] = items[i][1]
        for mask in range(1, 1 << m):
            for i in range(m):
                if mask >> i & 1:
                    continue
                best = np.full(len(items[i][0]), math.inf)
                for j in range(m):
                    if mask >> j & 1 and len(items[j][0]) and len(best):
                        nxt = back[mask ^ 1 << j][j]
                        best = np.minimum(best, np.min(between[i][j] + nxt[None, :], axis=1))
                back[mask][i] = best
        lw_arcs = np.nonzero(lg.to_lw == 0.0)[0]
        cols = np.concatenate([lw_arcs, *(it[0] for it in items)])  # the first steps' targets
        out = self.cache[key] = (items, back, lw_arcs, cols)
        return out

    def _costs_nodes(self, node, available, pending, txs):
        t = self.tables
        kappa = t.cost_per_m
        d, d_lw = kappa * t.lb_dist_m, kappa * t.lb_dist_to_lw_m
        txs = np.array(txs, dtype=int)
        tx_tail = (np.min(d[:, txs] + d_lw[txs][None, :], axis=1) if len(txs)
                   else np.full(len(d_lw), math.inf))
        # states are nodes here: an item is flown when its exit node is reached
        items = []
        reach_from = []
        for k in available:
            pairs = self._objective_arcs(k)
            exos = np.unique(pairs[:, 1]) if len(pairs) else np.array([], int)
            ranged = np.array([self.mission.transmits(int(b)) for b in exos], bool)
            items.append((exos, np.where(ranged, d_lw[exos], tx_tail[exos])))
            inner = np.full((t.lb_dist_m.shape[0], len(exos)), math.inf)
            for a, b in pairs:
                col = int(np.nonzero(exos == b)[0][0])
                inner[:, col] = np.minimum(inner[:, col], d[:, a] + kappa * t.lb_ground_m[a, b])
            reach_from.append(inner)
        if pending:
            items.append((txs, d_lw[txs]))
            reach_from.append(d[:, txs])
        return _subset_dp(items, [r[node] for r in reach_from], float(d_lw[node]),
                          lambda i, j: reach_from[j][items[i][0]])

    def bound(self, node: int, last_arc: int, available: tuple[int, ...], values: np.ndarray,
              visited_tx: frozenset[int], *, loss: float = 0.0, danger: bool = False) -> float:
        """min over S of C(S) − Σ_S value + loss (money): `values` per item as in `costs`
        (objectives' profit × a survival bound, then the pending profit's if any)."""
        pending = len(values) > len(available)
        cost, bits = self.costs(node, last_arc, available, pending, visited_tx, danger)
        if not len(values):
            return float(cost[0]) + loss
        return float(np.min(cost - bits @ values)) + loss  # inf − finite stays inf


@functools.cache
def _bits(m: int) -> np.ndarray:
    """(2^m, m) membership of each item in each subset mask (one read-only array per m)."""
    out = ((np.arange(1 << m)[:, None] >> np.arange(m)[None, :]) & 1).astype(float)
    out.flags.writeable = False
    return out


def _subset_dp(items, start_rows, land: float, between) -> tuple[np.ndarray, np.ndarray]:
    """C per subset of items: `items[i]` (states of item i, cost to land after each),
    `start_rows[i]` the cost from the node to each state of item i, `between(i, j)` the cost
    matrix from item i's states to item j's; returns (C per mask, membership matrix)."""
    m = len(items)
    n_mask = 1 << m
    best = [[None] * m for _ in range(n_mask)]
    cost = np.full(n_mask, math.inf)
    cost[0] = land
    for i in range(m):
        best[1 << i][i] = start_rows[i]
    for mask in range(1, n_mask):
        for i in range(m):
            f = best[mask][i]
            if f is None or not len(f):
                continue
            cost[mask] = min(cost[mask], float(np.min(f + items[i][1])))
            for j in range(m):
                if mask >> j & 1 or not len(items[j][0]):
                    continue
                g = np.min(f[:, None] + between(i, j), axis=0)
                nm = mask | 1 << j
                best[nm][j] = g if best[nm][j] is None else np.minimum(best[nm][j], g)
    bits = ((np.arange(n_mask)[:, None] >> np.arange(m)[None, :]) & 1).astype(float)
    return cost, bits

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
    route: RouteBound | None = None,
    paper: bool = False,
    last_arc: int = -1,
) -> float:
    """h (money) from node: H1 −E, H2 −E·P_max, H3 the relaxed route problem, H4 bound.

    H3 is the paper's relaxed problem — constant (economy) speed, no constraint, no danger,
    transmissions deferred to the transmitting waypoints — solved exactly over the orders of
    the objectives left (`RouteBound`) with the current survival; `paper` selects our earlier
    reading, each objective's detour priced alone and summed (`h3_paper`).
    Pending observations count only when a transmitting node still lies ahead (else they are
    lost), which keeps H1, H2 and H4 lower bounds and makes all four sharper.
    """
    if not tables.can_transmit[node]:
        pending_profit = 0.0
    if which == 0:
        return 0.0
    if which == 3 and not paper:
        if route is None:
            raise ValueError("H3 needs the route problem (RouteBound)")
        values = np.array([mission.objectives[k].profit * p_alive for k in available]
                          + ([pending_profit * p_alive] if pending_profit > 0 else []))
        return route.bound(node, last_arc, available, values, visited & route.tx_set)
    e_profit = pending_profit + sum(mission.objectives[k].profit for k in available)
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
    return h3_paper(mission, tables, node, available, pending_profit, p_alive, visited)


def h3_paper(mission: Mission, tables: HeuristicTables, node: int, available: tuple[int, ...],
             pending_profit: float, p_alive: float, visited: frozenset[int]) -> float:
    """The '-paper' H3: each remaining objective is worth p·P_alive minus the constant-speed
    cost of its own detour, summed (neither a lower nor an upper bound)."""
    kappa = tables.cost_per_m
    base = kappa * float(tables.dist_to_lw_m[node])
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
