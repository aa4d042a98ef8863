"""The paper's search (§3.1): lists P and Q, BOUND from 0, speeds optimised at every node.

Variants plug in through a Strategy: F (fast first admissible path), B (bypass children v′),
H1–H4 (estimates h), E1/E2 (pruning), R1–R4 (how children enter P). Anytime: a budget in developed
nodes or in wall time stops the loop and returns the best plan so far.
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
from planner.heuristics import HeuristicTables, build_tables, estimate
from planner.lmo import chain_polytope, feasible_near
from planner.mission import Mission, NodeType, PrecomputationTimeout
from planner.path_problem import freeze, path_data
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
    cache: dict = field(default_factory=dict)  # per-arc data and speed bands of this search
    sub_ids: dict = field(default_factory=dict)
    profit: dict = field(default_factory=dict)
    settings: SearchSettings = DEFAULT_SEARCH_SETTINGS

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0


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


def _h(ctx: _Ctx, legs: tuple[Leg, ...], sol: SpeedSolution | None, used: frozenset[int], *,
       fixed: fixed_speed.FixedSpeed | None = None, visited: frozenset[int] = frozenset()
       ) -> float:
    m = ctx.mission
    node = legs[-1].node if legs else m.index[ctx.state.node_id]
    if sol is not None:
        observed, pend_ids = sol.data.observed, sol.data.untransmitted
    elif fixed is not None:
        observed, pend_ids = fixed.observed, fixed.pending
    else:
        observed, pend_ids = ctx.state.pending | ctx.state.done, ctx.state.pending
    sub_ids = ctx.sub_ids
    here = int(m.subset_of[node])
    avail = tuple(k for k, ob in enumerate(m.objectives)
                  if ob.id not in observed and sub_ids[ob.exit_subset] not in used
                  and (sub_ids[ob.entry_subset] not in used or sub_ids[ob.entry_subset] == here))
    pending = sum(ctx.profit[o] for o in pend_ids)
    p0 = ctx.state.p_alive
    if sol is None:
        p_cur = p_max = p_min = p0 if fixed is None else p0 * math.exp(-fixed.exposure)
    else:
        e = sol.data.exposure_per_s
        p_cur = sol.terms.p_alive_end
        p_max = p0 * math.exp(-float(e @ sol.problem.lo_s))
        p_min = p0 * math.exp(-float(e @ sol.problem.hi_s))
    return estimate(ctx.strat.heuristic, m, ctx.tables, node=node, available=avail,
                    pending_profit=pending, p_alive=p_cur, p_alive_max=p_max, p_alive_min=p_min,
                    visited=visited)


def _count(ctx: _Ctx, key: str) -> None:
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
    sol = optimise_speeds(ctx.mission, ctx.state, ctx.perf, legs, parent=parent, warm_s=warm_s,
                          cache=ctx.cache, **ctx.fw_opts)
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
        if developed >= ctx.strat.f_max_developments:
            return
        developed += 1
        cands = []
        u = node.legs[-1].node if node.legs else m.index[ctx.state.node_id]
        for leg, used in _children(ctx, node):
            legs = (*node.legs, leg)
            fx = None
            if node.fixed is not None:
                fx = fixed_speed.extend(m, ctx.state, ctx.perf, ctx.cache,
                                        ctx.tables.econ_tas_mps, node.fixed, u, leg.node,
                                        leg.bypass)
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
            child.h = _h(ctx, legs, None, used, fixed=fx, visited=child.visited)
            cands.append(child)
        cands.sort(key=lambda c: c.g + c.h)
        for child in cands:
            if landings and child.g + child.h >= landings[0].g:
                continue  # E1 on the fixed-speed estimates
            rec(child)

    rec(root)
    # optimise the best fixed-speed landing (the next ones if it fails)
    for child in landings[:ctx.settings.f_landings_optimised]:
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
    tables = build_tables(mission, state, perf, bypass=strat.bypass)
    fw_opts = dict(gap_rel_tol=fw_gap_rel_tol, max_iter=fw_max_iter, variant=fw_variant)
    ctx = _Ctx(mission, state, perf, strat, tables, fw_opts, t0, bound0, settings=settings)
    sub_ids = {s.id: i for i, s in enumerate(mission.subsets)}
    ctx.sub_ids, ctx.profit = sub_ids, {ob.id: ob.profit for ob in mission.objectives}
    start = mission.index[state.node_id]
    used0 = frozenset(sub_ids[s] for s in state.used_subsets)
    if mission.subsets[mission.subset_of[start]].disjunctive:
        used0 |= {int(mission.subset_of[start])}
    root = _Node((), None, 0.0, 0.0, used0, frozenset({start}))
    root.h = _h(ctx, (), None, used0)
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
        if budget_s is not None and ctx.elapsed() >= budget_s:
            break
        u = heapq.heappop(p_list)[-1] if heap_mode else p_list.pop()
        if u.legs and strat.prunes(u.g, u.h, ctx.bound):
            _count(ctx, 'pruned_in_p')
            continue
        developed += 1
        kids = []
        for leg, used in _children(ctx, u):
            if budget_s is not None and ctx.elapsed() >= budget_s:
                out_of_time = True  # a development on a large mission can take long
                break
            legs = (*u.legs, leg)
            sol = _optimise(ctx, legs, u.sol)
            is_lw = mission.nodes[leg.node].type is NodeType.LW
            if sol.status is not Status.OPTIMAL:
                book = ctx.lw_failures if is_lw else ctx.other_failures
                book[sol.status] = book.get(sol.status, 0) + 1
                continue
            child = _Node(legs, sol, sol.g, 0.0, used, u.visited | {leg.node})
            if is_lw:
                ctx.lw_failures["reached"] = ctx.lw_failures.get("reached", 0) + 1
                _count(ctx, 'landings')
                _offer_landing(ctx, child)
                continue
            child.h = _h(ctx, legs, sol, used, visited=child.visited)
            if strat.prunes(child.g, child.h, ctx.bound):
                _count(ctx, 'pruned_after_fw')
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
                           st.get("fw_iterations", 0), completed)

    if ctx.best is None:
        status, reason = _failure(ctx)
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
    pruned = ctx.stats.get("pruned_after_fw", 0) + ctx.stats.get("pruned_in_p", 0)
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
