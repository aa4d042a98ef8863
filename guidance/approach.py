"""The approach's geometry, as plain data: from where the aircraft arrives to the final-approach
fix (FAF), as a `FlightPlan` that `guidance.guide.Guidance` flies with the autopilot.

Everything is laid out in the runway's frame (`guidance.runway`: `along` from the landing
threshold in the landing direction, `xtrack` positive to its right), at the pattern height
`pattern_height_m` above the runway:
- the FAF on the extended centreline, where the glide path (`glide_path_rad`, down to the
  runway at `aim_point_m` past the threshold, as `guidance.landing` flies it) is at pattern
  height: `faf_along_m = aim_point_m - pattern_height_m / tan(glide_path_rad)` (negative: before
  the threshold);
- the final-intercept point FI, `final_straight_m` before the FAF on the centreline: the
  aircraft is on the final course from FI to the FAF;
- the pattern: downwind on a line parallel to the runway `downwind_offset_m` to its left (left
  traffic: every turn a left turn) or right, flown against the landing direction from DS
  (abeam the runway's far end) to DE (abeam FI), then base from DE to FI, then final;
- straight-in instead of the pattern when the arrival is already aligned: behind FI, within
  `straight_in_sector_rad` of the extended centreline seen from FI, at least two turn radii
  from it, and with room to descend to pattern height on the way to FI;
- arriving too high to descend to pattern height by DS (at `descent_rate_mps`, using at most
  `DESCENT_LEG_FRACTION` of each fly-by leg's duration in the wind), a descending orbit over
  the field first: a square of side `downwind_offset_m` between the downwind line and the
  centreline, over the runway's far end, flown in the traffic direction, its last corner DS.
  As many sides are flown as the descent needs; the orbit is entered at the corner that makes
  it end at DS.

Every leg is flown at `tas_mps` with the fly-by turns of `planner.flight_path` at the radius of
the plan (`turn_radius_m`: the ground speed `tas_mps` plus the wind at guidance's fly-by bank);
legs shorter than two radii are refused (the turn's lead would eat them).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from guidance.flight_plan import FlightPlan, LegTarget, Waypoint
from guidance.guide import fly_by_bank_rad
from guidance.path import path_leg_lengths_m
from guidance.runway import Runway
from planner.flight_path import turn_radius_m

#: Fraction of a leg's duration its descent may take: below guidance's flyability limit
#: (`FlyabilitySettings.climb_leg_fraction_max` = 0.9), with a margin for the ground speed.
DESCENT_LEG_FRACTION = 0.8
#: More orbit sides than this (a 40-lap orbit) is a unit error in the arrival's altitude.
MAX_ORBIT_SIDES = 160


@dataclass(frozen=True)
class ApproachSettings:
    """Shape of the approach (SI, rad). `traffic` is "left" or "right"."""

    pattern_height_m: float = 300.0  # 1,000 ft, the usual circuit height (FAA AIM 4-3-3)
    glide_path_rad: float = math.radians(3.0)
    aim_point_m: float = 200.0  # as `LandingSettings.aim_point_m`
    traffic: str = "left"
    downwind_offset_m: float = 1500.0
    final_straight_m: float = 1500.0
    straight_in_sector_rad: float = math.radians(30.0)
    descent_rate_mps: float = 2.5
    climb_rate_mps: float = 2.5

    def __post_init__(self) -> None:
        if self.traffic not in ("left", "right"):
            raise ValueError(f"traffic must be 'left' or 'right', got {self.traffic!r}")
        if not math.radians(2.0) <= self.glide_path_rad <= math.radians(8.0):
            raise ValueError(f"glide_path_rad {self.glide_path_rad} outside 2..8 deg")
        for name in ("pattern_height_m", "downwind_offset_m", "final_straight_m",
                     "descent_rate_mps", "climb_rate_mps"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")

    @property
    def faf_along_m(self) -> float:
        """The FAF's distance along the runway from the threshold (m; negative: before it)."""
        return self.aim_point_m - self.pattern_height_m / math.tan(self.glide_path_rad)

    @property
    def side(self) -> float:
        """-1 for left traffic (the pattern left of the runway), +1 for right."""
        return -1.0 if self.traffic == "left" else 1.0


@dataclass(frozen=True)
class Approach:
    """What `plan_approach` worked out: the plan to the FAF and its pieces."""

    kind: str  # "straight_in" or "pattern"
    orbit_sides: int  # sides of the descending orbit flown (0: none)
    plan: FlightPlan  # from the arrival (waypoint 0) to the FAF (the last waypoint)
    turn_radius_m: float
    faf_along_m: float
    points_along_xtrack_m: tuple[tuple[float, float], ...]  # each waypoint in the runway frame


def _ground_speed_mps(tas_mps: float, course_rad: float, wind_en_mps: tuple[float, float]
                      ) -> float:
    """Ground speed along `course_rad` at `tas_mps` in the wind (air-mass velocity, m/s)."""
    ue, un = math.sin(course_rad), math.cos(course_rad)
    along = wind_en_mps[0] * ue + wind_en_mps[1] * un
    cross = wind_en_mps[0] * un - wind_en_mps[1] * ue
    if abs(cross) >= tas_mps:
        raise ValueError(f"wind {math.hypot(*wind_en_mps):.1f} m/s too strong for TAS "
                         f"{tas_mps:.1f} m/s")
    return along + math.sqrt(tas_mps**2 - cross**2)


