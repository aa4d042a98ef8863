"""Engine-out glide reach: which landing fields a glide reaches, wind included, and the glide plan.

`glide_reach(state, wind_en_mps, fields, model)` answers, for every field: the turn from the
aircraft's heading onto the track to the field, the straight glide down that track at the
speed-to-fly, the height over the field on arrival and its margin above the height the
engine-out approach needs there ("high key"), the time, and the plan to fly it (then a
descending orbit down to the approach height). Everything is planar ENU (m), altitudes MSL (m),
speeds m/s, courses and headings from true north, clockwise (rad); the wind is constant.

Physics (steady glide, small flight-path angle where stated):
- Speed-to-fly: along a track with wind component a along it and c across it, the air velocity
  must cancel c, so the ground speed is sqrt(Vh^2 - c^2) + a (Vh the horizontal TAS); the speed
  that covers the most ground per metre of height maximises (sqrt(Vh^2 - c^2) + a) / sink(V)
  (the classic speed-to-fly into wind). It is solved per altitude band (the polar changes with
  density), on a speed grid refined by a parabola through the best three points.
- Arrival height: the distance per metre of height integrated down from the start of the
  straight glide until the distance to the field is covered.
- Energy: the speed change from the current TAS to the glide speed is worth (V0^2 - V1^2)/(2 g)
  of height, added at the start.
- Turn at bank phi (load factor n = 1/cos phi): the same lift coefficient as a 1-g glide at
  V/sqrt(n) gives the sink n^1.5 sink_1g(V / sqrt(n)) (exact for a parabolic drag polar:
  A V^3 + B n^2 / V); it is flown at max(speed-to-fly, sqrt(n) x the minimum glide speed), so
  that the turn keeps the 1-g stall margin; turn rate g tan(phi) / V, radius V^2 / (g tan(phi))
  in the air mass, which drifts with the wind. The turn ends when the ground track points at
  the field (fixed point of the exit position and the heading that track needs).
- Orbit: a circle tangent to the final track at the field, its radius sized for the bank limit
  at the highest ground speed (TAS + wind), flown down to the approach height.

The planner sees the aircraft only through `GlideModel` (aircraft.glide.GlidePolar is one).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import Enum
from typing import Protocol, runtime_checkable

import numpy as np

from planner.flight_path import G0_MPS2, turn_radius_m


@runtime_checkable
class GlideModel(Protocol):
    """Engine-out glide polar in SI: TAS m/s, sink m/s positive down, mass kg, altitude m MSL."""

    def min_tas_mps(self, mass_kg: float, alt_m: float) -> float:
        """Lowest usable glide TAS (stall margin), 1 g."""
        ...

    def max_tas_mps(self, mass_kg: float, alt_m: float) -> float:
        """Highest glide TAS the polar knows."""
        ...

    def sinks_mps(self, tas_mps: np.ndarray, mass_kg: float, alt_m: float) -> np.ndarray:
        """1-g sink at each TAS of an array; NaN outside the usable speeds."""
        ...


@dataclass(frozen=True)
class GlideStart:
    """The aircraft when the glide begins (ENU m, m MSL, kg, rad from north, m/s)."""

    east_m: float
    north_m: float
    alt_m: float
    mass_kg: float
    heading_rad: float  # air heading (the nose), not the ground track
    tas_mps: float

    @classmethod
    def from_ground_velocity(cls, east_m: float, north_m: float, alt_m: float, mass_kg: float,
                             v_east_mps: float, v_north_mps: float,
                             wind_en_mps: tuple[float, float]) -> GlideStart:
        """From the ground velocity and the wind: the air velocity is their difference, its
        direction the heading and its size the (horizontal) TAS."""
        ae, an = v_east_mps - wind_en_mps[0], v_north_mps - wind_en_mps[1]
        return cls(east_m, north_m, alt_m, mass_kg, math.atan2(ae, an), math.hypot(ae, an))


@dataclass(frozen=True)
class LandingField:
    """A landing option: id, ENU position (m), elevation (m MSL) and the height above it the
    engine-out approach needs on arrival (m, "high key")."""

    id: str
    east_m: float
    north_m: float
    elevation_m: float
    approach_height_m: float = 300.0


@dataclass(frozen=True, kw_only=True)
class GlideSettings:
    """Options of the reach computation (SI, rad)."""

    turn_bank_rad: float = math.radians(20.0)  # below the L1 limit (25 deg): room for gusts
    orbit_bank_rad: float = math.radians(20.0)  # at the highest ground speed of the orbit
    orbit_direction: int = -1  # -1 left-hand orbit, +1 right-hand
    band_m: float = 25.0  # altitude step of the integration (the polar changes ~1 %/300 m)
    speeds: int = 121  # speed grid per band, refined by a parabola
    min_margin_m: float = 0.0  # arrival this far above the approach height at least: reachable
    below_fields_m: float = 1000.0  # the integration continues this far below the lowest field
    turn_iterations: int = 12  # fixed point of the turn's exit (converges in ~4)

    def __post_init__(self) -> None:
        for name in ("turn_bank_rad", "orbit_bank_rad"):
            if not 0.0 < getattr(self, name) < math.radians(60.0):
                raise ValueError(f"GlideSettings.{name} = {getattr(self, name)} outside 0..60 deg")
        if self.orbit_direction not in (-1, 1):
            raise ValueError(f"GlideSettings.orbit_direction = {self.orbit_direction}: -1 or 1")
        if not (self.band_m > 0 and self.speeds >= 5):
            raise ValueError("GlideSettings: band_m > 0 and speeds >= 5 needed")


class GlideStatus(Enum):
    """Whether a field is within glide reach (arrives with at least the required margin)."""

    REACHABLE = "reachable"
    OUT_OF_REACH = "out_of_reach"


@dataclass(frozen=True)
class GlideTurn:
    """The turn onto the track: direction (+1 right, -1 left, 0 none), bank, TAS, heading change
    in the air (rad, >= 0), air-mass radius (m), time (s), height it costs (m, with the polar at
    bank) and where it ends over the ground (ENU m)."""

    direction: int
    bank_rad: float
    tas_mps: float
    sink_mps: float
    change_rad: float
    radius_m: float
    time_s: float
    height_loss_m: float
    exit_en: tuple[float, float]


@dataclass(frozen=True)
class GlidePlan:
    """What guidance flies (`guidance.glide.GlideRoute`): the turn, the track from its exit to
    the field, the speed to fly against altitude on the track and in the orbit, the orbit."""

    field_id: str
    status: GlideStatus
    start_en: tuple[float, float]
    turn_direction: int
    turn_bank_rad: float
    turn_tas_mps: float
    turn_sink_mps: float
    track_en: tuple[tuple[float, float], tuple[float, float]]  # turn exit, field
    field_en: tuple[float, float]
    course_rad: float  # ground course of the track
    schedule_alt_m: tuple[float, ...]  # of the track's speeds, ascending
    track_tas_mps: tuple[float, ...]  # speed-to-fly on the track at those altitudes
    track_sink_mps: tuple[float, ...]
    orbit_alt_m: tuple[float, ...]  # of the orbit's speeds, ascending (arrival to approach)
    orbit_tas_mps: tuple[float, ...]  # calm-air best glide, kept sqrt(n) above the minimum
    orbit_sink_mps: tuple[float, ...]  # at the orbit's mean bank
    arrival_alt_m: float  # expected over the field, m MSL
    approach_alt_m: float  # field elevation + approach height, m MSL
    orbit_centre_en: tuple[float, float]
    orbit_radius_m: float
    orbit_direction: int
    orbit_bank_rad: float
    time_to_field_s: float
    orbit_time_s: float  # down to the approach height (0 when arriving below it)


@dataclass(frozen=True)
class GlideOption:
    """One field's answer: status, margin (m, arrival less approach height; negative: the
    deficit), straight distance after the turn (m), the TAS and ground speed at the start of
    the straight, the time to the field, how far the glide reaches toward it (m along the
    track, to the approach height and to the field's elevation), and its plan."""

    field_id: str
    status: GlideStatus
    margin_m: float
    arrival_alt_m: float
    distance_m: float
    tas_mps: float
    ground_speed_mps: float
    time_to_field_s: float
    reach_m: float
    reach_en: tuple[float, float]
    ground_reach_m: float
    ground_reach_en: tuple[float, float]
    turn: GlideTurn
    plan: GlidePlan = field(repr=False)


@dataclass(frozen=True)
class GlideReach:
    """Every field, best first (reachable by margin, then out of reach by smallest deficit)."""

    options: tuple[GlideOption, ...]

    @property
    def any_reachable(self) -> bool:
        return bool(self.options) and self.options[0].status is GlideStatus.REACHABLE

    @property
    def best(self) -> GlideOption:
        """The field to glide to: the reachable one with most margin, else the least short."""
        return self.options[0]


# ----- the polar on altitude bands -----------------------------------------------------------

class _Bands:
    """The polar on descending altitude bands (edges e_0 > ... > e_B) for one mass: a speed grid
    per band and its sinks, computed once for every field and track."""

    def __init__(self, model: GlideModel, mass_kg: float, top_m: float, bottom_m: float,
                 settings: GlideSettings):
        n = max(1, math.ceil((top_m - bottom_m) / settings.band_m))
        self.edges = top_m - settings.band_m * np.arange(n + 1)
        self.mids = 0.5 * (self.edges[:-1] + self.edges[1:])
        rows = []
        for h in self.mids:
            lo, hi = model.min_tas_mps(mass_kg, float(h)), model.max_tas_mps(mass_kg, float(h))
            v = np.linspace(lo, hi, settings.speeds)
            rows.append((v, model.sinks_mps(v, mass_kg, float(h))))
        self.tas = np.array([r[0] for r in rows])
        self.sink = np.array([r[1] for r in rows])
        if not np.all(np.isfinite(self.sink)) or np.any(self.sink <= 0.0):
            raise ValueError("glide model: sink not finite and positive over its speed band")
        self.vh = np.sqrt(np.maximum(self.tas**2 - self.sink**2, 0.0))

    def band_of(self, alt_m: float) -> int:
        return int(np.clip(np.searchsorted(-self.edges, -alt_m) - 1, 0, len(self.mids) - 1))

    def best(self, along_mps: float, cross_mps: float, rows: slice | int = slice(None)
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Per band: (distance per metre of height, TAS, sink, ground speed) at the speed-to-fly
        for wind (along, across) the track; distance per metre <= 0 where no speed makes way."""
        vh, v, s = np.atleast_2d(self.vh[rows]), np.atleast_2d(self.tas[rows]), \
            np.atleast_2d(self.sink[rows])
        inside = vh > abs(cross_mps)
        gs = np.where(inside, np.sqrt(np.maximum(vh**2 - cross_mps**2, 0.0)) + along_mps, -1e9)
        r = gs / s
        i, k = np.arange(r.shape[0]), np.argmax(r, axis=1)
        # a parabola through the best grid point and its neighbours (none at the band's ends)
        kc = np.clip(k, 1, r.shape[1] - 2)
        r0, r1, r2 = r[i, kc - 1], r[i, kc], r[i, kc + 1]
        curv = r0 - 2.0 * r1 + r2
        interior = (k == kc) & (curv < 0.0)
        delta = np.where(interior, 0.5 * (r0 - r2) / np.where(interior, curv, -1.0), 0.0)
        delta = np.clip(delta, -1.0, 1.0)
        r_best = np.where(interior, r1 - 0.25 * (r0 - r2) * delta, r[i, k])
        v_best = v[i, k] + delta * (v[:, 1] - v[:, 0])
        s_best = np.array([np.interp(vb, vr, sr) for vb, vr, sr in zip(v_best, v, s,
                                                                         strict=True)])
        return r_best, v_best, s_best, r_best * s_best


@dataclass(frozen=True)
class _Profile:
    """A straight glide's cumulative distance and time down the band edges (from e_0)."""

    edges: np.ndarray
    dist_m: np.ndarray
    time_s: np.ndarray
    per_m: np.ndarray  # distance per metre in each band (>= a tiny floor)

    def distance_at(self, alt_m: float) -> float:
        """Distance covered from e_0 down to `alt_m` (linear beyond the last edge)."""
        if alt_m < self.edges[-1]:
            return float(self.dist_m[-1] + self.per_m[-1] * (self.edges[-1] - alt_m))
        return float(np.interp(-alt_m, -self.edges, self.dist_m))

    def time_at(self, alt_m: float) -> float:
        if alt_m < self.edges[-1]:
            rate = (self.time_s[-1] - self.time_s[-2]) / (self.edges[-2] - self.edges[-1])
            return float(self.time_s[-1] + rate * (self.edges[-1] - alt_m))
        return float(np.interp(-alt_m, -self.edges, self.time_s))

    def alt_after(self, start_alt_m: float, distance_m: float) -> float:
        """Altitude reached after gliding `distance_m` from `start_alt_m`."""
        target = self.distance_at(start_alt_m) + distance_m
        if target > self.dist_m[-1]:
            return float(self.edges[-1] - (target - self.dist_m[-1]) / self.per_m[-1])
        return float(np.interp(target, self.dist_m, self.edges))


def _profile(bands: _Bands, per_m: np.ndarray, sink: np.ndarray) -> _Profile:
    per = np.maximum(per_m, 1e-6)  # no way made: a tiny rate, a huge (finite) deficit
    dh = bands.edges[:-1] - bands.edges[1:]
    zero = np.zeros(1)
    return _Profile(bands.edges, np.concatenate((zero, np.cumsum(per * dh))),
                    np.concatenate((zero, np.cumsum(dh / sink))), per)


# ----- turn and track ------------------------------------------------------------------------

def _wind_parts(course_rad: float, wind_en: tuple[float, float]) -> tuple[float, float]:
    """(along, across to the right) components of the wind on a ground course."""
    s, c = math.sin(course_rad), math.cos(course_rad)
    return wind_en[0] * s + wind_en[1] * c, wind_en[0] * c - wind_en[1] * s


def _turn_sink(model: GlideModel, tas_mps: float, n: float, mass_kg: float, alt_m: float
               ) -> float:
    return n**1.5 * float(model.sinks_mps(np.array([tas_mps / math.sqrt(n)]), mass_kg,
                                          alt_m)[0])


def _turn(start: GlideStart, target: tuple[float, float], wind_en: tuple[float, float],
          direction: int, bands: _Bands, model: GlideModel, settings: GlideSettings
          ) -> tuple[GlideTurn, float]:
    """The turn in `direction` until the ground track points at `target` (and the straight's
    start TAS)."""
    phi = settings.turn_bank_rad
    n = 1.0 / math.cos(phi)
    b0 = bands.band_of(start.alt_m)
    v_min = model.min_tas_mps(start.mass_kg, start.alt_m)
    p0 = (start.east_m, start.north_m)
    course = math.atan2(target[0] - p0[0], target[1] - p0[1])
    theta = 0.0
    v_straight = v_turn = v_min
    s_straight = math.nan
    exit_en = p0
    for _ in range(settings.turn_iterations):
        along, cross = _wind_parts(course, wind_en)
        _, v, s, _ = bands.best(along, cross, b0)
        v_straight, s_straight = float(v[0]), float(s[0])
        vh = math.sqrt(max(v_straight**2 - s_straight**2, 1e-9))
        heading = course + math.asin(max(-1.0, min(1.0, -cross / vh)))
        new = (direction * (heading - start.heading_rad)) % (2.0 * math.pi)
        if new > 2.0 * math.pi - 0.05:  # just past the heading: no turn this way
            new = 0.0
        theta = new
        v_turn = max(v_straight, v_min * math.sqrt(n))
        radius = turn_radius_m(v_turn, phi)
        t = theta * v_turn / (G0_MPS2 * math.tan(phi))
        psi0, psi = start.heading_rad, start.heading_rad + direction * theta
        air = (direction * radius * (math.cos(psi0) - math.cos(psi)),
               direction * radius * (math.sin(psi) - math.sin(psi0)))
        exit_en = (p0[0] + air[0] + wind_en[0] * t, p0[1] + air[1] + wind_en[1] * t)
        if math.hypot(target[0] - exit_en[0], target[1] - exit_en[1]) < 1.0:
            break
        new_course = math.atan2(target[0] - exit_en[0], target[1] - exit_en[1])
        if abs(math.remainder(new_course - course, 2.0 * math.pi)) < 1e-7:
            break
        course = new_course
    if theta == 0.0:
        return GlideTurn(0, phi, v_straight, s_straight, 0.0, 0.0, 0.0, 0.0, p0), v_straight
    sink = _turn_sink(model, v_turn, n, start.mass_kg, start.alt_m)
    t = theta * v_turn / (G0_MPS2 * math.tan(phi))
    return GlideTurn(direction, phi, v_turn, sink, theta, turn_radius_m(v_turn, phi), t,
                     sink * t, exit_en), v_straight


def _orbit(model: GlideModel, mass_kg: float, bands: _Bands, wind_en: tuple[float, float],
           settings: GlideSettings, low_m: float, high_m: float
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Orbit from `high_m` (the arrival) down to `low_m` (the approach height): altitudes
    (ascending band mids), TAS and mean sink there, and the radius (m). TAS: calm-air best
    glide kept sqrt(n_max) above the minimum speed; the bank over a ground-fixed circle varies
    with ground speed, tan(phi) = gs^2 / (g R), R sized for the bank limit at TAS + wind."""
    phi = settings.orbit_bank_rad
    n_max = 1.0 / math.cos(phi)
    w = math.hypot(*wind_en)
    rows = slice(bands.band_of(high_m + settings.band_m),
                 bands.band_of(low_m - settings.band_m) + 1)
    mids = bands.mids[rows]
    _, v_calm, _, _ = bands.best(0.0, 0.0, rows)
    v_min = np.array([model.min_tas_mps(mass_kg, float(h)) for h in mids])
    v_orbit = np.maximum(v_calm, v_min * math.sqrt(n_max))
    radius = turn_radius_m(float(v_orbit[bands.band_of(high_m) - rows.start]) + w, phi)
    ang = np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False)
    sinks = []
    for h, v in zip(mids, v_orbit, strict=True):
        gs = v + w * np.cos(ang)  # ground speed round the circle (air course ~ ground course)
        # bank limited to the orbit's (higher bands fly faster on the same circle)
        n = np.minimum(np.sqrt(1.0 + (gs**2 / (G0_MPS2 * radius)) ** 2), n_max)
        s = n**1.5 * model.sinks_mps(v / np.sqrt(n), mass_kg, float(h))
        sinks.append(float(np.mean(s)))
    return mids[::-1], v_orbit[::-1], np.array(sinks[::-1]), radius


def _floats(values: np.ndarray) -> tuple[float, ...]:
    return tuple(float(x) for x in values)


def _point_along(a: tuple[float, float], b: tuple[float, float], d_m: float
                 ) -> tuple[float, float]:
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    f = 0.0 if length == 0.0 else d_m / length
    return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]))


@dataclass(frozen=True)
class _Straight:
    """The straight glide after one turn: course, distance, wind-optimal speeds per band, the
    cumulative profile and the altitude it starts from (energy and turn included)."""

    turn: GlideTurn
    course_rad: float
    distance_m: float
    tas: np.ndarray
    sink: np.ndarray
    gs: np.ndarray
    profile: _Profile
    start_alt_m: float
    arrival_alt_m: float


def _straight(start: GlideStart, target: tuple[float, float], wind_en: tuple[float, float],
              direction: int, bands: _Bands, model: GlideModel, settings: GlideSettings
              ) -> _Straight:
    turn, v_straight = _turn(start, target, wind_en, direction, bands, model, settings)
    q = turn.exit_en
    dist = math.hypot(target[0] - q[0], target[1] - q[1])
    course = math.atan2(target[0] - q[0], target[1] - q[1]) if dist > 0 else start.heading_rad
    per_m, v, s, gs = bands.best(*_wind_parts(course, wind_en))
    prof = _profile(bands, per_m, s)
    h1 = (start.alt_m + (start.tas_mps**2 - v_straight**2) / (2.0 * G0_MPS2)
          - turn.height_loss_m)
    return _Straight(turn, course, dist, v, s, gs, prof, h1, prof.alt_after(h1, dist))


def _option(start: GlideStart, fld: LandingField, wind_en: tuple[float, float], bands: _Bands,
            model: GlideModel, settings: GlideSettings) -> GlideOption:
    """The field's glide, turning the way that arrives higher."""
    target = (fld.east_m, fld.north_m)
    g = max((_straight(start, target, wind_en, d, bands, model, settings) for d in (1, -1)),
            key=lambda x: x.arrival_alt_m)
    prof, h1, turn, q = g.profile, g.start_alt_m, g.turn, g.turn.exit_en
    approach = fld.elevation_m + fld.approach_height_m
    margin = g.arrival_alt_m - approach
    t_field = turn.time_s + prof.time_at(g.arrival_alt_m) - prof.time_at(h1)
    reach = min(g.distance_m, max(0.0, prof.distance_at(approach) - prof.distance_at(h1)))
    ground = min(g.distance_m,
                 max(0.0, prof.distance_at(fld.elevation_m) - prof.distance_at(h1)))
    status = (GlideStatus.REACHABLE if margin >= settings.min_margin_m
              else GlideStatus.OUT_OF_REACH)
    orbit_alt, v_orbit, s_orbit, radius = _orbit(model, start.mass_kg, bands, wind_en,
                                                 settings, approach,
                                                 max(g.arrival_alt_m, approach))
    d_o = settings.orbit_direction
    centre = (target[0] + d_o * radius * math.cos(g.course_rad),
              target[1] - d_o * radius * math.sin(g.course_rad))
    orbit_time = max(0.0, margin) / float(np.interp(0.5 * (g.arrival_alt_m + approach),
                                                    orbit_alt, s_orbit))
    plan = GlidePlan(
        field_id=fld.id, status=status, start_en=(start.east_m, start.north_m),
        turn_direction=turn.direction, turn_bank_rad=turn.bank_rad, turn_tas_mps=turn.tas_mps,
        turn_sink_mps=turn.sink_mps, track_en=(q, target), field_en=target,
        course_rad=g.course_rad, schedule_alt_m=_floats(bands.mids[::-1]),
        track_tas_mps=_floats(g.tas[::-1]), track_sink_mps=_floats(g.sink[::-1]),
        orbit_alt_m=_floats(orbit_alt), orbit_tas_mps=_floats(v_orbit),
        orbit_sink_mps=_floats(s_orbit),
        arrival_alt_m=g.arrival_alt_m, approach_alt_m=approach, orbit_centre_en=centre,
        orbit_radius_m=radius, orbit_direction=d_o, orbit_bank_rad=settings.orbit_bank_rad,
        time_to_field_s=t_field, orbit_time_s=orbit_time)
    b1 = bands.band_of(h1)
    return GlideOption(
        field_id=fld.id, status=status, margin_m=margin, arrival_alt_m=g.arrival_alt_m,
        distance_m=g.distance_m, tas_mps=float(g.tas[b1]), ground_speed_mps=float(g.gs[b1]),
        time_to_field_s=t_field, reach_m=reach, reach_en=_point_along(q, target, reach),
        ground_reach_m=ground, ground_reach_en=_point_along(q, target, ground), turn=turn,
        plan=plan)


def glide_reach(start: GlideStart, wind_en_mps: tuple[float, float],
                fields: Sequence[LandingField], model: GlideModel,
                settings: GlideSettings | None = None) -> GlideReach:
    """Every field's glide: turn, straight glide at the speed-to-fly, arrival height and margin,
    time, plan; sorted best first (`GlideReach`). `wind_en_mps` is the wind's (east, north)
    velocity (where it blows to), constant with height."""
    settings = settings or GlideSettings()
    if not fields:
        raise ValueError("glide_reach: no landing fields given")
    values = (start.east_m, start.north_m, start.alt_m, start.mass_kg, start.heading_rad,
              start.tas_mps, *wind_en_mps)
    if not all(math.isfinite(v) for v in values) or start.mass_kg <= 0 or start.tas_mps < 0:
        raise ValueError(f"glide_reach: start state or wind not finite/positive: {start}")
    for f in fields:
        if not all(math.isfinite(v) for v in (f.east_m, f.north_m, f.elevation_m,
                                               f.approach_height_m)) or f.approach_height_m < 0:
            raise ValueError(f"glide_reach: field '{f.id}': position, elevation or approach "
                             "height not finite / negative")
    wind = (float(wind_en_mps[0]), float(wind_en_mps[1]))
    top = start.alt_m + start.tas_mps**2 / (2.0 * G0_MPS2) + settings.band_m
    bottom = min(f.elevation_m for f in fields) - settings.below_fields_m
    bands = _Bands(model, start.mass_kg, top, bottom, settings)
    options = [_option(start, f, wind, bands, model, settings) for f in fields]
    options.sort(key=lambda o: (o.status is not GlideStatus.REACHABLE, -o.margin_m, o.field_id))
    return GlideReach(tuple(options))
