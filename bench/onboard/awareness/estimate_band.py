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
    extra_flow_min_mass_kg: float = 0.0  # the leak stops at this mass (0: never)

    def as_dict(self) -> dict[str, float]:
        """The keywords of `DegradedPerformance` (and the replan record's `performance`)."""
        return {"max_tas_factor": self.max_tas_factor, "fuel_flow_factor": self.fuel_flow_factor,
                "extra_flow_kg_s": self.extra_flow_kg_s,
                "extra_flow_min_mass_kg": self.extra_flow_min_mass_kg}

    @classmethod
    def of(cls, perf: object) -> Figures:
        """The figures a performance model was made with (nominal for the healthy table)."""
        return cls(float(getattr(perf, "extra_flow_kg_s", 0.0)),
                   float(getattr(perf, "max_tas_factor", 1.0)),
                   float(getattr(perf, "fuel_flow_factor", 1.0)),
                   float(getattr(perf, "extra_flow_min_mass_kg", 0.0)))

    def leak_fuel_kg(self, *, mass_kg: float, engine_flow_kg_s: float, within_s: float
                     ) -> float:
        """Fuel the leak takes in the next `within_s` from `mass_kg`, at the engine flow
        `engine_flow_kg_s` (kg): until the stop mass when there is one."""
        leak, t = self.extra_flow_kg_s, max(within_s, 0.0)
        if self.extra_flow_min_mass_kg > 0.0 and leak > 0.0:
            t = min(t, max(mass_kg - self.extra_flow_min_mass_kg, 0.0)
                    / (leak + max(engine_flow_kg_s, 0.0)))
        return leak * t


def figures_of(est: Estimate, alarms: set[AlarmKind], settings: EstimateBandSettings, *,
               empty_mass_kg: float = 0.0) -> Figures:
    """What the planner is given after the alarms raised so far (see module docstring); the
    leak's stop (fuel on board) becomes a mass with `empty_mass_kg`, the mass without fuel."""
    leak = max(0.0, est.leak_est_kg_s) if AlarmKind.FUEL_LEAK in alarms else 0.0
    stop_mass = (empty_mass_kg + est.leak_stop_fuel_kg
                 if leak > 0.0 and est.leak_stop_fuel_kg > 0.0 else 0.0)
    if AlarmKind.POWER_LOSS not in alarms:
        return Figures(extra_flow_kg_s=leak, extra_flow_min_mass_kg=stop_mass)
    flow = est.fuel_flow_factor
    return Figures(extra_flow_kg_s=leak, max_tas_factor=min(1.0, est.max_tas_factor),
                   fuel_flow_factor=flow if flow > 1.0 + settings.flow_factor_dead_band
                   else 1.0, extra_flow_min_mass_kg=stop_mass)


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
              remaining_s: float, mass_kg: float = 0.0, engine_flow_kg_s: float = 0.0,
              stop_std_kg: float = 0.0) -> AlarmKind | None:
        """The alarm kind whose estimate has left the band of the plan in force (`assumed`,
        `remaining_s` of it left) for long enough: ask for a replan now; else None. `mass_kg`
        (the estimated mass now), `engine_flow_kg_s` and `stop_std_kg` (the sigma of the stop,
        kg of fuel) judge a leak that stops."""
        reason = self._outside(assumed, current, leak_std_kg_s, remaining_s, mass_kg,
                               engine_flow_kg_s, stop_std_kg)
        self._run = self._run + 1 if reason is not None else 0
        b = self.settings
        if reason is None or self._run < b.confirm_steps or t_s - self._last_s < b.min_interval_s:
            return None
        self.restart(t_s)
        return reason

    def _outside(self, assumed: Figures, current: Figures, leak_std_kg_s: float,
                 remaining_s: float, mass_kg: float, engine_flow_kg_s: float,
                 stop_std_kg: float) -> AlarmKind | None:
        b = self.settings
        if self._leak_outside(assumed, current, leak_std_kg_s, remaining_s, mass_kg,
                              engine_flow_kg_s, stop_std_kg):
            return AlarmKind.FUEL_LEAK
        if (abs(current.max_tas_factor - assumed.max_tas_factor) > b.max_tas_abs
                or abs(current.fuel_flow_factor - assumed.fuel_flow_factor) > b.flow_factor_abs):
            return AlarmKind.POWER_LOSS
        return None

    def _leak_outside(self, assumed: Figures, current: Figures, leak_std_kg_s: float,
                      remaining_s: float, mass_kg: float, engine_flow_kg_s: float,
                      stop_std_kg: float) -> bool:
        """The leak's fuel over the plan's remaining time, the plan's against the estimate's
        (each until its stop, if any), differs by more than `leak_k_sigma` of its sigma (the
        leak's sigma over the remaining leak time, and the stop's in kg of fuel turned into
        leak fuel), by more than `leak_rel` of the plan's, and by more than `fuel_abs_kg`.
        With no stop on either side this is the leak rate's band times the remaining time. Or
        the rate alone, as that band, over the time the estimate's leak still flows."""
        b = self.settings
        kw = {"mass_kg": mass_kg, "engine_flow_kg_s": engine_flow_kg_s,
              "within_s": remaining_s}
        planned, now = assumed.leak_fuel_kg(**kw), current.leak_fuel_kg(**kw)
        leak = max(current.extra_flow_kg_s, assumed.extra_flow_kg_s)
        t_now = now / current.extra_flow_kg_s if current.extra_flow_kg_s > 0 else 0.0
        if current.extra_flow_min_mass_kg <= 0.0 and assumed.extra_flow_min_mass_kg <= 0.0:
            t_now = max(remaining_s, 0.0)  # no stop: the rate's band times the remaining time
        sigma = math.hypot(leak_std_kg_s * t_now,
                           stop_std_kg * leak / max(leak + engine_flow_kg_s, 1e-12))
        d = abs(now - planned)
        if d > b.leak_k_sigma * sigma and d > b.leak_rel * planned and d > b.fuel_abs_kg:
            return True
        # the rate while the leak flows: a plan with the right stop but the wrong rate has the
        # right leak fuel in all, in the wrong legs
        d_rate = abs(current.extra_flow_kg_s - assumed.extra_flow_kg_s)
        return (current.extra_flow_kg_s > 0.0 and d_rate > b.leak_k_sigma * leak_std_kg_s
                and d_rate > b.leak_rel * assumed.extra_flow_kg_s
                and d_rate * t_now > b.fuel_abs_kg)
