"""The paper's search (§3.1): lists P and Q, BOUND from 0, speeds optimised at every node.

Variants plug in through a Strategy: F (fast first admissible path), B (bypass children v′),
H1–H4 (estimates h), E1/E2 (pruning), R1–R4 (how children enter P). Anytime: a budget in developed
nodes or in wall time stops the loop and returns the best plan so far.

Pruning bounds (default rules, `planner.strategy`). A node ending at u prunes when
g_lb(u) + b(u) > BOUND; both are lower bounds, so no node on the way to the optimum is cut:

- b(u) (`planner.heuristics.RouteBound.bound`) lower-bounds the cost of any completion from u.
  A completion earning the objectives S costs at least C(S) in fuel and time: C(S) is the
  relaxed route problem (each of S's observation arcs in some order, transmissions at a
  transmitting node not yet visited, then an LW) solved exactly on the line graph of the arcs,
  each arc at its least cost at the lightest mass flown in its own wind, each turn's cut its
  own (`planner.heuristics.arc_cost_bounds`, `line_graph`); each profit is earned at a survival
  at most P_max(u) (the prefix flown at its shortest durations); the danger loss is at least
  each arc's least exposure priced on the chord of 1 − exp(−X) (routes of exposure ≤ X̄ =
  `DANGER_X_MAX`, survival ≥ its floor), or price·P_min(u)·(1 − exp(−X̄)) beyond, or, without
  that graph, price·P_min(u)·(1 − exp(−X_lw(u))). So cost ≥ min_S C(S) − P_max·Σ_S profit +
  loss = b(u). Windows: an objective whose windows cannot be met from u's earliest arrival at
  the top ground speed is left out, and b = inf when no LW can be reached in its window.
  Above `LINE_GRAPH_MAX_ARCS` arcs, C(S) is κ × the shortest length over nodes (κ the least
  cost of a metre over all bands, arc lengths less their largest cuts).
- g_lb(u) = g − (the Frank-Wolfe gap) − a relative 1e-6: below the prefix's optimum g* by
  convexity; extending the path only adds constraints to the prefix's durations (the fuel
  budget is shared, windows and bands are the same), so g* ≤ the prefix part of any
  extension's g, except that the turn at u shortens the prefix's last leg, which lowers that
  part by at most μ·s (μ an upper bound of the cost of a metre of that arc, heavy and slow, its
  danger included; s that turn's cut): b takes μ·s off its first step (first order; exact
  without turns).
- Before a child's speeds are optimised, g_lb(child) = g_lb(u) + the new arc's least cost (its
  start cut off) − μ·s − (profit transmitted at its end)·P_max + the least loss on the leg:
  when g_lb(child) + b(child) already prunes, the child's Frank-Wolfe call cannot matter and
  is skipped. With the paper's rules the same test on the rule's own h, taken at the survival
  bounds (each h is monotone in them), skips only calls whose child the rule would prune after
  optimising; a landing child is skipped when g_lb(child) ≥ BOUND (after a first plan).

Assumptions behind the arc costs (physical; tests/planner/test_planner_search_bounds_table.py
checks the bounds on the JSBSim table): fuel flow grows with mass and with climb rate, and a
climb's fuel per metre climbed falls with the rate. Method F, a heuristic, is steered by b
(default rules) or by h (the paper's).

A node whose bound is exact up to tolerances cannot cut the optimum: the default rules end with
the optimum proven (up to the Frank-Wolfe tolerance), for every H and R.

Work kept across searches of one mission (on the mission object, `planner.heuristics.
kept_for_mission`): the heuristic tables with the route problems solved on them, keyed on the
model and the state's mass, fuel and survival (`search_tables`), and the per-arc cache keyed on
the model and the whole state, less its path-dependent entries (`_per_arc_cache`). A second
search finds the same plan, with the same counts, faster.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
from dataclasses import dataclass, field

import numpy as np

from planner import fixed_speed
from planner.criterion import breakdown
from planner.heuristics import (
    DANGER_X_MAX,
    HeuristicTables,
    RouteBound,
    estimate,
    kept_for_mission,
    search_tables,
)
from planner.lmo import chain_polytope, feasible_near
from planner.mission import Mission, NodeType, PrecomputationTimeout
from planner.path_problem import _arc_entry, freeze, path_data
from planner.performance import PerformanceModel
from planner.plan import Leg, Plan, PlanState, Status
from planner.speed import SpeedSolution, optimise_speeds
from planner.strategy import Strategy, parse_strategy


@dataclass(frozen=True, kw_only=True)
class SearchSettings:
    """Constants of method F and of the final polish, with their units and reasons.

    F compares a fixed-speed landing with BOUND before optimising its speeds: the fixed-speed g
    overestimates the optimised one, so a landing is kept while its g is below
    BOUND + `f_landing_slack_rel` * |BOUND| + `f_landing_slack_money` (the absolute part keeps
    a slack at BOUND = 0). The `f_landings_optimised` best fixed-speed landings are tried in
    turn at the end. A fallback estimate flies each leg at economy TAS, its ground speed
    floored at `f_min_ground_speed_mps` (a headwind as strong as the TAS would give no speed).
    The best plan is polished with `polish_iter_factor` times the search's Frank-Wolfe
    iteration limit."""

    f_landing_slack_rel: float = 0.05  # fraction of |BOUND|
    f_landing_slack_money: float = 1.0  # money units, as g
    f_landings_optimised: int = 3
    f_min_ground_speed_mps: float = 1.0
    polish_iter_factor: int = 20


#: Largest mission a timed search accepts (waypoints, danger zones): the arc table holds
#: N² · (2K + 6) floats (N = 400, K = 40: 110 MB) and its build is ≈ 5·10⁻⁶ s per arc and zone
#: on the reference machine (README, Planner: budgets and supported sizes), ≈ 8 s at this limit.
MAX_WAYPOINTS = 400
MAX_ZONES = 40
#: Share of budget_s the arc table may take before the mission is refused (the rest is for the
#: heuristic tables, F's first admissible plan and the search).
PRECOMPUTE_SHARE = 0.5


#: Share of budget_s the route bound's line graph may take (estimated before it is built).
LINE_GRAPH_SHARE = 0.1


class MissionTooLargeError(ValueError):
    """A mission the planner refuses under its wall-time budget; the message names the limit."""


#: Frozen, so one shared default instance is safe.
DEFAULT_SEARCH_SETTINGS = SearchSettings()


@dataclass(frozen=True)
class SearchStats:
    """Table 1 figures: first admissible and best (time s, g), end time (s), effort counters."""

    first_time_s: float = math.nan
    first_g: float = math.nan
    best_time_s: float = math.nan
    best_g: float = math.nan
    end_time_s: float = math.nan
    nodes_developed: int = 0
    fw_calls: int = 0
    fw_iterations: int = 0
    completed: bool = False  # P emptied: the result is final for this variant
    #: the longest speed optimisation (s): the most a wall-time budget can be overrun by, as the
    #: budget is checked before each one
    longest_step_s: float = 0.0


@dataclass(frozen=True)
class SearchResult:
    """Status, best plan (None when no admissible plan), statistics and a reason for failures."""

    status: Status
    plan: Plan | None
    stats: SearchStats
    reason: str = ""
    strategy: str = ""


@dataclass
class _Node:
    legs: tuple[Leg, ...]
    sol: SpeedSolution | None
    g: float
    h: float
    used: frozenset[int]  # disjunctive subsets entered (indices), state's included
    visited: frozenset[int]
    warm_s: np.ndarray | None = None  # F: fixed-speed durations to start the optimisation from
    fixed: fixed_speed.FixedSpeed | None = None  # F: the fixed-speed prefix behind g
    g_lb: float = 0.0  # lower bound of the prefix part of any extension's g (module docstring)
    prune_h: float = 0.0  # the estimate the pruning rule adds to g (h, or the route bound b)
    p_max: float = 1.0  # survival bounds at the node (prefix at its shortest / longest)
    p_min: float = 1.0
    t_min: float = 0.0  # earliest arrival at the node (s from the planning state)


@dataclass
class _Ctx:
    mission: Mission
    state: PlanState
    perf: PerformanceModel
    strat: Strategy
    tables: HeuristicTables
    fw_opts: dict
    t0: float
    bound: float
    best: _Node | None = None
    stats: dict = field(default_factory=dict)
    lw_failures: dict = field(default_factory=dict)
    other_failures: dict = field(default_factory=dict)
    cache: dict = field(default_factory=dict)  # per-arc data and speed bands (`_per_arc_cache`)
    sub_ids: dict = field(default_factory=dict)
    profit: dict = field(default_factory=dict)
    settings: SearchSettings = DEFAULT_SEARCH_SETTINGS
    route: RouteBound | None = None
    deadline: float = math.inf  # perf_counter value of the wall-time budget's end
    longest_step_s: float = 0.0
    lam_sum: float = 0.0  # Σ kill rates (1/s): the fastest a leg can lose survival
    windows_rel: np.ndarray | None = None  # (N, 2) arrival windows, s from the state
    lw_nodes: np.ndarray | None = None
    objective_nodes: tuple = ()  # per objective (ENO indices, EXO indices)
    latest_s: np.ndarray | None = None  # `_latest_times`

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0

    def out_of_time(self) -> bool:
        return time.perf_counter() >= self.deadline


def _children(ctx: _Ctx, node: _Node):
    m = ctx.mission
    u = node.legs[-1].node if node.legs else m.index[ctx.state.node_id]
    su = int(m.subset_of[u])
    for j in m.succ_nodes[u]:
        if j in node.visited:
            continue
        sj = int(m.subset_of[j])
        if sj != su and sj in node.used:
            continue
        used = node.used | ({sj} if m.subsets[sj].disjunctive else set())
        yield Leg(j), used
        if ctx.strat.bypass and math.isfinite(m.arcs.bypass_ground_m[u, j]):
            yield Leg(j, True), used


def _available(ctx: _Ctx, observed, used: frozenset[int], here: int) -> tuple[int, ...]:
    """Objectives still to be earned: not observed, exit subset not left, entry subset not
    left (or the current one)."""
    sub_ids = ctx.sub_ids
    return tuple(k for k, ob in enumerate(ctx.mission.objectives)
                 if ob.id not in observed and sub_ids[ob.exit_subset] not in used
                 and (sub_ids[ob.entry_subset] not in used or sub_ids[ob.entry_subset] == here))


def _h(ctx: _Ctx, legs: tuple[Leg, ...], sol: SpeedSolution | None, used: frozenset[int], *,
       fixed: fixed_speed.FixedSpeed | None = None, visited: frozenset[int] = frozenset(),
       p_bounds: tuple[float, float, float] | None = None, observed=None, pend_ids=None,
       want_bound: bool = True, want_h: bool = True, t_min: float = 0.0
       ) -> tuple[float, float]:
    """(h of the variant, route bound b) at the end of legs; b is nan with the paper's rules.
    p_bounds (survival now, at most, at least) and observed/pending override the solution's
    (a child before its speeds are optimised). With the default rules and `want_h` false, h is
    not computed (nan): the callers that prune or steer on b alone skip its route problem."""
    m = ctx.mission
    node = legs[-1].node if legs else m.index[ctx.state.node_id]
    if observed is not None:
        pass
    elif sol is not None:
        observed, pend_ids = sol.data.observed, sol.data.untransmitted
    elif fixed is not None:
        observed, pend_ids = fixed.observed, fixed.pending
    else:
        observed, pend_ids = ctx.state.pending | ctx.state.done, ctx.state.pending
    avail = _available(ctx, observed, used, int(m.subset_of[node]))
    pending = sum(ctx.profit[o] for o in pend_ids)
    p0 = ctx.state.p_alive
    if p_bounds is not None:
        p_cur, p_max, p_min = p_bounds
    elif sol is None:
        p_cur = p_max = p_min = p0 if fixed is None else p0 * math.exp(-fixed.exposure)
    else:
        e = sol.data.exposure_per_s
        p_cur = sol.terms.p_alive_end
        p_max = p0 * math.exp(-float(e @ sol.problem.lo_s))
        p_min = p0 * math.exp(-float(e @ sol.problem.hi_s))
    strat = ctx.strat
    last_arc = -1
    if legs and ctx.tables.line is not None:
        prev = legs[-2].node if len(legs) > 1 else m.index[ctx.state.node_id]
        last_arc = int(ctx.tables.line.arc_id[prev, node])
    h = math.nan
    if want_h or strat.paper_rules or not want_bound:
        h = estimate(strat.heuristic, m, ctx.tables, node=node, available=avail,
                     pending_profit=pending, p_alive=p_cur, p_alive_max=p_max,
                     p_alive_min=p_min, visited=visited, route=ctx.route,
                     paper=strat.paper_rules, last_arc=last_arc)
    if strat.paper_rules or not want_bound:
        return h, math.nan
    t = ctx.tables
    if not t.can_transmit[node]:
        pending = 0.0
    if t_min > 0.0:
        reach = _in_time(ctx, node, t_min)
        if reach is None:  # no LW can be reached inside its window: a window failure
            book = ctx.lw_failures
            book[Status.WINDOW_UNREACHABLE] = book.get(Status.WINDOW_UNREACHABLE, 0) + 1
            return h, math.inf
        avail = tuple(k for k in avail if reach[k])
    values = np.array([m.objectives[k].profit * p_max for k in avail]
                      + ([pending * p_max] if pending > 0 else []))
    loss = m.costs.price * p_min * (1.0 - math.exp(-float(t.lb_exposure_to_lw[node])))
    vtx = visited & ctx.route.tx_set
    if t.line_danger is not None and p_min >= t.danger_p_floor:  # heuristics.DANGER_X_MAX
        b1 = ctx.route.bound(node, last_arc, avail, values, vtx, danger=True)
        beyond = m.costs.price * p_min * (1.0 - math.exp(-DANGER_X_MAX))
        if b1 <= beyond - float(values.sum()):  # routes of more exposure cost more than b1
            return h, b1
        b0 = ctx.route.bound(node, last_arc, avail, values, vtx)
        return h, max(b0 + loss, min(b1, b0 + beyond))
    return h, ctx.route.bound(node, last_arc, avail, values, vtx) + loss


def _in_time(ctx: _Ctx, node: int, t_min: float) -> list[bool] | None:
    """Per objective, whether some ENO → EXO of it can still be flown inside its windows when
    the node is reached at t_min at the earliest (s from the state; top ground speed, shortest
    lengths); None when no LW can be reached inside its window (`_latest_times`)."""
    row = ctx.latest_s[node]
    if not row[-1] >= t_min - 1e-6:
        return None
    return [bool(x >= t_min - 1e-6) for x in row[:-1]]


def _latest_times(mission: Mission, tables: HeuristicTables, windows: np.ndarray,
                  objective_nodes: tuple) -> np.ndarray:
    """(N, K + 1): the latest arrival at each node (s from the state) after which objective k
    (last column: any LW) can no longer be flown inside its windows. Reached at t, ENO a is
    reached at max(t + d(u, a)/v, open(a)) at the earliest (v the top ground speed, d the
    shortest lengths), EXO b d(a, b)/v later: feasible for t ≤ min(close(a), close(b) −
    d(a, b)/v) − d(u, a)/v when open(a) + d(a, b)/v ≤ close(b); the arrival is monotone in t."""
    v = tables.fast_gs_mps
    d = np.where(np.isfinite(tables.lb_dist_m), tables.lb_dist_m, math.inf)
    n = mission.n_nodes
    out = np.full((n, len(objective_nodes) + 1), -math.inf)
    for k, (enos, exos) in enumerate(objective_nodes):
        d_ab = tables.lb_ground_m[np.ix_(enos, exos)] / v
        ok = windows[enos, 0][:, None] + d_ab <= windows[exos, 1][None, :] + 1e-6
        last = np.where(ok, np.minimum(windows[enos, 1][:, None], windows[exos, 1][None, :]
                                       - d_ab), -math.inf)  # latest at a, per (a, b)
        per_a = last.max(axis=1, initial=-math.inf)
        with np.errstate(invalid="ignore"):  # unreachable (inf distance) → −inf, not nan
            late = np.where(np.isinf(d[:, enos]), -math.inf, per_a[None, :] - d[:, enos] / v)
        out[:, k] = np.max(late, axis=1, initial=-math.inf)
    lws = [i for i, nd in enumerate(mission.nodes) if nd.type is NodeType.LW]
    with np.errstate(invalid="ignore"):
        late = np.where(np.isinf(d[:, lws]), -math.inf, windows[lws, 1][None, :] - d[:, lws] / v)
    out[:, -1] = np.max(late, axis=1)
    return out


def _prune_value(ctx: _Ctx, h: float, b: float) -> float:
    """The estimate the pruning rule adds to g: h with the paper's rules, else the bound b."""
    return h if ctx.strat.paper_rules else b


