"""The flight plan guidance flies: ordered 3-D waypoints and, per leg, a true airspeed and
optionally a required time of arrival. Plain immutable data, validated once here."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

from guidance.settings import FlyabilitySettings

#: Plausible waypoint altitudes (m MSL): about the lowest dry land (the Dead Sea shore is at
#: -430 m) up to twice this MALE's ceiling (7,600 m); anything else is a unit or sign error.
MIN_WAYPOINT_ALT_M = -400.0
MAX_WAYPOINT_ALT_M = 15000.0


class FlightPlanError(ValueError):
    """A flight plan that is malformed or that the aircraft cannot fly; names leg and reason."""


@dataclass(frozen=True)
class Waypoint:
    """A fly-by waypoint; altitude above mean sea level."""

    name: str
    lat_deg: float
    lon_deg: float
    alt_m: float


@dataclass(frozen=True)
class LegTarget:
    """What to fly on the leg ending at waypoint i+1: TAS, and optional arrival time there.

    `vertical_tas_mps`: the TAS of the leg's climb or descent when it has one of its own (a
    leg split at its altitude change, m/s); the leg's `tas_mps` and its arrival time then
    apply once its altitude is reached. None: the whole leg at `tas_mps`."""

    tas_mps: float
    arrival_time_s: float | None = None
    climb_rate_mps: float = 2.5
    descent_rate_mps: float = 2.5
    vertical_tas_mps: float | None = None


class Envelope(Protocol):
    """What guidance needs to know of the aircraft to reject a plan before flight."""

    def tas_limits_mps(self, alt_m: float, mass_kg: float) -> tuple[float, float]: ...

    def max_climb_rate_mps(self, tas_mps: float, alt_m: float, mass_kg: float) -> float: ...


@dataclass(frozen=True)
class FlightPlan:
    """Waypoints 0..n and legs 0..n-1 (leg i goes from waypoint i to waypoint i+1), and the
    radius of the fly-by turns the plan was priced with (m; None: guidance chooses it from the
    plan's speeds and its bank limit; 0: no turns), and the ground track at waypoint 0 when
    the plan begins with a turn onto its first leg (rad from north; None: on its course)."""

    waypoints: tuple[Waypoint, ...]
    legs: tuple[LegTarget, ...]
    turn_radius_m: float | None = None
    start_course_rad: float | None = None

    def __post_init__(self) -> None:
        if self.start_course_rad is not None and not math.isfinite(self.start_course_rad):
            raise FlightPlanError(f"start_course_rad must be finite, got {self.start_course_rad}")
        if self.turn_radius_m is not None and not (
                math.isfinite(self.turn_radius_m) and self.turn_radius_m >= 0):
            raise FlightPlanError(f"turn_radius_m must be a finite number >= 0, got "
                                  f"{self.turn_radius_m}")
        if len(self.waypoints) < 2:
            raise FlightPlanError("a flight plan needs at least two waypoints")
        if len(self.legs) != len(self.waypoints) - 1:
            raise FlightPlanError(
                f"{len(self.waypoints)} waypoints need {len(self.waypoints) - 1} legs, "
                f"got {len(self.legs)}")
        for wp in self.waypoints:
            if not (-90 <= wp.lat_deg <= 90 and -180 <= wp.lon_deg <= 360
                    and math.isfinite(wp.alt_m)
                    and MIN_WAYPOINT_ALT_M <= wp.alt_m <= MAX_WAYPOINT_ALT_M):
                raise FlightPlanError(f"waypoint {wp.name}: position {wp} out of range")
        last_time = -math.inf
        for i, leg in enumerate(self.legs):
            where = f"leg {self.waypoints[i].name}->{self.waypoints[i + 1].name}"
            if not (leg.tas_mps > 0 and math.isfinite(leg.tas_mps)):
                raise FlightPlanError(f"{where}: tas_mps must be positive, got {leg.tas_mps}")
            if leg.vertical_tas_mps is not None and not (
                    leg.vertical_tas_mps > 0 and math.isfinite(leg.vertical_tas_mps)):
                raise FlightPlanError(f"{where}: vertical_tas_mps must be positive, got "
                                      f"{leg.vertical_tas_mps}")
            if leg.climb_rate_mps <= 0 or leg.descent_rate_mps <= 0:
                raise FlightPlanError(f"{where}: climb and descent rates must be positive")
            if leg.arrival_time_s is not None:
                if leg.arrival_time_s <= last_time:
                    raise FlightPlanError(f"{where}: arrival time {leg.arrival_time_s} s is not "
                                          f"after the previous one ({last_time} s)")
                last_time = leg.arrival_time_s


def check_flyable(plan: FlightPlan, envelope: Envelope, *, mass_kg: float,
                  leg_lengths_m: Sequence[float],
                  ground_speeds_mps: Sequence[float] | None = None,
                  settings: FlyabilitySettings | None = None) -> None:
    """Reject before flight a plan the aircraft cannot fly: a speed outside the TAS band at
    either end of a leg, or an altitude change the climb (or descent) rate cannot achieve
    within the leg (its duration from the ground speed in the known wind, else the TAS).
    Raises FlightPlanError naming leg, value and limit."""
    speeds = ground_speeds_mps or [leg.tas_mps for leg in plan.legs]
    fraction_max = (settings or FlyabilitySettings()).climb_leg_fraction_max
    for i, (leg, length) in enumerate(zip(plan.legs, leg_lengths_m, strict=True)):
        a, b = plan.waypoints[i], plan.waypoints[i + 1]
        where = f"leg {a.name}->{b.name}"
        dh = b.alt_m - a.alt_m
        split = leg.vertical_tas_mps is not None and dh != 0
        # one TAS: the band at both ends; split: the level TAS at the end, the vertical TAS
        # above both ends' minimum and below the maximum of both ends (climb) or the top
        checks = [(leg.tas_mps, alt, True, True) for alt in (a.alt_m, b.alt_m)]
        if split:
            checks = [(leg.tas_mps, b.alt_m, True, True),
                      (leg.vertical_tas_mps, a.alt_m, True, True),
                      (leg.vertical_tas_mps, b.alt_m, True, dh > 0)]
        for tas, alt, check_lo, check_hi in checks:
            lo, hi = envelope.tas_limits_mps(alt, mass_kg)
            if (check_lo and tas < lo) or (check_hi and tas > hi):
                word = "too fast" if tas > hi else "too slow"
                raise FlightPlanError(
                    f"{where}: {word}: TAS {tas:.1f} m/s outside {lo:.1f}..{hi:.1f} m/s "
                    f"at {alt:.0f} m")
        vertical_tas = leg.vertical_tas_mps if split else leg.tas_mps
        if dh > 0:
            available = envelope.max_climb_rate_mps(vertical_tas, max(a.alt_m, b.alt_m),
                                                    mass_kg)
            if leg.climb_rate_mps > available:
                raise FlightPlanError(
                    f"{where}: too steep: climb rate {leg.climb_rate_mps:.2f} m/s exceeds "
                    f"{available:.2f} m/s available at {vertical_tas:.1f} m/s")
        rate = leg.climb_rate_mps if dh > 0 else leg.descent_rate_mps
        needed_s = abs(dh) / rate
        if split:  # the vertical phase's ground, at its TAS plus the leg's wind, vs the leg's
            vertical_m = needed_s * (speeds[i] - leg.tas_mps + vertical_tas)
            if vertical_m > fraction_max * length:
                raise FlightPlanError(
                    f"{where}: too steep: {dh:+.0f} m at {rate:.2f} m/s covers {vertical_m:.0f} m "
                    f"at {vertical_tas:.1f} m/s, the leg is {length:.0f} m")
            continue
        leg_s = length / speeds[i]
        if needed_s > fraction_max * leg_s:  # altitude reached before the next waypoint
            raise FlightPlanError(
                f"{where}: too steep: {dh:+.0f} m at {rate:.2f} m/s takes {needed_s:.0f} s, "
                f"the leg lasts {leg_s:.0f} s at {speeds[i]:.1f} m/s ground speed")
