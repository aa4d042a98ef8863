"""Plan, planning state and status values (plain immutable data)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum


class Status(Enum):
    """Outcome of a speed optimisation or a search; infeasible is a status, not an exception."""

    OPTIMAL = "optimal"  # search finished: best plan proven within the pruning rule
    FEASIBLE = "feasible"  # a plan exists, search stopped by its budget
    NOT_WORTH_FLYING = "not_worth_flying"  # admissible paths exist but none has g < BOUND
    NO_LANDING_REACHABLE = "no_landing_reachable"
    FUEL_SHORT = "fuel_short"
    WINDOW_UNREACHABLE = "window_unreachable"
    SPEED_BAND_EMPTY = "speed_band_empty"


@dataclass(frozen=True)
class PlanState:
    """Where planning starts: IW node id, time (s), fuel and mass (kg), survival, profits."""

    node_id: str
    time_s: float = 0.0
    fuel_kg: float = 300.0
    mass_kg: float = 1000.0
    p_alive: float = 1.0
    banked_profit: float = 0.0
    pending: frozenset[str] = frozenset()  # objectives observed, not yet transmitted
    done: frozenset[str] = frozenset()  # objectives transmitted
    used_subsets: frozenset[str] = frozenset()  # disjunctive subsets already entered and left
    observing: str | None = None  # objective whose observation leg is in progress (mid-leg IW)
    #: ground track at the start point (rad from north) when the plan must begin with a turn
    #: onto its first leg (`planner.flight_path.start_turn`); None: already on it
    course_rad: float | None = None

    def __post_init__(self) -> None:
        if not (0.0 <= self.p_alive <= 1.0):
            raise ValueError(f"p_alive must be in [0, 1], got {self.p_alive}")
        if not (self.fuel_kg >= 0 and self.mass_kg > self.fuel_kg):
            raise ValueError(f"need 0 <= fuel_kg < mass_kg, got {self.fuel_kg}, {self.mass_kg}")
        if not math.isfinite(self.time_s):
            raise ValueError("time_s must be finite")
        if self.course_rad is not None and not math.isfinite(self.course_rad):
            raise ValueError("course_rad must be finite or None")


@dataclass(frozen=True)
class Leg:
    """One step of a path: destination node index and whether the bypass variant v′ is flown."""

    node: int
    bypass: bool = False


@dataclass(frozen=True)
class Plan:
    """Ordered node ids (a bypassed arrival is marked with a trailing ′) and leg durations (s).

    `vertical_tas_mps`: per leg, the true airspeed of its climb or descent phase when that
    phase is flown at a speed of its own (m/s), NaN when the whole leg is flown at one TAS;
    empty: every leg at one TAS (`planner.path_problem.leg_band` says when a leg is split).
    """

    node_ids: tuple[str, ...]
    bypass: tuple[bool, ...]
    durations_s: tuple[float, ...]
    g: float
    profit: float
    vertical_tas_mps: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if self.vertical_tas_mps and len(self.vertical_tas_mps) != len(self.durations_s):
            raise ValueError(f"{len(self.durations_s)} legs need as many vertical_tas_mps, got "
                             f"{len(self.vertical_tas_mps)}")

    def vertical_tas_of(self, k: int) -> float:
        """TAS of leg k's climb or descent phase when it has its own (m/s), else NaN."""
        return self.vertical_tas_mps[k] if self.vertical_tas_mps else math.nan

    def legs_between(self, start: int, stop: int, *, profit: float = 0.0) -> Plan:
        """The plan of legs start..stop-1 (nodes start..stop), every per-leg field sliced."""
        vert = self.vertical_tas_mps[start:stop] if self.vertical_tas_mps else ()
        return Plan(self.node_ids[start: stop + 1], self.bypass[start:stop],
                    self.durations_s[start:stop], self.g, profit, vert)

    @property
    def labels(self) -> tuple[str, ...]:
        """Node ids with ′ on bypassed arrivals, as the paper writes EXU2′."""
        pairs = zip(self.node_ids[1:], self.bypass, strict=True)
        return (self.node_ids[0], *(nid + ("'" if b else "") for nid, b in pairs))