def _anchor(ctx: _Ctx, legs: tuple[Leg, ...], sol: SpeedSolution
            ) -> tuple[float, float, float, float]:
    """(g_lb, P_max, P_min, earliest arrival) of a node after its speeds are optimised (module
    docstring): g less its Frank-Wolfe gap, a relative tolerance and the turn cut's first-order
    cost at its end; the survival and time bounds with that cut taken off its last leg."""
    m, t = ctx.mission, ctx.tables
    e = sol.data.exposure_per_s
    lo = sol.problem.lo_s
    end = legs[-1].node
    prev = legs[-2].node if len(legs) > 1 else m.index[ctx.state.node_id]
    cut = float(t.cut_end_m[prev, end])
    p0 = ctx.state.p_alive
    p_max = p0 * math.exp(-max(float(e @ lo) - float(e[-1]) * cut / t.fast_gs_mps, 0.0))
    p_min = p0 * math.exp(-float(e @ sol.problem.hi_s))
    g_lb = sol.g - max(sol.gap, 0.0) - 1e-6 * max(1.0, abs(sol.g))
    if t.line is None:  # the turn's cut at the end, at its largest (the line graph has its own)
        g_lb -= (t.marginal_cost_per_m + m.costs.price * p0 * float(e[-1]) / t.slow_gs_mps) * cut
    arrive = 0.0
    win_lo = sol.data.window_lo_s
    n = len(lo)
    for k in range(n):
        d = float(lo[k]) - (cut / t.fast_gs_mps if k == n - 1 else 0.0)
        arrive = max(arrive + d, float(win_lo[k]))
    return g_lb, p_max, p_min, arrive


