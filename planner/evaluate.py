"""Independent evaluator: recomputes a plan's geometry, fuel, survival, profits and violations.

It shares no code with the optimiser's fast path: zone exposure by sampling the leg, airspeed by
vector wind triangle, fuel by sub-stepped integration with mass decreasing, windows re-derived.
The observation and transmission rule is the criterion's definition, `planner.observations`, the
one the optimiser uses too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from scipy.optimize import brentq

from planner.flight_path import leg_lengths_m, start_turn
from planner.geometry import flown_detour
from planner.mission import Mission, NodeType
from planner.observations import Ledger, visit
from planner.performance import PerformanceModel, profile_rate_mps
from planner.plan import Plan, PlanState


@dataclass(frozen=True)
class Evaluation:
    """Criterion g (money) and its terms; violations name the measured value and the limit."""

    g: float
    profit: float  # profit collected (transmitted), undiscounted
    expected_profit: float  # Σ profit · P_alive at transmission
    expected_loss: float
    fuel_kg: float
    duration_s: float
    p_alive_end: float
    arrival_s: tuple[float, ...]
    violations: tuple[str, ...]
    mass_end_kg: float = math.nan
    pending: frozenset[str] = frozenset()  # observed, not transmitted at the plan's end
    transmitted: frozenset[str] = frozenset()  # transmitted along the plan
    leg_fuel_kg: tuple[float, ...] = ()  # fuel of each leg
    leg_tas_mps: tuple[float, ...] = ()  # true airspeed of each leg (of its level phase)
    leg_climb_rate_mps: tuple[float, ...] = ()  # signed climb rate of each leg's vertical profile
    leg_vertical_tas_mps: tuple[float, ...] = ()  # TAS of each leg's climb or descent phase
    leg_climb_s: tuple[float, ...] = ()  # duration of each leg's climb or descent phase
    leg_vertical_fuel_kg: tuple[float, ...] = ()  # fuel of each leg's climb or descent phase
    # the climb-rate limit that flies each climb (the model's `climb_command_mps`, else the
    # rate itself; 0 for a leg that does not climb)
    leg_climb_command_mps: tuple[float, ...] = ()

    @property
    def feasible(self) -> bool:
        """No hard constraint violated."""
        return not self.violations


def _inside_fraction(p: np.ndarray, q: np.ndarray, centre: np.ndarray, r: float, n: int) -> float:
    """Fraction of segment p→q inside the ball: sign scan of |x(t) − c| − r, roots by brentq."""
    def h(t: float) -> float:
        return float(np.linalg.norm(p + t * (q - p) - centre)) - r

    ts = np.linspace(0.0, 1.0, n + 1)
    hs = np.array([h(t) for t in ts])
    cuts = [0.0]
    for a, b, ha, hb in zip(ts[:-1], ts[1:], hs[:-1], hs[1:], strict=True):
        if ha * hb < 0:
            cuts.append(brentq(h, a, b, xtol=1e-13))
    cuts.append(1.0)
    inside = 0.0
    for a, b in pairwise(cuts):
        if h(0.5 * (a + b)) < 0:
            inside += b - a
    return inside


def _ground_length_and_exposure(mission, i, j, bypass, samples):
    p = np.asarray(mission.nodes[i].pos_m, dtype=float)
    q = np.asarray(mission.nodes[j].pos_m, dtype=float)
    ground = math.hypot(q[0] - p[0], q[1] - p[1])
    length3 = float(np.linalg.norm(q - p))
    parts = []
    for z in mission.zones:
        c = np.asarray(z.centre_m, dtype=float)
        frac = _inside_fraction(p, q, c, z.radius_m, samples)
        ends_out = np.linalg.norm(p - c) > z.radius_m and np.linalg.norm(q - c) > z.radius_m
        parts.append((z, frac, ends_out))
    if bypass:
        for z, frac, ends_out in parts:
            if ends_out and frac > 0:
                chord = frac * length3
                ground += 2.0 * z.radius_m * math.asin(min(1.0, chord / (2.0 * z.radius_m)))
                ground -= frac * math.hypot(q[0] - p[0], q[1] - p[1])
        kept = [(z, frac) for z, frac, ends_out in parts if not ends_out]
        base = math.hypot(q[0] - p[0], q[1] - p[1])
        expo = sum(z.kill_rate_per_s * frac * base / ground for z, frac in kept)
    else:
        expo = sum(z.kill_rate_per_s * frac for z, frac, _ in parts)
    return ground, expo, p, q


def _profile_exposure_rate(mission: Mission, p: np.ndarray, q: np.ndarray, climb_frac: float,
                           samples: int, *, time_frac: float) -> float:
    """Σ λ · (time fraction inside) of a leg flown climb-first: to q's altitude over the first
    `climb_frac` of the ground track in the first `time_frac` of its time, then level (sampled
    sign scans, as for straight legs)."""
    c = p + climb_frac * (q - p)
    c[2] = q[2]
    rate = 0.0
    for z in mission.zones:
        centre = np.asarray(z.centre_m, dtype=float)
        inside = (time_frac * _inside_fraction(p, c, centre, z.radius_m, samples)
                  + (1.0 - time_frac) * _inside_fraction(c, q, centre, z.radius_m, samples))
        rate += z.kill_rate_per_s * inside
    return rate


def _split_leg(perf: PerformanceModel, mission: Mission, u: np.ndarray, wind: np.ndarray,
               p: np.ndarray, q: np.ndarray, ground: float, dur: float, mass: float,
               v_vert: float, rel_tol: float, where: str):
    """A leg whose climb or descent is flown at its own TAS v_vert: (level TAS m/s, signed
    vertical speed m/s, vertical phase s, its share of the ground, violations). The vertical
    phase's TAS must lie above both ends' minimum speeds and below the maximum level speed of
    both ends for a climb, of its top (start) for a descent; the level TAS in the end's band."""
    viol = []
    dz = float(q[2] - p[2])
    vmins = [perf.tas_limits_mps(float(a), mass)[0] for a in (p[2], q[2])]
    tops = (p[2],) if dz < 0 else (p[2], q[2])
    vmax = min(perf.tas_limits_mps(float(a), mass)[1] for a in tops) * (
        1.0 - mission.speed_reserve_frac)
    if v_vert < max(vmins) * (1 - rel_tol) or v_vert > vmax * (1 + rel_tol):
        viol.append(f"{where}: vertical-phase tas {v_vert:.3f} m/s outside [{max(vmins):.3f}, "
                    f"{vmax:.3f}]")
    rate = profile_rate_mps(perf, v_vert, float(p[2]), float(q[2]), mass)[0]
    climb_s = abs(dz) / rate if rate > 0 else math.inf
    w_along = float(wind @ u)
    w_cross = float(wind[0] * u[1] - wind[1] * u[0])
    gs_vert = w_along + math.sqrt(max(v_vert * v_vert - w_cross * w_cross, 0.0))
    level_m, level_s = ground - gs_vert * climb_s, dur - climb_s
    if not (level_m > 0 and level_s > 0):
        viol.append(f"{where}: altitude change needs {climb_s:.1f} s and "
                    f"{gs_vert * climb_s:.0f} m, leg lasts {dur:.1f} s over {ground:.0f} m")
        return v_vert, math.copysign(rate, dz), min(climb_s, dur), 1.0, viol
    tas = float(np.hypot(*((level_m / level_s) * u - wind)))
    lo, hi = perf.tas_limits_mps(float(q[2]), mass)
    hi *= 1.0 - mission.speed_reserve_frac
    if tas < lo * (1 - rel_tol) or tas > hi * (1 + rel_tol):
        viol.append(f"{where}: level tas {tas:.3f} m/s outside [{lo:.3f}, {hi:.3f}] at "
                    f"{q[2]:.0f} m")
    return tas, math.copysign(rate, dz), climb_s, gs_vert * climb_s / ground, viol


