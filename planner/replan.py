"""Replanning from any state: the state after part of a plan, at a node or mid-leg (new IW),
the leg's physical state measured by the caller or predicted from the plan."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from planner.evaluate import evaluate
from planner.mission import Mission, Node, NodeType, Subset
from planner.performance import PerformanceModel, profile_rate_mps
from planner.plan import Plan, PlanState


def insert_start(
    mission: Mission, position_m: tuple[float, float, float], *, after_node_id: str,
    iw_id: str = "IW",
) -> Mission:
    """The mission plus a start node IW at position_m with the successors of the last node."""
    if iw_id in mission.index:
        mission = remove_node(mission, iw_id)
    last_sub = mission.subsets[mission.subset_of[mission.index[after_node_id]]]
    iw = Node(iw_id, NodeType.IW, tuple(float(x) for x in position_m))
    sub = Subset(f"W_{iw_id}", (iw_id,), True, last_sub.successors)
    return dataclasses.replace(mission, nodes=(*mission.nodes, iw), subsets=(*mission.subsets, sub))


def remove_node(mission: Mission, node_id: str) -> Mission:
    """The mission without node_id (and without its subset if that becomes empty)."""
    nodes = tuple(n for n in mission.nodes if n.id != node_id)
    subsets = []
    dropped = set()
    for s in mission.subsets:
        ids = tuple(x for x in s.node_ids if x != node_id)
        if ids:
            subsets.append(dataclasses.replace(s, node_ids=ids))
        else:
            dropped.add(s.id)
    subsets = [dataclasses.replace(s, successors=tuple(t for t in s.successors if t not in dropped))
               for s in subsets]
    return dataclasses.replace(mission, nodes=nodes, subsets=tuple(subsets))


def state_after(
    mission: Mission, perf: PerformanceModel, state: PlanState, plan: Plan, legs_flown: int
) -> PlanState:
    """State at node plan.node_ids[legs_flown] after flying the first legs as planned."""
    if not 0 < legs_flown <= len(plan.durations_s):
        raise ValueError(f"legs_flown must be in 1..{len(plan.durations_s)}, got {legs_flown}")
    prefix = plan.legs_between(0, legs_flown)
    ev = evaluate(mission, perf, state, prefix, require_landing=False)
    used = set(state.used_subsets)
    sub_of = {nid: s for s in mission.subsets for nid in s.node_ids}
    for nid in prefix.node_ids[:-1]:  # subsets left behind (the current one is left next)
        if sub_of[nid].disjunctive:
            used.add(sub_of[nid].id)
    profit = {o.id: o.profit for o in mission.objectives}
    return dataclasses.replace(
        state, node_id=prefix.node_ids[-1], time_s=state.time_s + ev.duration_s,
        fuel_kg=state.fuel_kg - ev.fuel_kg, mass_kg=ev.mass_end_kg, p_alive=ev.p_alive_end,
        banked_profit=state.banked_profit + sum(profit[o] for o in ev.transmitted),
        pending=ev.pending, done=state.done | ev.transmitted, used_subsets=frozenset(used),
        observing=None, course_rad=None)


@dataclass(frozen=True)
class Measured:
    """The physical state at a replan's start point, as the caller knows it (estimates, SI)."""

    time_s: float  # mission clock at the start point
    position_m: tuple[float, float, float]  # start point, mission ENU
    fuel_kg: float
    mass_kg: float
    p_alive: float
    course_rad: float | None = None  # ground track there (rad from north); None: on the leg