def _child_lower(ctx: _Ctx, u: _Node, leg: Leg):
    """Before optimising: (g_lb of the child, survival bounds, observed, pending, profit sent)
    from the parent's bounds and the new leg's least cost; None when not available (the first
    leg of a replan that splits an observation)."""
    m, t = ctx.mission, ctx.tables
    i = u.legs[-1].node if u.legs else m.index[ctx.state.node_id]
    if not u.legs and ctx.state.observing is not None:
        return None
    j = leg.node
    key = (i, j, leg.bypass)
    e = ctx.cache.get(key)
    if e is None:
        e = ctx.cache[key] = _arc_entry(m, ctx.state, i, j, leg.bypass)
    if u.sol is not None:
        observed, pending = u.sol.data.observed, u.sol.data.untransmitted
    else:
        observed, pending = ctx.state.pending | ctx.state.done, ctx.state.pending
    ob, transmits = e[6], e[7]
    if ob is not None and ob not in observed:
        observed, pending = observed | {ob}, pending | {ob}
    sent = 0.0
    if transmits and pending:
        sent = sum(ctx.profit[o] for o in pending)
        pending = frozenset()
    length = float(t.lb_ground_m[i, j])
    lo = length / t.fast_gs_mps
    level = m.nodes[i].pos_m[2] == m.nodes[j].pos_m[2]
    rate_lo = e[3] if level else 0.0
    p_max = u.p_max * math.exp(-rate_lo * lo)
    ground_hi = float(m.arcs.bypass_ground_m[i, j] if leg.bypass else m.arcs.ground_m[i, j])
    hi = ground_hi / t.slow_gs_mps
    p_min = u.p_min * math.exp(-(e[3] if level else ctx.lam_sum) * hi)
    c = m.costs
    if t.line is None:
        leg_lb = float(t.arc_cost[i, j])
    else:  # the turn at i cuts the new leg (its q) and the prefix's last leg (its μ)
        lg = t.line
        a = int(lg.arc_id[i, j])
        leg_lb = float(lg.cost[a])
        if u.legs:
            prev = u.legs[-2].node if len(u.legs) > 1 else m.index[ctx.state.node_id]
            s = lg.cut(prev, i, j)
            leg_lb -= s * (float(lg.q[a]) + float(lg.mu[lg.arc_id[prev, i]]))
    g_lb = (u.g_lb + leg_lb - sent * p_max
            + c.price * u.p_min * (1.0 - math.exp(-rate_lo * lo)))
    win = ctx.windows_rel[j]
    arrive = max(u.t_min + lo, float(win[0]))
    return g_lb, (p_max, p_max, p_min), observed, pending, arrive, arrive > win[1] + 1e-6


