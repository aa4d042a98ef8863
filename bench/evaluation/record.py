"""What a flight leaves behind: everything the evaluation needs, as plain data, so that planned
against flown and the checks are functions of it (and can be re-run under other tolerances
without flying again)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bench.clock import MissionClock
from bench.onboard.active_plan import ActivePlan
from bench.onboard.records import ReplanRecord
from bench.sim.landing import ArrivalFlown
from bench.sim.takeoff import TakeoffFlown
from bench.sim.world import FailureOnset
from guidance.tracking import TrackSample


@dataclass(frozen=True)
class TakeoffRecord:
    """The take-off a whole flight began with: what the plan was told it would cost (s, kg,
    from the run-up to the climb-out point) and what was flown."""

    runway_id: str
    runway_length_m: float
    tow_id: str  # the plan's start: the climb-out point (the departure's start node)
    planned_time_s: float
    planned_fuel_kg: float
    flown: TakeoffFlown


@dataclass(frozen=True)
class GlideRecord:
    """An engine-out glide: what the on-board system predicted when it decided (mission s;
    m MSL; m along the straight glide after the turn) and what was flown (simulation s; the
    altitude abeam the field on the track, None when it never got there; how it ended)."""

    field_id: str
    reachable: bool  # predicted: over the field at or above the approach height
    message: str  # the on-board verdict, as logged
    decided_s: float
    field_elevation_m: float
    approach_alt_m: float
    predicted_arrival_alt_m: float
    margin_m: float
    distance_m: float  # of the straight glide, from the turn's end to the field
    reach_m: float  # along it, where the approach height is reached (= distance_m if reachable)
    start_sim_s: float
    end_sim_s: float
    arrival_alt_m: float | None
    end_alt_m: float
    end_distance_m: float  # from the field when the glide ended
    end_phase: str
    finished: bool  # over the field at the approach height

    def predicted_alt_at_m(self, along_m: float) -> float:
        """The altitude predicted at `along_m` on the straight glide (m MSL): linear between
        the approach height's point and the field's arrival (the glide's distance per metre of
        height changes ~1 % per 300 m of altitude)."""
        if self.distance_m - self.reach_m < 1.0:
            return self.predicted_arrival_alt_m
        slope = (self.approach_alt_m - self.predicted_arrival_alt_m) / (self.distance_m
                                                                        - self.reach_m)
        return self.approach_alt_m - slope * (along_m - self.reach_m)


@dataclass(frozen=True)
class FlightRecord:
    """One flight. `arrivals` are (plan index, flight-plan waypoint, simulation s); the
    exposure trace is (mission s, Σλdt) at 1 Hz; alarm times are mission s."""

    clock: MissionClock
    samples: tuple[TrackSample, ...]
    arrivals: tuple[tuple[int, int, float], ...]
    plans: tuple[ActivePlan, ...]
    finished: bool  # the last plan's last waypoint was reached
    end_sim_s: float  # the loop's clock when the flight stopped
    exposure: float  # true exposure flown (world)
    exposure_trace: tuple[tuple[float, float], ...]
    failures: tuple[FailureOnset, ...]
    alarm_times_s: tuple[float, ...]
    replans: tuple[ReplanRecord, ...]
    fallback_unsafe: bool  # some replan found no admissible plan, or none guidance could fly
    takeoff: TakeoffRecord | None = None  # None: the flight began airborne over the TOW
    #: the approaches and landings after the last plan's LW (empty: the flight ended there)
    landings: tuple[ArrivalFlown, ...] = ()
    glide: GlideRecord | None = None  # the engine-out glide the flight ended with

    def exposure_at(self, t_s: float) -> float:
        """Flown exposure by mission time t_s (from the trace; the total beyond its end)."""
        trace = self.exposure_trace
        if not trace or t_s >= trace[-1][0]:
            return self.exposure
        ts, es = zip(*trace, strict=True)
        return float(np.interp(t_s, ts, es))

    def landing_sim_s(self) -> float | None:
        """When the last plan's last waypoint was reached (simulation s), if it was."""
        last = self.plans[-1]
        wp = len(last.fp.waypoints) - 1
        times = [t for k, w, t in self.arrivals if k == last.index and w == wp]
        return times[0] if times else None


def detection_delays_s(failures: tuple[FailureOnset, ...], alarm_times_s: tuple[float, ...]
                       ) -> list[tuple[FailureOnset, float, int | None]]:
    """Per failure: the delay from its onset to the first alarm raised at or after it (s; inf
    when none) and that alarm's index. The one rule for detection delay, used by the checks
    and by the alarm events alike."""
    out = []
    for f in failures:
        i = next((k for k, t in enumerate(alarm_times_s) if t >= f.onset_s), None)
        out.append((f, math.inf if i is None else alarm_times_s[i] - f.onset_s, i))
    return out