def state_mid_leg(
    mission: Mission, perf: PerformanceModel, state: PlanState, plan: Plan, leg_index: int,
    at: float | Measured, *, iw_id: str = "IW",
) -> tuple[Mission, PlanState]:
    """Mission with a start node `iw_id` on leg `leg_index` of `plan`, and the planning state
    there: combinatorial state (subsets used, observations pending, done or in progress, profit
    banked) from the legs already flown; physical state measured (`at` a `Measured`: fuel
    clipped at 0, survival to [0, 1]) or predicted a fraction `at` (of its duration) into the
    leg (`predicted_mid_leg`)."""
    if not isinstance(at, Measured) and not 0.0 < at < 1.0:
        raise ValueError(f"fraction must be in (0, 1), got {at}")
    before = state_after(mission, perf, state, plan, leg_index) if leg_index > 0 else state
    if isinstance(at, Measured):
        now = dataclasses.replace(at, fuel_kg=max(at.fuel_kg, 0.0),
                                  p_alive=min(max(at.p_alive, 0.0), 1.0))
    else:
        now = predicted_mid_leg(mission, perf, before, plan, leg_index, at)
    last, nxt = plan.node_ids[leg_index], plan.node_ids[leg_index + 1]
    new_m = insert_start(mission, now.position_m, after_node_id=last, iw_id=iw_id)
    used = set(before.used_subsets)
    last_sub = mission.subsets[mission.subset_of[mission.index[last]]]
    if last_sub.disjunctive:
        used.add(last_sub.id)
    observing = None
    ob = mission.objective_of_leg(mission.index[last], mission.index[nxt])
    if ob >= 0 and mission.objectives[ob].id not in before.pending | before.done:
        observing = mission.objectives[ob].id
    elif leg_index == 0 and before.observing is not None:
        observing = before.observing  # still on the observation leg that an earlier IW split
    new_state = dataclasses.replace(
        before, node_id=iw_id, time_s=now.time_s, fuel_kg=now.fuel_kg, mass_kg=now.mass_kg,
        p_alive=now.p_alive, used_subsets=frozenset(used), observing=observing,
        course_rad=now.course_rad)
    return new_m, new_state


def predicted_mid_leg(
    mission: Mission, perf: PerformanceModel, state: PlanState, plan: Plan, leg_index: int,
    fraction: float,
) -> Measured:
    """The physical state a fraction (of its duration) into leg `leg_index` of `plan`, `state`
    being the state at the leg's start. Fuel and exposure of the partial leg are the fraction
    of the whole leg's (exact for level legs at constant mass); position follows the
    climb-first vertical profile."""
    leg = plan.legs_between(leg_index, leg_index + 1)
    ev = evaluate(mission, perf, state, leg, require_landing=False)
    p = np.asarray(mission.node(leg.node_ids[0]).pos_m, dtype=float)
    q = np.asarray(mission.node(leg.node_ids[1]).pos_m, dtype=float)
    dur = leg.durations_s[0]
    dz = q[2] - p[2]
    pos = p + fraction * (q - p)
    if dz != 0.0:  # climb or descend at the start of the leg, then level
        climb_s = _climb_s(mission, perf, state, leg)
        pos[2] = p[2] + np.sign(dz) * abs(dz) * min(1.0, fraction * dur / climb_s)
    return Measured(
        time_s=state.time_s + fraction * dur, position_m=tuple(float(x) for x in pos),
        fuel_kg=state.fuel_kg - fraction * ev.fuel_kg,
        mass_kg=state.mass_kg - fraction * ev.fuel_kg,
        p_alive=state.p_alive * (ev.p_alive_end / state.p_alive) ** fraction)


def _climb_s(mission: Mission, perf: PerformanceModel, state: PlanState, leg: Plan) -> float:
    p = mission.node(leg.node_ids[0]).pos_m
    q = mission.node(leg.node_ids[1]).pos_m
    ground = float(np.hypot(q[0] - p[0], q[1] - p[1]))
    tas = leg.vertical_tas_of(0)  # a split leg's vertical phase has a TAS of its own
    if not math.isfinite(tas):
        tas = ground / leg.durations_s[0]
    dz = q[2] - p[2]
    rate = profile_rate_mps(perf, tas, float(p[2]), float(q[2]), state.mass_kg)[0]
    return abs(dz) / rate