def _count(ctx: _Ctx, key: str, estimate: float = 0.0) -> None:
    if estimate == math.inf:  # no landing can be reached from there: not a pruning by BOUND
        key = "no_landing_ahead"
    ctx.stats[key] = ctx.stats.get(key, 0) + 1


def _offer_landing(ctx: _Ctx, child: _Node) -> None:
    if child.g < ctx.bound:
        ctx.bound = child.g
        ctx.best = child
        now = ctx.elapsed()
        if "first_time_s" not in ctx.stats:
            ctx.stats["first_time_s"], ctx.stats["first_g"] = now, child.g
        ctx.stats["best_time_s"], ctx.stats["best_g"] = now, child.g


def _optimise(ctx: _Ctx, legs, parent: SpeedSolution | None, *, warm_s=None) -> SpeedSolution:
    ctx.stats["fw_calls"] = ctx.stats.get("fw_calls", 0) + 1
    t = time.perf_counter()
    sol = optimise_speeds(ctx.mission, ctx.state, ctx.perf, legs, parent=parent, warm_s=warm_s,
                          cache=ctx.cache, **ctx.fw_opts)
    ctx.longest_step_s = max(ctx.longest_step_s, time.perf_counter() - t)
    ctx.stats["fw_iterations"] = ctx.stats.get("fw_iterations", 0) + sol.iterations
    return sol


