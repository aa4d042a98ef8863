"""Scenario files: typed TOML access (`toml_table`), the frozen specs (`spec`), the timeline of
events (`events`), `extends` chains (`extends`), positions in km (`positions`), ground stations
(`stations`), runways and `[flight]` (`runways`), ranges and their per-seed draw (`ranges`,
`draw.realise`) and the loader (`loader.load_scenario`)."""

from bench.scenario.events import (
    AbortEvent,
    EngineStopEvent,
    Event,
    EventKind,
    FuelLeakEvent,
    NewWaypoint,
    ObjectiveEvent,
    PowerLossEvent,
    ThreatEvent,
    TimeWindowEvent,
    Trigger,
    WindEvent,
)
from bench.scenario.loader import load_scenario
from bench.scenario.ranges import Uniform
from bench.scenario.spec import (
    NODE_TYPES,
    Checks,
    DangerZoneSpec,
    Expectations,
    FlightSpec,
    ObjectiveSpec,
    RunwaySpec,
    Scenario,
    StationSpec,
    SubsetSpec,
    WaypointSpec,
)

__all__ = [
    "NODE_TYPES",
    "AbortEvent",
    "Checks",
    "DangerZoneSpec",
    "EngineStopEvent",
    "Event",
    "EventKind",
    "Expectations",
    "FlightSpec",
    "FuelLeakEvent",
    "NewWaypoint",
    "ObjectiveEvent",
    "ObjectiveSpec",
    "PowerLossEvent",
    "RunwaySpec",
    "Scenario",
    "StationSpec",
    "SubsetSpec",
    "ThreatEvent",
    "TimeWindowEvent",
    "Trigger",
    "Uniform",
    "WaypointSpec",
    "WindEvent",
    "load_scenario",
]