def _flown_path_lengths(mission: Mission, state: PlanState, idx: list[int],
                        bypass: tuple[bool, ...]):
    """Each plan leg's length along the path flown (m): the polyline of the nodes, with a
    flown detour's vertices on bypassed legs, fly-by turns at every interior point and the
    start turn from the state's course; each leg's straight polyline length; its detour."""
    radius = mission.turn_radius_m
    pos = [np.asarray(mission.nodes[i].pos_m, dtype=float) for i in idx]
    full, owner, detours = [pos[0][:2].copy()], [], []
    for k in range(len(idx) - 1):
        det = (flown_detour(pos[k], pos[k + 1], mission.zones, radius)
               if bypass[k] and mission.flown_bypass else None)
        detours.append(det)
        for pt in (det.points_en[1:] if det is not None else [pos[k + 1][:2]]):
            full.append(np.asarray(pt, dtype=float))
            owner.append(k)
    full_arr = np.array(full)
    seg = np.hypot(*np.diff(full_arr, axis=0).T)
    extra = 0.0
    if len(idx) > 1 and state.course_rad is not None and radius > 0.0:
        st = start_turn(state.course_rad, full_arr[1] - full_arr[0], radius)
        extra = st.length_m - st.straight_m
        full_arr[0] = full_arr[0] + np.asarray(st.exit_en)
    lengths = leg_lengths_m(full_arr, radius) if len(full_arr) > 1 else np.zeros(0)
    if len(lengths):
        lengths[0] += extra
    owner_arr = np.array(owner, dtype=int)
    n = len(idx) - 1
    flown = np.array([float(lengths[owner_arr == k].sum()) for k in range(n)])
    geo = np.array([float(seg[owner_arr == k].sum()) for k in range(n)])
    return flown, geo, detours