def _fast_first(ctx: _Ctx, root: _Node) -> None:
    """Method F: depth-first on fixed-speed estimates, limited developments, then optimise."""
    m = ctx.mission
    developed = 0
    root.fixed = fixed_speed.root(ctx.state)

    def estimate_full(legs):  # fallback when a window needs the prefix re-timed
        data = path_data(m, ctx.state, legs, cache=ctx.cache)
        prob, _ = freeze(data, m, ctx.state, ctx.perf, None, cache=ctx.cache)
        if prob is None:
            return None
        poly = chain_polytope(prob.lo_s, prob.hi_s, data.window_lo_s, data.window_hi_s)
        if poly is None:
            return None
        gs = ctx.tables.econ_tas_mps + data.along_mps
        target = data.ground_m / np.maximum(gs, ctx.settings.f_min_ground_speed_mps)
        t = feasible_near(poly, target)
        terms = breakdown(prob, t)
        if terms.fuel_kg > prob.fuel_budget_kg:
            return None
        return terms.g, t

    landings: list[_Node] = []  # fixed-speed landing paths found within the limit

    def offer(child: _Node) -> bool:
        sol = _optimise(ctx, child.legs, None, warm_s=child.warm_s)
        if sol.status is Status.OPTIMAL and sol.g < ctx.bound:
            child.sol, child.g = sol, sol.g
            _offer_landing(ctx, child)
            return True
        return False

    def rec(node: _Node) -> None:
        nonlocal developed
        if developed >= ctx.strat.f_max_developments or ctx.out_of_time():
            return
        developed += 1
        cands = []
        u = node.legs[-1].node if node.legs else m.index[ctx.state.node_id]
        kids = list(_children(ctx, node))
        fxs = [None] * len(kids)
        if node.fixed is not None and kids:  # every child's fixed-speed leg in one fuel call
            fxs = fixed_speed.extend_many(m, ctx.state, ctx.perf, ctx.cache,
                                          ctx.tables.econ_tas_mps, node.fixed, u,
                                          tuple((leg.node, leg.bypass) for leg, _ in kids))
        for (leg, used), fx in zip(kids, fxs, strict=True):
            legs = (*node.legs, leg)
            if fx is not None:
                est = fx.g, np.array(fx.durations_s)
            else:
                est = estimate_full(legs)
                if est is None:
                    continue
            child = _Node(legs, None, est[0], 0.0, used, node.visited | {leg.node})
            child.warm_s, child.fixed = est[1], fx
            if m.nodes[leg.node].type is NodeType.LW:
                cfg = ctx.settings
                if child.g < (landings[0].g if landings else ctx.bound + cfg.f_landing_slack_rel
                              * abs(ctx.bound) + cfg.f_landing_slack_money):
                    landings.insert(0, child)  # best fixed-speed landing first
                    if ctx.best is None:
                        offer(child)  # anytime: the first landing is optimised at once
                continue
            if ctx.strat.paper_rules:
                child.h = _h(ctx, legs, None, used, fixed=fx, visited=child.visited,
                             want_bound=False)[0]
            else:  # F steers by the relaxed route problem: a first plan near the optimum
                p = ctx.state.p_alive * math.exp(-fx.exposure) if fx is not None else 1.0
                child.h = _h(ctx, legs, None, used, fixed=fx, visited=child.visited,
                             p_bounds=(p, p, p), want_h=False)[1]
            cands.append(child)
        cands.sort(key=lambda c: c.g + c.h)
        for child in cands:
            if landings and child.g + child.h >= landings[0].g:
                continue  # E1 on the fixed-speed estimates
            rec(child)

    rec(root)
    # optimise the best fixed-speed landing (the next ones if it fails)
    for k, child in enumerate(landings[:ctx.settings.f_landings_optimised]):
        if k and ctx.out_of_time():
            return  # the wall-time budget allows one more speed optimisation, not more
        if child.sol is not None or offer(child):
            return


