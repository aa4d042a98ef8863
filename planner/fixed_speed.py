"""Method F's fixed-speed path estimate, extended one leg at a time (O(1) per child).

Each leg is flown at the economy airspeed, clipped to its speed band and stretched or shortened
to meet its arrival window with the prefix left as it is; g is accumulated term by term exactly
as the criterion counts it (profits × survival at transmission, loss, fuel, time).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.leg_band import leg_band
from planner.leg_fuel import leg_fuel_kg, leg_speeds, tas_from_duration
from planner.mission import Mission
from planner.observations import Ledger, advance, observation
from planner.path_problem import _arc_entry
from planner.performance import PerformanceModel, profile_rate_mps
from planner.plan import PlanState


@dataclass(frozen=True)
class FixedSpeed:
    """A fixed-speed prefix: durations (s), time from the state (s), mass and fuel (kg), ∫λ dt."""

    durations_s: tuple[float, ...]
    time_s: float
    mass_kg: float
    fuel_kg: float
    exposure: float
    g: float
    ledger: Ledger  # observations pending and made

    @property
    def pending(self) -> frozenset[str]:
        """Objectives observed, not yet transmitted."""
        return frozenset(self.ledger.pending)

    @property
    def observed(self) -> frozenset[str]:
        """Objectives observed (transmitted or not) or done before the planning state."""
        return self.ledger.observed


def root(state: PlanState) -> FixedSpeed:
    """The empty prefix at the planning state."""
    return FixedSpeed((), 0.0, state.mass_kg, 0.0, 0.0, 0.0,
                      Ledger.start(state.pending, state.done))


def extend(
    mission: Mission, state: PlanState, perf: PerformanceModel, cache: dict, econ_tas_mps: float,
    prev: FixedSpeed, i: int, j: int, bypass: bool,
) -> FixedSpeed | None:
    """prev plus leg i→j (bypass variant or not); None when band, window or fuel forbid it."""
    return extend_many(mission, state, perf, cache, econ_tas_mps, prev, i, ((j, bypass),))[0]


def extend_many(
    mission: Mission, state: PlanState, perf: PerformanceModel, cache: dict, econ_tas_mps: float,
    prev: FixedSpeed, i: int, legs: tuple[tuple[int, bool], ...],
) -> list[FixedSpeed | None]:
    """`extend` of prev by each leg i→j of `legs` ((j, bypass) pairs), their fuel in one model
    call: the legs' phases are rows of one array, each computed by the same operations as
    alone (the models' array paths are row by row), so each result is `extend`'s."""
    ready = [_leg_inputs(mission, state, perf, cache, econ_tas_mps, prev, i, j, bypass)
             for j, bypass in legs]
    rows = [r for r in ready if r is not None]
    if not rows:
        return [None] * len(ready)
    n = len(rows)
    cols = list(zip(*(r[1] for r in rows), strict=True))  # per field, the rows' values
    dur, tas, dv, climb, alt_c, a1, vs, vtas, dvv = (np.array(c, dtype=float) for c in cols)
    split = np.isfinite(vtas)
    m_ref = np.full(n, prev.mass_kg)  # an estimate: the leg's fuel at its start mass
    vert = ({} if not split.any() else
            {"vertical_tas_mps": np.where(split, vtas, tas),
             "dvertical_dt": np.where(split, dvv, dv)})
    f, _ = leg_fuel_kg(perf, dur, tas, dv, climb_s=climb,
                       alt2_m=np.concatenate([alt_c, a1]), mass2_kg=np.concatenate([m_ref, m_ref]),
                       vs2_mps=np.concatenate([vs, np.zeros(n)]), **vert)
    fuel = iter(f.tolist())
    return [None if r is None else _finish(mission, state, prev, r[0], next(fuel))
            for r in ready]


def _leg_inputs(mission: Mission, state: PlanState, perf: PerformanceModel, cache: dict,
                econ_tas_mps: float, prev: FixedSpeed, i: int, j: int, bypass: bool):
    """(the arc's entry, duration s, TAS and d TAS/d duration, climb s, its altitude m, end
    altitude m, climb rate m/s, vertical TAS and its derivative: NaN when not split) of leg
    i→j after prev, its fuel not yet computed; None when band or window forbid it."""
    key = (i, j, bypass)
    e = cache.get(key)
    if e is None:
        e = cache[key] = _arc_entry(mission, state, i, j, bypass)
    ground, along, cross, _, win_lo, win_hi = e[:6]
    a0, a1 = mission.nodes[i].pos_m[2], mission.nodes[j].pos_m[2]
    bkey = ("band", i, j, bypass)
    band = cache.get(bkey)
    if bkey not in cache:
        masses = (state.mass_kg,
                  state.mass_kg - max(state.fuel_kg - mission.reserve_fuel_kg, 0.0))
        band = cache[bkey] = leg_band(a0, a1, ground, along, cross, perf, masses,
                                      speed_reserve_frac=mission.speed_reserve_frac)
    if band is None:
        return None
    lo, hi = band.lo_s, band.hi_s
    gs = along + math.sqrt(max(econ_tas_mps**2 - cross**2, 0.0))
    t = min(max(ground / max(gs, 1.0), lo), hi)
    arrive = prev.time_s + t
    if arrive < win_lo:
        t = min(hi, t + win_lo - arrive)
    elif arrive > win_hi:
        t = max(lo, t - (arrive - win_hi))
    arrive = prev.time_s + t
    if arrive < win_lo - 1e-9 or arrive > win_hi + 1e-9:
        return None
    dur = np.array([t])
    tas, dv = tas_from_duration(np.array([ground]), dur, np.array([along]), np.array([cross]))
    dz, alt_c = a1 - a0, 0.5 * (a0 + a1)
    climb, vs = 0.0, 0.0
    if dz != 0:
        rate = profile_rate_mps(perf, band.vertical_tas_mps if band.split else float(tas[0]),
                                a0, a1, prev.mass_kg)[0]
        if not rate > 0:
            return None
        climb, vs = min(abs(dz) / rate, t), (rate if dz > 0 else -rate)
    vtas, dvv = math.nan, math.nan
    if band.split:
        tas, dv, vt, dvt = leg_speeds(np.array([ground]), dur, np.array([along]),
                                      np.array([cross]), np.array([climb]),
                                      np.array([band.vertical_tas_mps]))
        vtas, dvv = float(vt[0]), float(dvt[0])
    return (e, t, arrive), (t, float(tas[0]), float(dv[0]), climb, alt_c, a1, vs, vtas, dvv)


def _finish(mission: Mission, state: PlanState, prev: FixedSpeed, entry: tuple,
            fuel: float) -> FixedSpeed | None:
    """The prefix prev plus the leg of `entry` ((arc entry, duration s, arrival s)) burning
    `fuel` kg; None when the fuel budget forbids it."""
    e, t, arrive = entry
    _, _, _, expo_rate, _, _, ob_id, transmits, from_sub, to_sub = e
    if prev.fuel_kg + fuel > state.fuel_kg - mission.reserve_fuel_kg:
        return None
    if not prev.durations_s and state.observing is not None:  # the rest of a split observation
        ob_id = observation(mission.objectives, from_sub, to_sub, state.observing)
    ledger, sent = advance(prev.ledger, ob_id, transmits)
    expo = prev.exposure + expo_rate * t
    p_prev = state.p_alive * math.exp(-prev.exposure)
    p = state.p_alive * math.exp(-expo)
    c = mission.costs
    g = prev.g + c.price * (p_prev - p) + c.fuel_per_kg * fuel + c.time_per_s * t
    if sent:
        profit = {o.id: o.profit for o in mission.objectives}
        g -= sum(profit[o] for o in sent) * p
    return FixedSpeed((*prev.durations_s, t), arrive, prev.mass_kg - fuel, prev.fuel_kg + fuel,
                      expo, g, ledger)