def _windows(mission: Mission) -> list[tuple[float, float]]:
    sub_of = {nid: s.id for s in mission.subsets for nid in s.node_ids}
    out = []
    for nd in mission.nodes:
        lo, hi = nd.window_s
        for ob in mission.objectives:
            if sub_of[nd.id] in (ob.entry_subset, ob.exit_subset):
                lo, hi = max(lo, ob.window_s[0]), min(hi, ob.window_s[1])
        out.append((lo, hi))
    return out


def evaluate(
    mission: Mission,
    perf: PerformanceModel,
    state: PlanState,
    plan: Plan,
    *,
    samples: int = 200,
    fuel_substeps: int = 16,
    rel_tol: float = 1e-6,
    require_landing: bool = True,
) -> Evaluation:
    """Recompute everything about plan flown from state; infeasibility is reported, not raised."""
    viol: list[str] = []
    idx = [mission.index[n] for n in plan.node_ids]
    if plan.node_ids[0] != state.node_id:
        viol.append(f"plan starts at {plan.node_ids[0]}, state is at {state.node_id}")
    wins = _windows(mission)
    sub_of = {nid: s for s in mission.subsets for nid in s.node_ids}
    wind = np.asarray(mission.wind_mps, dtype=float)
    t, mass, fuel_used, expo_total = state.time_s, state.mass_kg, 0.0, 0.0
    ledger = Ledger.start(state.pending, state.done)
    profit_of = {o.id: o.profit for o in mission.objectives}
    collected, expected = 0.0, 0.0
    sent: set[str] = set()
    arrivals = [t]
    leg_fuel, leg_tas, leg_vs, leg_vtas, leg_climb, leg_vfuel = [], [], [], [], [], []
    leg_command = []
    command = getattr(perf, "climb_command_mps", None)
    entered: list[str] = []
    flown_len, geo_len, detours = _flown_path_lengths(mission, state, idx, plan.bypass)
    for k, (i, j) in enumerate(pairwise(idx)):
        a_id, b_id = mission.nodes[i].id, mission.nodes[j].id
        s_i = sub_of[a_id]
        if sub_of[b_id].id not in s_i.successors:
            viol.append(f"leg {a_id}->{b_id}: {sub_of[b_id].id} is not a successor of {s_i.id}")
        entered.append(sub_of[b_id].id)
        dur = float(plan.durations_s[k])
        ground, expo_rate, p, q = _ground_length_and_exposure(
            mission, i, j, plan.bypass[k], samples)
        if detours[k] is not None:  # the flown detour: what it leaves of the zones it skirts
            straight = float(np.hypot(*(q[:2] - p[:2])))
            ground = flown_len[k]
            expo_rate = sum(z.kill_rate_per_s * _inside_fraction(
                p, q, np.asarray(z.centre_m, dtype=float), z.radius_m, samples) * straight / ground
                for z, skirted in zip(mission.zones, detours[k].detoured, strict=True)
                if not skirted)
        else:  # the turns at its ends (and a start turn) change the leg's length
            ground -= geo_len[k] - flown_len[k]
        u = (q[:2] - p[:2]) / math.hypot(*(q[:2] - p[:2]))
        dz = float(q[2] - p[2])
        alt_c = 0.5 * float(p[2] + q[2])
        v_vert = plan.vertical_tas_of(k)
        where = f"leg {a_id}->{b_id}"
        if math.isfinite(v_vert) and dz != 0:  # split: vertical phase at a TAS of its own
            tas, vs, climb_s, ground_frac, bad = _split_leg(
                perf, mission, u, wind, p, q, ground, dur, mass, v_vert, rel_tol, where)
            viol.extend(bad)
        else:
            v_vert = math.nan
            air = (ground / dur) * u - wind
            tas = float(np.hypot(*air))
            for alt in (p[2], q[2]):
                vmin, vmax = perf.tas_limits_mps(float(alt), mass)
                vmax *= 1.0 - mission.speed_reserve_frac
                if tas < vmin * (1 - rel_tol) or tas > vmax * (1 + rel_tol):
                    viol.append(f"{where}: tas {tas:.3f} m/s outside [{vmin:.3f}, "
                                f"{vmax:.3f}] at {alt:.0f} m")
            vs = (math.copysign(profile_rate_mps(perf, tas, float(p[2]), float(q[2]), mass)[0],
                                dz) if dz != 0 else 0.0)
            climb_s = abs(dz) / abs(vs) if vs != 0 else (0.0 if dz == 0 else math.inf)
            if climb_s > dur * (1 + rel_tol):
                viol.append(f"{where}: altitude change needs {climb_s:.1f} s, "
                            f"leg lasts {dur:.1f} s")
                climb_s = dur
            ground_frac = climb_s / dur
        if dz != 0 and not plan.bypass[k] and mission.zones:  # along the climb-first profile
            expo_rate = _profile_exposure_rate(mission, p, q, ground_frac, samples,
                                               time_frac=climb_s / dur)
        fuel_before = fuel_used
        v_phase = tas if math.isnan(v_vert) else v_vert
        if vs > 0 and command is not None:  # the limit that flies vs where it is set
            alt_set = profile_rate_mps(perf, v_phase, float(p[2]), float(q[2]), mass)[1]
            leg_command.append(float(command(vs, v_phase, alt_set, mass)))
        else:
            leg_command.append(max(vs, 0.0))
        for phase, (phase_s, alt, rate, v) in enumerate(((climb_s, alt_c, vs, v_phase),
                                                         (dur - climb_s, float(q[2]), 0.0, tas))):
            if phase == 1:
                leg_vfuel.append(fuel_used - fuel_before)
            h = phase_s / fuel_substeps
            for _ in range(fuel_substeps):  # midpoint rule on dm/dt = −ff(m)
                f1 = float(np.asarray(perf.fuel_flow_kg_s(np.array([v]), alt, mass, rate))[0])
                m_mid = mass - 0.5 * h * f1
                f2 = float(np.asarray(perf.fuel_flow_kg_s(np.array([v]), alt, m_mid, rate))[0])
                mass -= h * f2
                fuel_used += h * f2
        leg_vtas.append(v_phase)
        leg_climb.append(climb_s)
        leg_fuel.append(fuel_used - fuel_before)
        leg_tas.append(tas)
        leg_vs.append(vs)
        t += dur
        expo_total += expo_rate * dur
        arrivals.append(t)
        lo, hi = wins[j]
        if t < lo - 1e-6 or t > hi + 1e-6:
            viol.append(f"arrival at {b_id} at {t:.3f} s outside window [{lo}, {hi}] s")
        ledger, tx = visit(ledger, mission, i, j, observing=state.observing if k == 0 else None)
        if tx:
            p_tx = state.p_alive * math.exp(-expo_total)
            for o in tx:
                collected += profit_of[o]
                expected += profit_of[o] * p_tx
                sent.add(o)
    # disjunctive subsets: entered at most once over the whole mission (state's used ones count)
    for s in mission.subsets:
        if not s.disjunctive:
            continue
        runs = sum(1 for k, e in enumerate(entered)
                   if e == s.id and (k == 0 or entered[k - 1] != e))
        start_in = sub_of[state.node_id].id == s.id
        if runs + (s.id in state.used_subsets) + (start_in and runs > 0) > 1:
            viol.append(f"disjunctive subset {s.id} entered more than once")
    if require_landing and mission.nodes[idx[-1]].type is not NodeType.LW:
        viol.append(f"plan ends at {plan.node_ids[-1]}, not at a landing waypoint")
    fuel_left = state.fuel_kg - fuel_used
    if fuel_left < mission.reserve_fuel_kg - 1e-6:
        viol.append(f"fuel left {fuel_left:.3f} kg below reserve {mission.reserve_fuel_kg} kg")
    p_end = state.p_alive * math.exp(-expo_total)
    c = mission.costs
    loss = c.price * (state.p_alive - p_end)
    duration = t - state.time_s
    g = -expected + loss + c.fuel_per_kg * fuel_used + c.time_per_s * duration
    return Evaluation(g, collected, expected, loss, fuel_used, duration, p_end, tuple(arrivals),
                      tuple(viol), mass, frozenset(ledger.pending), frozenset(sent),
                      tuple(leg_fuel), tuple(leg_tas), tuple(leg_vs), tuple(leg_vtas),
                      tuple(leg_climb), tuple(leg_vfuel), tuple(leg_command))
