"""Our plan as a plan file (`bench plan --plan-out`): every leg with the TAS, arrival time and
rates guidance is given by `bench run`, and the planner's predictions as the claims, so that
`bench fly` flies the very flight `bench run` flies (floats written in Python's shortest
round-trip form, read back bit for bit)."""

from __future__ import annotations

import json
import math
from pathlib import Path

from bench.onboard.flight_plans import flight_plan_of
from bench.planfile.native import native_document
from bench.scenario import Scenario
from bench.scenario.mission import origin_frame
from planner.evaluate import evaluate
from planner.mission import Mission
from planner.performance import PerformanceModel
from planner.plan import Plan, PlanState


def plan_document(sc: Scenario, mission: Mission, perf: PerformanceModel, state: PlanState,
                  plan: Plan, *, planner: dict) -> dict:
    """The plan file's document of `plan` (made in `mission` from `state`)."""
    ev = evaluate(mission, perf, state, plan)
    fp, leg_of = flight_plan_of(origin_frame(sc), mission, plan, ev, mission_start_sim_s=0.0)
    first_piece = {k: leg_of.index(k) for k in range(len(plan.durations_s))}
    legs = []
    for k, duration in enumerate(plan.durations_s):
        target = fp.legs[first_piece[k]]
        leg = {"tas_mps": ev.leg_tas_mps[k], "rta_s": ev.arrival_s[k + 1],  # mission s
               "climb_rate_mps": target.climb_rate_mps,
               "descent_rate_mps": target.descent_rate_mps}
        vertical = plan.vertical_tas_of(k)
        if math.isfinite(vertical):
            leg["vertical_tas_mps"] = vertical
        if plan.bypass[k]:
            leg["bypass"] = True
        leg["fuel_kg"] = ev.leg_fuel_kg[k]
        leg["time_s"] = duration
        legs.append(leg)
    return native_document(scenario=sc.name, planner=planner,
                           waypoint_ids=list(plan.node_ids), legs=legs)


def write_plan_file(path: Path, sc: Scenario, mission: Mission, perf: PerformanceModel,
                    state: PlanState, plan: Plan, *, planner: dict) -> Path:
    """Write `plan` as a plan file at `path` (a file system error is an OSError: exit 3)."""
    doc = plan_document(sc, mission, perf, state, plan, planner=planner)
    path = Path(path)
    path.write_text(json.dumps(doc, indent=2, allow_nan=False) + "\n", encoding="utf-8")
    return path
