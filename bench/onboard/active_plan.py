"""A plan in force: what the on-board system flies and what the evaluation compares against."""

from __future__ import annotations

from dataclasses import dataclass

from guidance.flight_plan import FlightPlan
from planner.evaluate import Evaluation
from planner.mission import Mission
from planner.performance import PerformanceModel
from planner.plan import Plan, PlanState


@dataclass(frozen=True)
class ActivePlan:
    """A plan with the mission it was made in, its start state, its evaluation and the flight
    plan guidance flies; `start_sim_s` is when it took over (simulation clock)."""

    index: int
    reason: str
    mission: Mission
    state: PlanState
    plan: Plan
    ev: Evaluation
    fp: FlightPlan
    start_sim_s: float
    perf: PerformanceModel
    leg_of: tuple[int, ...]  # plan leg of each flight-plan leg (a bypass is several)

    def node_of_waypoint(self, wp: int) -> int | None:
        """Plan node index of flight-plan waypoint `wp`, None for a detour vertex."""
        if wp == 0:
            return 0
        k = self.leg_of[wp - 1]
        return k + 1 if wp == len(self.leg_of) or self.leg_of[wp] != k else None