def search(
    mission: Mission,
    state: PlanState,
    perf: PerformanceModel,
    strategy: Strategy | str = "FH2E1R4",
    *,
    budget_nodes: int | None = None,
    budget_s: float | None = None,
    bound0: float = 0.0,
    fw_gap_rel_tol: float = 1e-5,
    final_gap_rel_tol: float = 1e-9,
    fw_max_iter: int = 500,
    fw_variant: str = "pairwise",
    settings: SearchSettings = DEFAULT_SEARCH_SETTINGS,
) -> SearchResult:
    """Best plan from state to a landing waypoint under the strategy, anytime within the budgets."""
    strat = parse_strategy(strategy) if isinstance(strategy, str) else strategy
    t0 = time.perf_counter()
    if budget_s is not None:
        _precompute_within(mission, budget_s, t0)
    fw_opts = dict(gap_rel_tol=fw_gap_rel_tol, max_iter=fw_max_iter, variant=fw_variant)
    ctx, root = _context(mission, state, perf, strat, fw_opts=fw_opts, t0=t0, bound0=bound0,
                         settings=settings,
                         deadline=math.inf if budget_s is None else t0 + budget_s)
    if strat.fast_first:
        _fast_first(ctx, root)
    counter = itertools.count()
    heap_mode = strat.ordering in (3, 4)
    p_list: list = [(strat.key(root.g, root.h), 0, next(counter), root)] if heap_mode else [root]
    developed = 0
    completed = out_of_time = False
    while not out_of_time:
        if not p_list:
            completed = True
            break
        if budget_nodes is not None and developed >= budget_nodes:
            break
        if ctx.out_of_time():
            break
        u = heapq.heappop(p_list)[-1] if heap_mode else p_list.pop()
        if u.legs and strat.prunes(u.g if strat.paper_rules else u.g_lb, u.prune_h,
                                   ctx.bound):
            _count(ctx, 'pruned_in_p', u.prune_h)
            continue
        developed += 1
        kids = []
        for leg, used in _children(ctx, u):
            if ctx.out_of_time():
                out_of_time = True  # a development on a large mission can take long
                break
            legs = (*u.legs, leg)
            is_lw = mission.nodes[leg.node].type is NodeType.LW
            visited = u.visited | {leg.node}
            pre = _child_lower(ctx, u, leg)
            if pre is not None and pre[5] and ctx.best is not None:
                _count(ctx, 'window_before_fw')  # its window closes before it can be reached
                continue
            if pre is not None:
                if is_lw:  # without an incumbent, optimised anyway: its failure is the reason
                    if ctx.best is not None and pre[0] >= ctx.bound:
                        _count(ctx, 'pruned_before_fw')
                        continue
                else:
                    h_pre, b_pre = _h(ctx, legs, None, used, visited=visited, p_bounds=pre[1],
                                      observed=pre[2], pend_ids=pre[3], t_min=pre[4],
                                      want_h=False)  # the paper's rules compute h anyway
                    est = _prune_value(ctx, h_pre, b_pre)
                    if strat.prunes(pre[0], est, ctx.bound):
                        _count(ctx, 'pruned_before_fw', est)
                        continue
            sol = _optimise(ctx, legs, u.sol)
            if sol.status is not Status.OPTIMAL:
                book = ctx.lw_failures if is_lw else ctx.other_failures
                book[sol.status] = book.get(sol.status, 0) + 1
                continue
            child = _Node(legs, sol, sol.g, 0.0, used, visited)
            if is_lw:
                ctx.lw_failures["reached"] = ctx.lw_failures.get("reached", 0) + 1
                _count(ctx, 'landings')
                _offer_landing(ctx, child)
                continue
            child.g_lb, child.p_max, child.p_min, child.t_min = _anchor(ctx, legs, sol)
            child.h, b = _h(ctx, legs, sol, used, visited=visited,
                            p_bounds=(sol.terms.p_alive_end, child.p_max, child.p_min),
                            t_min=child.t_min)
            child.prune_h = _prune_value(ctx, child.h, b)
            if strat.prunes(child.g_lb if not strat.paper_rules else child.g, child.prune_h,
                            ctx.bound):
                _count(ctx, 'pruned_after_fw', child.prune_h)
                continue
            kids.append(child)
        if heap_mode:
            for c in kids:
                heapq.heappush(p_list, (strat.key(c.g, c.h), -len(c.legs), next(counter), c))
        else:
            kids.sort(key=lambda c: strat.key(c.g, c.h), reverse=True)
            p_list.extend(kids)  # best child ends on top of the stack
    st = ctx.stats

    def stats() -> SearchStats:  # end time taken when called: after the polish, when one runs
        return SearchStats(st.get("first_time_s", math.nan), st.get("first_g", math.nan),
                           st.get("best_time_s", math.nan), st.get("best_g", math.nan),
                           ctx.elapsed(), developed, st.get("fw_calls", 0),
                           st.get("fw_iterations", 0), completed, ctx.longest_step_s)

    if ctx.best is None:
        status, reason = _failure(ctx)
        if not completed:  # stopped by a budget, not by an empty P
            reason = (f"the search budget ran out before a plan was found ({developed} nodes "
                      f"developed); {reason}")
        return SearchResult(status, None, stats(), reason, strat.name)
    best = ctx.best
    if budget_s is None or ctx.elapsed() < budget_s:  # a timed search keeps its plan unpolished
        polished = optimise_speeds(mission, state, perf, best.legs, warm_active=best.sol.active,
                                   warm_s=best.sol.durations_s, cache=ctx.cache,
                                   gap_rel_tol=final_gap_rel_tol,
                                   max_iter=settings.polish_iter_factor * fw_max_iter,
                                   variant=fw_variant)
        if polished.status is Status.OPTIMAL and polished.g <= best.sol.g:
            best = _Node(best.legs, polished, polished.g, 0.0, best.used, best.visited)
    return SearchResult(Status.OPTIMAL if completed else Status.FEASIBLE, _plan(ctx, best),
                        stats(), "", strat.name)


