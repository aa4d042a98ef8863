"""The take-off a whole flight begins with, as the on-board system plans it: the runway, the
take-off speeds, the climb-out height and the take-off's cost from the calibrated table
(aircraft.takeoff_table), and the state the mission plan starts from.

The take-off ends at the climb-out point: `climb_out_agl_m` above the runway, `along_m` past
the start of the roll on the runway's heading. The plan starts there, at the take-off's
predicted time and fuel, on the runway's heading, from a start node `DEPARTURE_NODE` (type IW)
whose one successor is the TOW: its first leg, the departure, climbs from the climb-out point
to the TOW at the TOW's altitude, priced and flown as any leg (the supervisor's TO phase lasts
to the TOW). A runway the scenario derived at the TOW (none given) is placed on its heading
before the TOW, so that the departure leg is long enough to climb to the TOW's altitude in
the lower half of the speed band; a given runway whose departure is too short to climb at the
band's slowest speed is refused. SI, mission ENU."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from aircraft.landing_table import LandingTable
from aircraft.performance import PerformanceTable
from aircraft.takeoff_table import TakeoffCost, TakeoffTable, takeoff_speeds
from aircraft.units import MPS_PER_KT
from bench.errors import ScenarioError
from bench.scenario import Scenario
from bench.scenario.mission import build_mission, initial_state, origin_frame, wind_east_north_mps
from bench.scenario.positions import enu_to_lat_lon
from guidance.takeoff import Runway
from planner.mission import Mission, Node, NodeType, Subset
from planner.performance import PerformanceModel, profile_rate_mps
from planner.plan import PlanState


@dataclass(frozen=True)
class Departure:
    """The planned take-off: where it rolls from (`runway`: the start of the roll is its
    threshold), its speeds (m/s TAS), the climb-out height above the runway (m), the headwind
    along the runway (m/s), its predicted cost, and the climb-out point (mission ENU m: the
    plan's start node, `DEPARTURE_NODE`)."""

    runway_id: str
    runway: Runway
    derived: bool
    vr_mps: float
    vy_mps: float
    climb_out_agl_m: float
    headwind_mps: float
    cost: TakeoffCost
    climb_out_enu_m: tuple[float, float, float]


def headwind_mps(wind_en_mps: tuple[float, float], heading_rad: float) -> float:
    """The wind's component against a heading (m/s; the wind is the air mass's velocity
    towards (east, north), so a headwind blows against the heading)."""
    return -(wind_en_mps[0] * math.sin(heading_rad) + wind_en_mps[1] * math.cos(heading_rad))


#: the plan's start node of a whole flight: the climb-out point
DEPARTURE_NODE = "DEP"
#: a derived runway's departure leg is as long as the climb to the TOW's altitude takes at
#: this fraction of the speed band at the climb-out (from its bottom: the lower half of the
#: band can fly it; the climb rate falls to 0 at the top), and at least `MIN_DEPARTURE_M`
DEPARTURE_BAND_FRACTION = 0.5
MIN_DEPARTURE_M = 3000.0


def runway_key(rw, waypoint_id: str) -> str:
    """Where a runway's problem lies in the file: `runways[ID]`, or, for a runway the loader
    derived, the waypoint it was derived at (its elevation is `[flight] field_elevation_m`)."""
    return (f"waypoints[{waypoint_id}] (its derived runway)" if rw.derived
            else f"runways[{rw.id}]")


def departure_distance_m(perf: PerformanceModel, *, tas_mps: float, alt_from_m: float,
                         alt_to_m: float, mass_kg: float, tailwind_mps: float) -> float:
    """Ground distance (m) the departure leg's climb (or descent) from `alt_from_m` to
    `alt_to_m` takes at `tas_mps` with the wind along the track, at the planner's profile
    rate (planner.performance.profile_rate_mps: the rule every leg is priced by)."""
    if alt_to_m == alt_from_m:
        return 0.0
    rate, _ = profile_rate_mps(perf, tas_mps, alt_from_m, alt_to_m, mass_kg)
    if rate <= 0.0:
        return math.inf
    return (tas_mps + tailwind_mps) * abs(alt_to_m - alt_from_m) / rate


def depart(mission: Mission, state: PlanState, departure: Departure) -> tuple[Mission, PlanState]:
    """The mission with the departure's start node at the climb-out point (successor: the
    TOW's subset), and the state there after the take-off's predicted time and fuel, on the
    runway's heading."""
    tow_subset = mission.subsets[mission.subset_of[mission.index[state.node_id]]].id
    node = Node(DEPARTURE_NODE, NodeType.IW, departure.climb_out_enu_m)
    sub = Subset(f"W_{DEPARTURE_NODE}", (DEPARTURE_NODE,), True, (tow_subset,))
    fuel = departure.cost.fuel_kg
    return (dataclasses.replace(mission, nodes=(*mission.nodes, node),
                                subsets=(*mission.subsets, sub)),
            dataclasses.replace(state, node_id=DEPARTURE_NODE,
                                time_s=state.time_s + departure.cost.time_s,
                                fuel_kg=state.fuel_kg - fuel, mass_kg=state.mass_kg - fuel,
                                course_rad=departure.runway.heading_rad))


def planning_start(sc: Scenario, perf: PerformanceModel, table: PerformanceTable
                   ) -> tuple[Mission, PlanState, Departure | None]:
    """The mission, the state its plan starts from and the take-off before it (None: the
    flight starts airborne over the TOW, `[flight] takeoff` off): what `bench run` and `bench
    plan` plan and fly alike. ScenarioError when a runway cannot be used in the known wind
    (take-off or landing outside their calibration, a crosswind over the limit on take-off, a
    runway shorter than the roll, no approach) or a given runway's departure leg is too short
    to climb to the TOW's altitude."""
    mission, state = build_mission(sc, perf), initial_state(sc)
    if sc.flight.landing:  # every LW can be landed on, heavy or light
        from bench.arrival import check_arrivals

        check_arrivals(sc, table, LandingTable(), (
            state.mass_kg, state.mass_kg - state.fuel_kg + sc.reserve_kg))
    if not sc.flight.takeoff:
        return mission, state, None
    rw = sc.runway_of(state.node_id)
    tow = mission.node(state.node_id).pos_m
    heading = math.radians(rw.heading_deg)
    wind = wind_east_north_mps(sc)
    key = runway_key(rw, state.node_id)
    vr, vy = takeoff_speeds(table, rw.elevation_m, state.mass_kg)
    takeoff_table = TakeoffTable()
    head = headwind_mps(wind, heading)
    limits = takeoff_table.limits()
    lo_w, hi_w = limits["headwind_mps"]
    if not lo_w <= head <= hi_w:
        raise ScenarioError(sc.path, key,
                            f"a {abs(head) / MPS_PER_KT:.1f} kt {'tail' if head < 0 else 'head'}"
                            f"wind on take-off (heading {rw.heading_deg:.0f}°); the take-off is "
                            f"calibrated from {-lo_w / MPS_PER_KT:.1f} kt of tailwind to "
                            f"{hi_w / MPS_PER_KT:.1f} kt of headwind: give a runway into the wind")
    lo_e, hi_e = limits["elevation_m"]
    if not lo_e <= rw.elevation_m <= hi_e:
        raise ScenarioError(sc.path, key, f"elevation {rw.elevation_m:g} m: the take-off is "
                            f"calibrated from {lo_e:g} to {hi_e:g} m")
    lo_m, hi_m = limits["mass_kg"]
    if not lo_m <= state.mass_kg <= hi_m:
        raise ScenarioError(sc.path, "aircraft", f"take-off mass {state.mass_kg:.0f} kg: the "
                            f"take-off is calibrated from {lo_m:g} to {hi_m:g} kg")
    cross = abs(wind[0] * math.cos(heading) - wind[1] * math.sin(heading))
    if cross > sc.flight.crosswind_limit_mps:
        raise ScenarioError(sc.path, key, f"{cross / MPS_PER_KT:.1f} kt of crosswind on "
                            f"take-off, over the {sc.flight.crosswind_limit_mps / MPS_PER_KT:.1f}"
                            f" kt limit ([flight] crosswind_limit_kt)")
    cost = takeoff_table.cost(mass_kg=state.mass_kg, elevation_m=rw.elevation_m,
                               headwind_mps=head,
                               climb_out_agl_m=sc.flight.climb_out_agl_m)
    if cost.ground_roll_m > rw.length_m:
        raise ScenarioError(sc.path, key, f"{rw.length_m:.0f} m long: the take-off's ground "
                            f"roll is {cost.ground_roll_m:.0f} m")
    out_alt = rw.elevation_m + sc.flight.climb_out_agl_m
    mass = state.mass_kg - cost.fuel_kg
    ux, uy = math.sin(heading), math.cos(heading)
    tail = -headwind_mps(wind, heading)
    lo, hi = table.tas_limits_mps(out_alt, mass)
    if rw.derived:
        need = departure_distance_m(perf, tas_mps=lo + DEPARTURE_BAND_FRACTION * (hi - lo),
                                    alt_from_m=out_alt, alt_to_m=tow[2], mass_kg=mass,
                                    tailwind_mps=tail)
        back = cost.along_m + max(need, MIN_DEPARTURE_M)
        threshold = (tow[0] - back * ux, tow[1] - back * uy)
    else:
        threshold = (rw.east_m, rw.north_m)
    out = (threshold[0] + cost.along_m * ux, threshold[1] + cost.along_m * uy, out_alt)
    if not rw.derived:
        course = math.atan2(tow[0] - out[0], tow[1] - out[1])  # of the departure leg
        along = wind[0] * math.sin(course) + wind[1] * math.cos(course)
        need = departure_distance_m(perf, tas_mps=lo, alt_from_m=out_alt,
                                    alt_to_m=tow[2], mass_kg=mass, tailwind_mps=along)
        have = math.hypot(tow[0] - out[0], tow[1] - out[1])
        if have < need:
            raise ScenarioError(sc.path, key,
                                f"the TOW is {have / 1000:.1f} km from the runway's climb-out "
                                f"point; climbing from there ({out_alt:.0f} m) to the TOW's "
                                f"{tow[2]:.0f} m needs at least {need / 1000:.1f} km")
    lat, lon = enu_to_lat_lon(origin_frame(sc), threshold[0], threshold[1])
    departure = Departure(
        runway_id=rw.id, runway=Runway(float(lat), float(lon), rw.elevation_m, heading,
                                       rw.length_m),
        derived=rw.derived, vr_mps=vr, vy_mps=vy, climb_out_agl_m=sc.flight.climb_out_agl_m,
        headwind_mps=-tail, cost=cost, climb_out_enu_m=out)
    return (*depart(mission, state, departure), departure)
