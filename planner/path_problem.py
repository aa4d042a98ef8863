"""Turn a path (state + legs) into the arrays of its speed sub-problem."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.leg_fuel import ground_speed_mps, leg_fuel_kg, tas_from_duration
from planner.mission import Mission
from planner.performance import PerformanceModel
from planner.plan import Leg, PlanState, Status


@dataclass(frozen=True)
class PathData:
    """Duration-independent data of a path; windows bound arrivals, relative to state time (s)."""

    nodes: tuple[int, ...]  # start node then each leg's destination
    bypass: tuple[bool, ...]
    ground_m: np.ndarray
    along_mps: np.ndarray
    cross_mps: np.ndarray
    alt_start_m: np.ndarray
    alt_end_m: np.ndarray
    exposure_per_s: np.ndarray  # Σ_k λ_k · (fraction of leg in zone k), 1/s
    window_lo_s: np.ndarray
    window_hi_s: np.ndarray
    tx_profit: np.ndarray  # profit transmitted on arrival at each leg's end
    untransmitted: frozenset[str]  # objectives observed but still pending at the path's end
    observed: frozenset[str]
    ends_landed: bool


def path_data(mission: Mission, state: PlanState, legs: tuple[Leg, ...]) -> PathData:
    """Geometry, windows and transmission events of the path from state.node_id along legs."""
    start = mission.index[state.node_id]
    arcs = mission.arcs
    nodes = (start, *tuple(lg.node for lg in legs))
    n = len(legs)
    ground, along, cross = np.empty(n), np.empty(n), np.empty(n)
    expo, lo, hi, tx = np.empty(n), np.empty(n), np.empty(n), np.zeros(n)
    lam = np.array([z.kill_rate_per_s for z in mission.zones])
    wind = np.asarray(mission.wind_mps, dtype=float)
    pending = set(state.pending)
    observed = set(state.pending) | set(state.done)
    profit = {ob.id: ob.profit for ob in mission.objectives}
    for k, lg in enumerate(legs):
        i, j = nodes[k], nodes[k + 1]
        if not arcs.exists[i, j]:
            raise ValueError(f"no arc {mission.nodes[i].id} -> {mission.nodes[j].id}")
        if lg.bypass:
            ground[k] = arcs.bypass_ground_m[i, j]
            frac = arcs.bypass_zone_frac[i, j]
        else:
            ground[k] = arcs.ground_m[i, j]
            frac = arcs.zone_frac[i, j]
        expo[k] = float(lam @ frac) if len(lam) else 0.0
        u = arcs.course[i, j]
        along[k] = float(wind @ u)
        cross[k] = float(wind[0] * u[1] - wind[1] * u[0])
        lo[k], hi[k] = mission.windows_s[j] - state.time_s
        ob = mission.objective_of_leg(i, j)
        if k == 0 and state.observing is not None and mission.nodes[j].type.value == "EXO":
            ob_id = state.observing
            exit_ok = any(o.id == ob_id and o.exit_subset == mission.subsets[
                mission.subset_of[j]].id for o in mission.objectives)
            if exit_ok and ob_id not in observed:
                pending.add(ob_id)
                observed.add(ob_id)
        if ob >= 0 and mission.objectives[ob].id not in observed:
            pending.add(mission.objectives[ob].id)
            observed.add(mission.objectives[ob].id)
        if mission.transmits(j) and pending:
            tx[k] = sum(profit[o] for o in pending)
            pending.clear()
    z = np.array([mission.nodes[x].pos_m[2] for x in nodes])
    return PathData(nodes, tuple(lg.bypass for lg in legs), ground, along, cross, z[:-1], z[1:],
                    expo, lo, hi, tx, frozenset(pending), frozenset(observed),
                    mission.nodes[nodes[-1]].type.value == "LW")


@dataclass(frozen=True)
class SpeedProblem:
    """Speed sub-problem with mass and climb time frozen per leg (the inner, smooth problem)."""

    data: PathData
    perf: PerformanceModel
    mass_kg: np.ndarray  # mid-leg mass
    climb_s: np.ndarray
    vs_mps: np.ndarray
    alt_climb_m: np.ndarray
    lo_s: np.ndarray  # duration bounds from the speed band
    hi_s: np.ndarray
    p_alive0: float
    price: float
    fuel_cost_per_kg: float
    time_cost_per_s: float
    fuel_budget_kg: float
    alt2_m: np.ndarray = None  # climb then level phase of every leg, stacked (2n) for one call
    mass2_kg: np.ndarray = None
    vs2_mps: np.ndarray = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "alt2_m", np.concatenate([self.alt_climb_m, self.data.alt_end_m]))
        object.__setattr__(self, "mass2_kg", np.concatenate([self.mass_kg, self.mass_kg]))
        object.__setattr__(self, "vs2_mps", np.concatenate([self.vs_mps, np.zeros(self.n)]))

    @property
    def n(self) -> int:
        """Number of legs."""
        return len(self.lo_s)


def freeze(
    data: PathData,
    mission: Mission,
    state: PlanState,
    perf: PerformanceModel,
    durations_s: np.ndarray | None,
    *,
    band_margin: float = 1e-4,
) -> tuple[SpeedProblem | None, Status]:
    """Freeze mass, climb time and speed band at reference durations (None: mid-band speeds)."""
    n = len(data.ground_m)
    m_start = state.mass_kg
    mass, climb, vs = np.empty(n), np.zeros(n), np.zeros(n)
    alt_c, lo, hi = np.empty(n), np.empty(n), np.empty(n)
    ref_fuel = np.zeros(n)
    for k in range(n):
        a0, a1 = float(data.alt_start_m[k]), float(data.alt_end_m[k])
        m_mid = m_start - 0.5 * ref_fuel[k]
        vmin0, vmax0 = perf.tas_limits_mps(a0, m_start)  # heaviest point of the leg binds
        vmin1, vmax1 = perf.tas_limits_mps(a1, m_start)
        vmin = max(vmin0, vmin1) * (1.0 + band_margin)
        vmax = min(vmax0, vmax1) * (1.0 - band_margin)
        if not vmax > vmin or not vmax > abs(data.cross_mps[k]):
            return None, Status.SPEED_BAND_EMPTY
        gmax = float(ground_speed_mps(np.array(vmax), data.along_mps[k], data.cross_mps[k]))
        gmin = float(ground_speed_mps(np.array(max(vmin, abs(data.cross_mps[k]))),
                                      data.along_mps[k], data.cross_mps[k]))
        if gmax <= 0:
            return None, Status.SPEED_BAND_EMPTY
        gmin = max(gmin, 1e-3 * gmax)
        lo[k], hi[k] = data.ground_m[k] / gmax, data.ground_m[k] / gmin
        t_ref = 0.5 * (lo[k] + hi[k]) if durations_s is None else float(durations_s[k])
        dz = a1 - a0
        alt_c[k] = 0.5 * (a0 + a1)
        if dz != 0:
            rate_fn = perf.climb_rate_mps if dz > 0 else perf.descent_rate_mps

            def slack(t_s: float, k=k, rate_fn=rate_fn, alt=alt_c[k], m=m_start, dz=dz) -> float:
                v = float(np.hypot(data.ground_m[k] / t_s - data.along_mps[k], data.cross_mps[k]))
                r = rate_fn(v, alt, m)
                return t_s - abs(dz) / r if r > 0 else -np.inf

            t_min = _shortest_leg_with_climb(slack, lo[k], hi[k])
            if t_min is None:
                return None, Status.SPEED_BAND_EMPTY
            lo[k] = min(t_min * (1.0 + band_margin), hi[k])
            t_use = min(max(t_ref, lo[k]), hi[k])
            v_use = float(np.hypot(data.ground_m[k] / t_use - data.along_mps[k],
                                   data.cross_mps[k]))
            rate = rate_fn(v_use, alt_c[k], m_start)
            vs[k] = rate if dz > 0 else -rate
            climb[k] = abs(dz) / rate
        mass[k] = m_mid
        if durations_s is not None:
            t = np.array([min(max(t_ref, lo[k]), hi[k])])
            v, dv = tas_from_duration(data.ground_m[k:k + 1], t, data.along_mps[k:k + 1],
                                      data.cross_mps[k:k + 1])
            f, _ = leg_fuel_kg(perf, t, v, dv, climb_s=climb[k:k + 1],
                               alt2_m=np.array([alt_c[k], data.alt_end_m[k]]),
                               mass2_kg=np.array([m_mid, m_mid]), vs2_mps=np.array([vs[k], 0.0]))
            mass[k] = m_start - 0.5 * float(f[0])
            m_start -= float(f[0])
    budget = state.fuel_kg - mission.reserve_fuel_kg
    c = mission.costs
    return SpeedProblem(data, perf, mass, climb, vs, alt_c, lo, hi, state.p_alive, c.price,
                        c.fuel_per_kg, c.time_per_s, budget), Status.OPTIMAL


def _shortest_leg_with_climb(slack, lo_s: float, hi_s: float, *, iters: int = 30) -> float | None:
    """Smallest duration in [lo, hi] whose speed still completes the altitude change (bisection)."""
    if slack(hi_s) < 0:
        return None
    if slack(lo_s) >= 0:
        return lo_s
    a, b = lo_s, hi_s
    for _ in range(iters):
        mid = 0.5 * (a + b)
        if slack(mid) >= 0:
            b = mid
        else:
            a = mid
    return b


def refreeze_needed(a: SpeedProblem, b: SpeedProblem, *, rel_tol: float) -> bool:
    """Whether frozen masses/climb times moved more than rel_tol between two freezes."""
    dm = float(np.max(np.abs(a.mass_kg - b.mass_kg) / b.mass_kg, initial=0.0))
    dc = float(np.max(np.abs(a.climb_s - b.climb_s) / np.maximum(b.climb_s, 1.0), initial=0.0))
    return max(dm, dc) > rel_tol and math.isfinite(dm)
