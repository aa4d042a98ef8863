"""The mission's outcome along the flown track: profits actually earned (the planner's one
observation and transmission rule, replayed on the flown arrivals) and survival flown."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from bench.clock import MissionClock
from bench.onboard.active_plan import ActivePlan
from planner.observations import Ledger, advance, observation


@dataclass(frozen=True)
class Outcome:
    """Profits and survival of the flight as flown, against the plans' (money, probability)."""

    profit_planned: float  # banked by the plans' bookkeeping + what the last plan transmits
    profit_achieved: float  # transmitted along the flown track (observations inside windows)
    expected_profit_achieved: float  # Σ profit × survival at transmission, flown
    survival_planned: float
    survival_flown: float


def outcome(plans: Sequence[ActivePlan], arrivals: Sequence[tuple[int, int, float]],
            clock: MissionClock, exposure_at, survival_planned: float, *,
            window_tol_s: float) -> Outcome:
    """Replay the flown arrivals through the observation and transmission rules of the
    criterion (an observation is the leg ENO → EXO of one area, both arrivals inside their
    windows; data go down at a TW or an EXO in ground-station range). `exposure_at(t_s)` is the
    flown exposure by mission time t_s."""
    visits = []  # (mission time, plan, node index in that plan's path)
    for p in plans[1:]:
        visits.append((clock.mission_s(p.start_sim_s), p, 0))  # the start node of a replan (IW)
    for k, wp, t in arrivals:
        node = plans[k].node_of_waypoint(wp)
        if node is not None:
            visits.append((clock.mission_s(t), plans[k], node))
    visits.sort(key=lambda v: v[0])
    profit_of = {o.id: o.profit for pl in plans for o in pl.mission.objectives}
    ledger = Ledger()
    achieved = expected = 0.0
    prev = None  # (plan, node id, arrival time)
    for t, p, node in visits:
        m = p.mission
        nid = p.plan.node_ids[node]
        j = m.index[nid]
        lo, hi = m.windows_s[j]
        ob = None
        if prev is not None and lo - window_tol_s <= t <= hi + window_tol_s:
            pp, pid, pt = prev
            pm = pp.mission
            i = pm.index[pid]
            entry_in_window = (pm.windows_s[i][0] - window_tol_s <= pt
                               <= pm.windows_s[i][1] + window_tol_s)
            ob = observation(m.objectives,
                             pm.subsets[pm.subset_of[i]].id if entry_in_window else None,
                             m.subsets[m.subset_of[j]].id,
                             pp.state.observing if pid.startswith("IW") else None)
        ledger, sent = advance(ledger, ob, m.transmits(j))
        prev = (p, nid, t)
        if sent:
            survival = math.exp(-exposure_at(t))
            for oid in sent:
                achieved += profit_of[oid]
                expected += profit_of[oid] * survival
    last = plans[-1]
    return Outcome(last.state.banked_profit + last.ev.profit, achieved, expected,
                   survival_planned, math.exp(-exposure_at(math.inf)))