def plan_approach(runway: Runway, arrival_lat_deg: float, arrival_lon_deg: float,
                  arrival_alt_m: float, *, tas_mps: float,
                  wind_en_mps: tuple[float, float] = (0.0, 0.0),
                  settings: ApproachSettings | None = None,
                  arrival_course_rad: float | None = None) -> Approach:
    """The approach from the arrival point (geodetic degrees, m MSL) to the FAF of `runway`,
    flown at `tas_mps` in the wind `wind_en_mps` (east, north air-mass velocity, m/s);
    `arrival_course_rad`, when given, is the ground track there (the plan begins with a turn
    onto its first leg). Raises ValueError on a geometry that cannot be flown."""
    st = settings or ApproachSettings()
    if not tas_mps > 0.0:
        raise ValueError(f"tas_mps must be positive, got {tas_mps}")
    radius = turn_radius_m(tas_mps + math.hypot(*wind_en_mps), fly_by_bank_rad())
    for name in ("downwind_offset_m", "final_straight_m"):
        if getattr(st, name) < 2.0 * radius:
            raise ValueError(f"{name} {getattr(st, name):.0f} m is shorter than two turn radii "
                             f"({2.0 * radius:.0f} m at {tas_mps:.1f} m/s plus the wind)")
    pattern_alt = runway.elevation_m + st.pattern_height_m
    faf = (st.faf_along_m, 0.0)
    fi = (st.faf_along_m - st.final_straight_m, 0.0)
    arrival = runway.along_xtrack_m(arrival_lat_deg, arrival_lon_deg)

    def build(kind: str, orbit: list[tuple[float, float]]) -> tuple[FlightPlan, list]:
        """The plan through `orbit` and the pattern (or straight in), its altitudes the
        lowest each fly-by leg's descent reaches, never below pattern height."""
        path = [*orbit, *([(runway.length_m, st.side * st.downwind_offset_m),
                             (fi[0], st.side * st.downwind_offset_m)]
                            if kind == "pattern" else []), fi, faf]
        points = [arrival, *path]
        names = ["ARR", *[f"ORB{i + 1}" for i in range(len(orbit))],
                 *(["DS", "DE"] if kind == "pattern" else []), "FI", "FAF"]
        where = [(arrival_lat_deg, arrival_lon_deg)]
        where += [runway.geodetic_of(a, x)[:2] for a, x in path]
        flat = FlightPlan(tuple(Waypoint(n, la, lo, pattern_alt)
                                for n, (la, lo) in zip(names, where, strict=True)),
                          tuple(LegTarget(tas_mps=tas_mps) for _ in path),
                          turn_radius_m=radius, start_course_rad=arrival_course_rad)
        lengths = path_leg_lengths_m(flat, radius)
        alts = [arrival_alt_m]  # a low arrival climbs on its first leg
        for (a, b), length in zip(itertools.pairwise(points), lengths, strict=True):
            course = runway.heading_rad + math.atan2(b[1] - a[1], b[0] - a[0])
            drop = (DESCENT_LEG_FRACTION * st.descent_rate_mps * length
                    / _ground_speed_mps(tas_mps, course, wind_en_mps))
            alts.append(max(pattern_alt, alts[-1] - drop))
        waypoints = tuple(Waypoint(w.name, w.lat_deg, w.lon_deg, alt)
                          for w, alt in zip(flat.waypoints, alts, strict=True))
        legs = tuple(LegTarget(tas_mps=tas_mps, climb_rate_mps=st.climb_rate_mps,
                               descent_rate_mps=st.descent_rate_mps) for _ in path)
        return FlightPlan(waypoints, legs, turn_radius_m=radius,
                          start_course_rad=arrival_course_rad), points

    behind = fi[0] - arrival[0]
    if (behind > 2.0 * radius
            and abs(math.atan2(arrival[1], behind)) <= st.straight_in_sector_rad):
        plan, points = build("straight_in", [])
        if plan.waypoints[1].alt_m <= pattern_alt + 1e-6:  # at pattern height by FI
            return Approach("straight_in", 0, plan, radius, st.faf_along_m, tuple(points))
    s, w, x0 = st.side, st.downwind_offset_m, runway.length_m
    corners = [(x0, s * w), (x0 - w, s * w), (x0 - w, 0.0), (x0, 0.0)]  # traffic direction
    orbit: list[tuple[float, float]] = []
    while True:  # the fewest orbit sides that bring it down to pattern height by DS
        plan, points = build("pattern", orbit)
        if plan.waypoints[len(orbit) + 1].alt_m <= pattern_alt + 1e-6:
            break
        if len(orbit) >= MAX_ORBIT_SIDES:
            raise ValueError(f"arrival {arrival_alt_m - pattern_alt:.0f} m above pattern "
                             f"height: more than {MAX_ORBIT_SIDES} orbit sides to lose it")
        orbit.insert(0, corners[(-len(orbit) - 1) % 4])
        if math.dist(orbit[0], arrival) < 2.0 * radius:  # no leg from a corner to itself:
            orbit.insert(0, corners[(-len(orbit) - 1) % 4])  # enter the orbit a side earlier
    kind = "pattern"
    return Approach(kind, len(orbit), plan, radius, st.faf_along_m, tuple(points))
