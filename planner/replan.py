"""Replanning from any state: the state after part of a plan, at a node or mid-leg (new IW)."""

from __future__ import annotations

import dataclasses

import numpy as np

from planner.evaluate import evaluate
from planner.mission import Mission, Node, NodeType, Subset
from planner.performance import PerformanceModel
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
    prefix = Plan(plan.node_ids[: legs_flown + 1], plan.bypass[:legs_flown],
                  plan.durations_s[:legs_flown], plan.g, 0.0)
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
        observing=None)


def state_mid_leg(
    mission: Mission, perf: PerformanceModel, state: PlanState, plan: Plan, leg_index: int,
    fraction: float, *, iw_id: str = "IW",
) -> tuple[Mission, PlanState]:
    """Mission with IW inserted and the state a fraction (of its duration) into a leg.

    Fuel and exposure of the partial leg are the fraction of the whole leg's (exact for level
    legs at constant mass); position follows the climb-first vertical profile.
    """
    if not 0.0 < fraction < 1.0:
        raise ValueError(f"fraction must be in (0, 1), got {fraction}")
    at = state_after(mission, perf, state, plan, leg_index) if leg_index > 0 else state
    leg = Plan(plan.node_ids[leg_index: leg_index + 2], plan.bypass[leg_index: leg_index + 1],
               plan.durations_s[leg_index: leg_index + 1], plan.g, 0.0)
    ev = evaluate(mission, perf, at, leg, require_landing=False)
    p = np.asarray(mission.node(leg.node_ids[0]).pos_m, dtype=float)
    q = np.asarray(mission.node(leg.node_ids[1]).pos_m, dtype=float)
    dur = leg.durations_s[0]
    dz = q[2] - p[2]
    pos = p + fraction * (q - p)
    if dz != 0.0:  # climb or descend at the start of the leg, then level
        climb_s = _climb_s(mission, perf, at, leg)
        pos[2] = p[2] + np.sign(dz) * abs(dz) * min(1.0, fraction * dur / climb_s)
    last = leg.node_ids[0]
    new_m = insert_start(mission, tuple(pos), after_node_id=last, iw_id=iw_id)
    sub_of = {nid: s for s in mission.subsets for nid in s.node_ids}
    used = set(at.used_subsets)
    if sub_of[last].disjunctive:
        used.add(sub_of[last].id)
    observing = None
    ob = mission.objective_of_leg(mission.index[last], mission.index[leg.node_ids[1]])
    if ob >= 0 and mission.objectives[ob].id not in at.pending | at.done:
        observing = mission.objectives[ob].id
    new_state = dataclasses.replace(
        at, node_id=iw_id, time_s=at.time_s + fraction * dur,
        fuel_kg=at.fuel_kg - fraction * ev.fuel_kg, mass_kg=at.mass_kg - fraction * ev.fuel_kg,
        p_alive=at.p_alive * (ev.p_alive_end / at.p_alive) ** fraction,
        used_subsets=frozenset(used), observing=observing)
    return new_m, new_state


def _climb_s(mission: Mission, perf: PerformanceModel, state: PlanState, leg: Plan) -> float:
    p = mission.node(leg.node_ids[0]).pos_m
    q = mission.node(leg.node_ids[1]).pos_m
    ground = float(np.hypot(q[0] - p[0], q[1] - p[1]))
    tas = ground / leg.durations_s[0]
    dz = q[2] - p[2]
    alt = 0.5 * (p[2] + q[2])
    rate = (perf.climb_rate_mps(tas, alt, state.mass_kg) if dz > 0
            else perf.descent_rate_mps(tas, alt, state.mass_kg))
    return abs(dz) / rate
