"""The validated scenario as plain frozen data (SI units), built by `bench.scenario.loader`."""

from __future__ import annotations

import math
from dataclasses import dataclass

from aircraft.units import MPS_PER_KT
from bench.scenario.events import Event
from bench.scenario.ranges import Uniform

NODE_TYPES = ("TOW", "ENU", "EXU", "ENO", "EXO", "TW", "LW")


@dataclass(frozen=True)
class WaypointSpec:
    """A waypoint: position (deg, m MSL), arrival window (s from the start), station range."""

    id: str
    type: str
    lat_deg: float
    lon_deg: float
    alt_m: float
    window_s: tuple[float, float]
    in_station_range: bool


@dataclass(frozen=True)
class SubsetSpec:
    """A subset of the partition W: its waypoints and the subsets that may follow it."""

    id: str
    nodes: tuple[str, ...]
    disjunctive: bool
    successors: tuple[str, ...]


@dataclass(frozen=True)
class ObjectiveSpec:
    """An observation from an entry subset to an exit subset, its profit (money), window (s)."""

    id: str
    profit: float
    entry: str
    exit: str
    window_s: tuple[float, float]


@dataclass(frozen=True)
class DangerZoneSpec:
    """A half-ball danger zone: centre (deg), radius (m), kill rate (1/s)."""

    id: str
    lat_deg: float
    lon_deg: float
    radius_m: float
    kill_rate_per_s: float


@dataclass(frozen=True)
class StationSpec:
    """A ground station: position (deg) and the range (m, horizontal, on the ellipsoid) within
    which a waypoint's data is transmitted."""

    id: str
    lat_deg: float
    lon_deg: float
    range_m: float


@dataclass(frozen=True)
class RunwaySpec:
    """A runway: its threshold (deg, and m east / north in the mission's ENU frame,
    `bench.scenario.mission.origin_frame`), elevation (m MSL), true heading (deg, [0, 360): the
    direction of take-off and landing from the threshold), length and width (m), and its far
    end (the point `length_m` from the threshold along `heading_deg` on the ellipsoid; deg and
    mission ENU m). `derived`: made by the loader at a TOW or LW that names no runway
    (`[flight]` take-off or landing on), not written in the file."""

    id: str
    lat_deg: float
    lon_deg: float
    east_m: float
    north_m: float
    elevation_m: float
    heading_deg: float
    length_m: float
    width_m: float
    end_lat_deg: float
    end_lon_deg: float
    end_east_m: float
    end_north_m: float
    derived: bool = False

    @property
    def heading_rad(self) -> float:
        """The true heading, rad (guidance's unit)."""
        return math.radians(self.heading_deg)


@dataclass(frozen=True)
class FlightSpec:
    """`[flight]`: which ends of the whole flight are flown (default neither: an airborne start
    over the TOW, the end on reaching the LW) and their settings: the default runway elevation
    (m MSL), the heights above the runway where the take-off phase ends and of the circuit (m),
    the approach's glide path (deg) and the crosswind limit (m/s; kt in the file)."""

    takeoff: bool = False
    landing: bool = False
    field_elevation_m: float = 0.0
    climb_out_agl_m: float = 150.0
    pattern_agl_m: float = 300.0
    glide_path_deg: float = 3.0
    crosswind_limit_mps: float = 15.0 * MPS_PER_KT


@dataclass(frozen=True)
class Checks:
    """Tolerances of the run's checks (defaults documented in scenarios/README.md)."""

    fuel_rel_tol: float = 0.015
    time_rel_tol: float = 0.01
    window_tol_s: float = 30.0
    exposure_rel_tol: float = 0.10
    exposure_abs_tol: float = 1e-4


@dataclass(frozen=True)
class Expectations:
    """What must happen in flight (supervision scenarios): replan count bounds, the longest
    allowed delay from a failure's onset to its alarm, and whether an engine-out glide is
    expected to reach a landing waypoint."""

    replans_min: int = 0
    replans_max: int = 1000
    detection_delay_max_s: float = 600.0
    #: after an engine stop, whether the glide must find a landing waypoint within reach
    #: (`[checks] glide_reachable`; None: no expectation, the prediction is judged only)
    glide_reachable: bool | None = None


@dataclass(frozen=True)
class Scenario:
    """A mission, its aircraft loading and environment, the planner settings and the checks.

    `text` is the loaded file's own text; `sources` is (path, text) of every file of its
    `extends` chain, base first, the loaded file last."""

    path: str
    name: str
    description: str
    origin_lat_deg: float
    origin_lon_deg: float
    fuel_kg: float
    payload_kg: float
    reserve_kg: float
    wind_from_deg: float | Uniform  # a range until drawn (bench.scenario.draw.realise)
    wind_mps: float | Uniform
    turbulence: int
    price: float
    fuel_cost_per_kg: float
    time_cost_per_s: float
    algorithm: str
    budget_nodes: int
    close_budget_nodes: int
    replan_latency_s: float
    close_latency_s: float
    waypoints: tuple[WaypointSpec, ...]
    subsets: tuple[SubsetSpec, ...]
    objectives: tuple[ObjectiveSpec, ...]
    zones: tuple[DangerZoneSpec, ...]
    checks: Checks
    expect: Expectations
    events: tuple[Event, ...]
    text: str
    sources: tuple[tuple[str, str], ...]
    #: the scenario's own seed of turbulence and noise (the command line's `--seed` overrides
    #: it; None: 0)
    seed: int | None = None
    #: `[planner] module`: an external planner, "package.module:function" (None: the built-in
    #: planner of the seed paper)
    planner_module: str | None = None
    #: `[[stations]]`: the ground stations from which the EXOs' `in_station_range` is derived
    stations: tuple[StationSpec, ...] = ()
    #: MIL-F-8785C wind at 20 ft AGL (m/s) that scales the turbulence below 2,000 ft AGL
    turbulence_wind_20ft_mps: float = 15.0
    #: what `realise` drew for a seed: (draw key, value in the file's unit), sorted by key
    drawn: tuple[tuple[str, float], ...] = ()
    #: `[[runways]]` in the file's order, then the runways derived at a TOW or LW (`derived`)
    runways: tuple[RunwaySpec, ...] = ()
    #: (waypoint id, runway id) of every TOW and LW that has a runway (named or derived)
    waypoint_runways: tuple[tuple[str, str], ...] = ()
    #: `[flight]`: take-off and landing flown or not, and their settings
    flight: FlightSpec = FlightSpec()

    def runway_of(self, waypoint_id: str) -> RunwaySpec | None:
        """The runway of a TOW or LW (named by its `runway`, or derived), None if it has none
        (no `runway` and `[flight]` takeoff / landing off, or not a TOW / LW)."""
        runway_id = dict(self.waypoint_runways).get(waypoint_id)
        if runway_id is None:
            return None
        return next(r for r in self.runways if r.id == runway_id)