#: Kinds of entries of a search's per-arc cache that depend on the paths optimised before (an
#: arc's own best TAS, kept the first time the arc ends a path: `planner.speed`): another
#: search, which optimises other paths first, must not inherit them.
PATH_DEPENDENT_ENTRIES = ("leg_tas",)


def _per_arc_cache(mission: Mission, state: PlanState, perf: PerformanceModel) -> dict:
    """A search's per-arc cache (arc scalars, speed bands, turn cuts, zones near: functions of
    the mission, the state and the model), seeded with the entries of the last search of the
    same mission from the same state (every field equal) with the same model, less the
    path-dependent ones (`PATH_DEPENDENT_ENTRIES`)."""
    holder = kept_for_mission(mission, "per_arc", (id(perf), state), perf, lambda: [{}])
    cache = {k: v for k, v in holder[0].items() if k[0] not in PATH_DEPENDENT_ENTRIES}
    holder[0] = cache  # filled by this search, for the next one
    return cache


def _context(mission: Mission, state: PlanState, perf: PerformanceModel, strat: Strategy, *,
             fw_opts: dict, t0: float, bound0: float = 0.0,
             settings: SearchSettings = DEFAULT_SEARCH_SETTINGS, deadline: float = math.inf
             ) -> tuple[_Ctx, _Node]:
    """The search's context (tables, route bound, caches) and its root node."""
    tables, route = search_tables(mission, state, perf, bypass=strat.bypass,
                                  time_s=LINE_GRAPH_SHARE * (deadline - t0))
    ctx = _Ctx(mission, state, perf, strat, tables, fw_opts, t0, bound0, settings=settings,
               cache=_per_arc_cache(mission, state, perf), route=route, deadline=deadline,
               lam_sum=sum(z.kill_rate_per_s for z in mission.zones),
               windows_rel=mission.windows_s - state.time_s,
               lw_nodes=np.array([i for i, nd in enumerate(mission.nodes)
                                  if nd.type is NodeType.LW]),
               objective_nodes=_objective_nodes(mission))
    ctx.latest_s = _latest_times(mission, tables, ctx.windows_rel, ctx.objective_nodes)
    sub_ids = {s.id: i for i, s in enumerate(mission.subsets)}
    ctx.sub_ids, ctx.profit = sub_ids, {ob.id: ob.profit for ob in mission.objectives}
    start = mission.index[state.node_id]
    used0 = frozenset(sub_ids[s] for s in state.used_subsets)
    if mission.subsets[mission.subset_of[start]].disjunctive:
        used0 |= {int(mission.subset_of[start])}
    root = _Node((), None, 0.0, 0.0, used0, frozenset({start}), p_max=state.p_alive,
                 p_min=state.p_alive)
    root.h, b = _h(ctx, (), None, used0, visited=root.visited)
    root.prune_h = _prune_value(ctx, root.h, b)
    return ctx, root


