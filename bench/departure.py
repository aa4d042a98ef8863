"""The take-off a whole flight begins with, as the on-board system plans it: the runway, the
take-off speeds, the climb-out height and the take-off's cost from the calibrated table
(aircraft.takeoff_table), and the state the mission plan starts from.

The take-off ends at the climb-out point: `climb_out_agl_m` above the runway, `along_m` past
the start of the roll on the runway's heading. That point is the plan's take-off waypoint: the
mission's TOW node is moved there (position and altitude), and the plan starts at the take-off's
predicted time and fuel, heading along the runway (it begins with a turn onto its first leg,
`PlanState.course_rad`). A runway the scenario derived at the TOW (no runway given) is placed so
that its climb-out point is the TOW the scenario wrote; a given runway keeps its threshold, and
the TOW node moves to its climb-out point. SI, mission ENU (m)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from aircraft.performance import PerformanceTable
from aircraft.takeoff_table import TakeoffCost, TakeoffTable, takeoff_speeds
from bench.scenario import Scenario
from bench.scenario.mission import build_mission, initial_state, origin_frame, wind_east_north_mps
from guidance.frames import LocalFrame
from guidance.takeoff import Runway
from planner.mission import Mission
from planner.performance import PerformanceModel
from planner.plan import PlanState


@dataclass(frozen=True)
class Departure:
    """The planned take-off: where it rolls from (`runway`: the start of the roll is its
    threshold), its speeds (m/s TAS), the climb-out height above the runway (m), the headwind
    along the runway (m/s), its predicted cost, and the climb-out point (mission ENU m, the
    plan's TOW)."""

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


def plan_departure(*, runway_id: str, threshold_enu_m: tuple[float, float],
                   elevation_m: float, heading_rad: float, length_m: float, derived: bool,
                   tow_enu_m: tuple[float, float],
                   climb_out_agl_m: float, mass_kg: float, wind_en_mps: tuple[float, float],
                   frame: LocalFrame, table: PerformanceTable,
                   takeoff_table: TakeoffTable) -> Departure:
    """The take-off from a runway (threshold in mission ENU, elevation m MSL, true heading rad,
    length m) at `mass_kg` in the steady wind; `derived`: the scenario placed the runway at
    the TOW (`tow_enu_m`), so its threshold moves back along the heading until the climb-out
    point is the TOW."""
    vr, vy = takeoff_speeds(table, elevation_m, mass_kg)
    head = headwind_mps(wind_en_mps, heading_rad)
    cost = takeoff_table.cost(mass_kg=mass_kg, elevation_m=elevation_m, headwind_mps=head,
                              climb_out_agl_m=climb_out_agl_m)
    ux, uy = math.sin(heading_rad), math.cos(heading_rad)
    if derived:
        threshold_enu_m = (tow_enu_m[0] - cost.along_m * ux, tow_enu_m[1] - cost.along_m * uy)
    lat, lon, _ = frame.to_geodetic(threshold_enu_m[0], threshold_enu_m[1], 0.0)
    end = (threshold_enu_m[0] + cost.along_m * ux, threshold_enu_m[1] + cost.along_m * uy,
           elevation_m + climb_out_agl_m)
    return Departure(runway_id=runway_id,
                     runway=Runway(float(lat), float(lon), elevation_m, heading_rad, length_m),
                     derived=derived, vr_mps=vr, vy_mps=vy, climb_out_agl_m=climb_out_agl_m,
                     headwind_mps=head, cost=cost, climb_out_enu_m=end)


def depart(mission: Mission, state: PlanState, departure: Departure) -> tuple[Mission, PlanState]:
    """The mission with its TOW node at the climb-out point, and the state there after the
    take-off's predicted time and fuel, on the runway's heading."""
    nodes = tuple(dataclasses.replace(n, pos_m=departure.climb_out_enu_m)
                  if n.id == state.node_id else n for n in mission.nodes)
    fuel = departure.cost.fuel_kg
    return (dataclasses.replace(mission, nodes=nodes),
            dataclasses.replace(state, time_s=state.time_s + departure.cost.time_s,
                                fuel_kg=state.fuel_kg - fuel, mass_kg=state.mass_kg - fuel,
                                course_rad=departure.runway.heading_rad))


def planning_start(sc: Scenario, perf: PerformanceModel, table: PerformanceTable
                   ) -> tuple[Mission, PlanState, Departure | None]:
    """The mission, the state its plan starts from and the take-off before it (None: the
    flight starts airborne over the TOW, `[flight] takeoff` off): what `bench run`, `bench
    fly` and `bench plan` plan and fly alike."""
    mission, state = build_mission(sc, perf), initial_state(sc)
    if not sc.flight.takeoff:
        return mission, state, None
    rw = sc.runway_of(state.node_id)
    tow = mission.node(state.node_id).pos_m
    departure = plan_departure(
        runway_id=rw.id, threshold_enu_m=(rw.east_m, rw.north_m), elevation_m=rw.elevation_m,
        heading_rad=math.radians(rw.heading_deg), length_m=rw.length_m, derived=rw.derived,
        tow_enu_m=(tow[0], tow[1]), climb_out_agl_m=sc.flight.climb_out_agl_m,
        mass_kg=state.mass_kg, wind_en_mps=wind_east_north_mps(sc), frame=origin_frame(sc),
        table=table, takeoff_table=TakeoffTable())
    return (*depart(mission, state, departure), departure)
