"""What the planner is given after a failure alarm (the degraded performance), and when the
estimate has left the band of the figure the plan in force was made with, so that a replan is
asked for (reason `estimate_update`; README "Estimates after the alarm").

The figures move only once their alarm is declared (below it the estimate is noise and sensor
bias the planner should not see): the leak after `fuel_leak`, the maximum-speed and fuel-flow
factors after `power_loss`. The fuel-flow factor (engine flow over the healthy table's) is
applied only beyond `flow_factor_dead_band`: in every measured case it read 1.01-1.03, the
flowmeter's own scale (2 sigma 1 %) plus the table's error, which no failure explains.

The band (`EstimateBandSettings`), judged once per awareness step while no replan is waiting:
* leak: the plan's figure lies outside the estimate's `leak_k_sigma` interval, and differs
  from it by more than `leak_rel` of itself, and the difference over the plan's remaining time
  is more than `fuel_abs_kg`;
* maximum-TAS factor: differs by more than `max_tas_abs`;
* fuel-flow factor: differs by more than `flow_factor_abs`;
held for `confirm_steps` steps in a row, and at least `min_interval_s` after the alarm or the
take-over of the last replan (of any reason: each plans with the estimate of its moment).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from bench.onboard.awareness.settings import EstimateBandSettings
from bench.onboard.awareness.types import AlarmKind, Estimate


@dataclass(frozen=True)
class Figures:
    """The degraded performance given to the planner: leak (kg/s), maximum-TAS factor and
    engine fuel-flow factor (the keywords of `planner.changes.DegradedPerformance`)."""

    extra_flow_kg_s: float = 0.0
    max_tas_factor: float = 1.0
    fuel_flow_factor: float = 1.0

    def as_dict(self) -> dict[str, float]:
        """The keywords of `DegradedPerformance` (and the replan record's `performance`)."""
        return {"max_tas_factor": self.max_tas_factor, "fuel_flow_factor": self.fuel_flow_factor,
                "extra_flow_kg_s": self.extra_flow_kg_s}

    @classmethod
    def of(cls, perf: object) -> Figures:
        """The figures a performance model was made with (nominal for the healthy table)."""
        return cls(float(getattr(perf, "extra_flow_kg_s", 0.0)),
                   float(getattr(perf, "max_tas_factor", 1.0)),
                   float(getattr(perf, "fuel_flow_factor", 1.0)))


def figures_of(est: Estimate, alarms: set[AlarmKind], settings: EstimateBandSettings
               ) -> Figures:
    """What the planner is given after the alarms raised so far (see module docstring)."""
    leak = max(0.0, est.leak_est_kg_s) if AlarmKind.FUEL_LEAK in alarms else 0.0
    if AlarmKind.POWER_LOSS not in alarms:
        return Figures(extra_flow_kg_s=leak)
    flow = est.fuel_flow_factor
    return Figures(extra_flow_kg_s=leak, max_tas_factor=min(1.0, est.max_tas_factor),
                   fuel_flow_factor=flow if flow > 1.0 + settings.flow_factor_dead_band
                   else 1.0)


class EstimateBand:
    """The hysteresis of estimate updates for one flight; `check` once per awareness step."""

    def __init__(self, settings: EstimateBandSettings):
        self.settings = settings
        self._run = 0
        self._last_s = -math.inf

    def restart(self, t_s: float) -> None:
        """The run and the interval start again at `t_s` (an alarm, a replan waiting)."""
        self._last_s, self._run = t_s, 0

    def check(self, t_s: float, *, assumed: Figures, current: Figures, leak_std_kg_s: float,
              remaining_s: float) -> AlarmKind | None:
        """The alarm kind whose estimate has left the band of the plan in force (`assumed`,
        `remaining_s` of it left) for long enough: ask for a replan now; else None."""
        reason = self._outside(assumed, current, leak_std_kg_s, remaining_s)
        self._run = self._run + 1 if reason is not None else 0
        b = self.settings
        if reason is None or self._run < b.confirm_steps or t_s - self._last_s < b.min_interval_s:
            return None
        self.restart(t_s)
        return reason

    def _outside(self, assumed: Figures, current: Figures, leak_std_kg_s: float,
                 remaining_s: float) -> AlarmKind | None:
        b = self.settings
        d_leak = abs(current.extra_flow_kg_s - assumed.extra_flow_kg_s)
        if (d_leak > b.leak_k_sigma * leak_std_kg_s
                and d_leak > b.leak_rel * assumed.extra_flow_kg_s
                and d_leak * max(remaining_s, 0.0) > b.fuel_abs_kg):
            return AlarmKind.FUEL_LEAK
        if (abs(current.max_tas_factor - assumed.max_tas_factor) > b.max_tas_abs
                or abs(current.fuel_flow_factor - assumed.fuel_flow_factor) > b.flow_factor_abs):
            return AlarmKind.POWER_LOSS
        return None