def node_bounds(ctx: _Ctx, legs: tuple[Leg, ...], sol: SpeedSolution, used: frozenset[int],
                visited: frozenset[int]) -> tuple[float, float]:
    """(g_lb, b) of the path legs with its optimised speeds sol: the search's pruning test on
    it is g_lb + b > BOUND (for the tests of admissibility)."""
    g_lb, p_max, p_min, t_min = _anchor(ctx, legs, sol)
    _, b = _h(ctx, legs, sol, used, visited=visited,
              p_bounds=(sol.terms.p_alive_end, p_max, p_min), t_min=t_min, want_h=False)
    return g_lb, b


def child_bounds(ctx: _Ctx, parent_legs: tuple[Leg, ...], parent_sol: SpeedSolution | None,
                 parent_used: frozenset[int], parent_visited: frozenset[int], leg: Leg
                 ) -> tuple[float, float] | None:
    """(g_lb, b) of the child parent_legs + leg before its speeds are optimised (the search's
    pre-Frank-Wolfe test), None when the search would not make the test."""
    u = _Node(parent_legs, parent_sol, math.nan, 0.0, parent_used, parent_visited,
              p_max=ctx.state.p_alive, p_min=ctx.state.p_alive)
    if parent_sol is not None:
        u.g_lb, u.p_max, u.p_min, u.t_min = _anchor(ctx, parent_legs, parent_sol)
    m = ctx.mission
    sj = int(m.subset_of[leg.node])
    used = parent_used | ({sj} if m.subsets[sj].disjunctive else set())
    pre = _child_lower(ctx, u, leg)
    if pre is None:
        return None
    legs = (*parent_legs, leg)
    _, b = _h(ctx, legs, None, used, visited=parent_visited | {leg.node}, p_bounds=pre[1],
              observed=pre[2], pend_ids=pre[3], t_min=pre[4], want_h=False)
    return pre[0], b


def _objective_nodes(mission: Mission) -> tuple:
    subs = {s.id: s for s in mission.subsets}
    return tuple((np.array([mission.index[x] for x in subs[ob.entry_subset].node_ids]),
                  np.array([mission.index[x] for x in subs[ob.exit_subset].node_ids]))
                 for ob in mission.objectives)


def _precompute_within(mission: Mission, budget_s: float, t0: float) -> None:
    """Build the mission's arc table inside the budget (its cost counts), or refuse the mission:
    above the size limit up front, or when the table is not done by PRECOMPUTE_SHARE of it."""
    n, k = mission.n_nodes, len(mission.zones)
    if n > MAX_WAYPOINTS or k > MAX_ZONES:
        raise MissionTooLargeError(f"mission of {n} waypoints and {k} danger zones is above "
                                   f"the planner's limit of {MAX_WAYPOINTS} waypoints and "
                                   f"{MAX_ZONES} zones (README, Planner: budgets and supported "
                                   "sizes)")
    try:
        mission.build_arcs(deadline=t0 + PRECOMPUTE_SHARE * budget_s)
    except PrecomputationTimeout as exc:
        raise MissionTooLargeError(
            f"mission of {n} waypoints and {k} danger zones: its arc table takes more than "
            f"{PRECOMPUTE_SHARE:.0%} of budget_s = {budget_s:g} s ({exc}); give a larger "
            f"budget_s or a budget in nodes") from None


def _failure(ctx: _Ctx) -> tuple[Status, str]:
    f = ctx.lw_failures
    if f.get("reached"):
        return Status.NOT_WORTH_FLYING, (f"{f['reached']} landing paths are admissible but none "
                                         f"has g below BOUND {ctx.bound:g}")
    pruned = sum(ctx.stats.get(k, 0) for k in ("pruned_after_fw", "pruned_in_p",
                                                 "pruned_before_fw"))
    if pruned:
        return Status.NOT_WORTH_FLYING, (f"{pruned} partial paths were pruned: their estimate "
                                         f"g + h cannot get below BOUND {ctx.bound:g}")
    start = ctx.mission.index[ctx.state.node_id]
    book = {k: v for k, v in f.items() if isinstance(k, Status)} or ctx.other_failures
    if not book or not math.isfinite(ctx.tables.dist_to_lw_m[start]):
        return Status.NO_LANDING_REACHABLE, "no path from the start reaches a landing waypoint"
    worst = max(book, key=lambda k: book[k])
    detail = ", ".join(f"{k.value}: {v}" for k, v in book.items())
    where = "to a landing waypoint" if book is not ctx.other_failures else "explored"
    return worst, f"every path {where} is infeasible (speed sub-problems: {detail})"


def _plan(ctx: _Ctx, node: _Node) -> Plan:
    m = ctx.mission
    ids = (ctx.state.node_id, *(m.nodes[lg.node].id for lg in node.legs))
    sol = node.sol
    vert = sol.problem.vertical_tas_mps if sol.problem is not None else None
    return Plan(ids, tuple(lg.bypass for lg in node.legs), tuple(float(t) for t in sol.durations_s),
                float(sol.g), float(sol.data.tx_profit.sum()),
                () if vert is None else tuple(float(v) for v in vert))
