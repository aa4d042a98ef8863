"""The simulated world, i.e. the truth: the JSBSim aircraft, the failures and the wind injected
into it, the danger zones that exist and the exposure actually flown through them. The on-board
system never reads this module's state; it sees the world through sensors and messages."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from aircraft.flight import start_on_runway, start_trimmed
from aircraft.performance import PerformanceTable
from aircraft.sim import Aircraft, AircraftState
from aircraft.units import M_PER_FT
from bench.scenario.events import Event, FuelLeakEvent, PowerLossEvent
from bench.scenario.mission import wind_from_to_en_mps
from guidance.frames import LocalFrame
from planner.geometry import exposure_rate_per_s
from planner.mission import DangerZone


@dataclass(frozen=True)
class WorldSettings:
    """Constants of the simulated world, with their units and reasons."""

    floor_m: float = 100.0  # lowest altitude flown (MSL): there is no terrain model below it
    # MIL-F-8785C wind at 20 ft AGL (m/s), which scales the turbulence below 2,000 ft AGL: the
    # scenario's `turbulence_wind_20ft_kt` (bench.run passes it), by default the 15 m/s the
    # planner's turbulence costs were calibrated at (bench.scenario.limits)
    turbulence_wind_20ft_mps: float = 15.0


@dataclass(frozen=True)
class FailureOnset:
    """A failure injected into the aircraft, and when (mission s)."""

    event: Event
    onset_s: float


@dataclass
class World:
    """The truth of one flight. `exposure` is Σ λ·dt flown inside the zones that exist."""

    ac: Aircraft
    frame: LocalFrame
    zones: list[DangerZone]
    settings: WorldSettings = field(default_factory=WorldSettings)
    exposure: float = 0.0
    exposure_trace: list[tuple[float, float]] = field(default_factory=list)  # (mission s, Σλdt)
    failures: list[FailureOnset] = field(default_factory=list)
    ended: str = ""  # why the flight ended before its plan did (below the floor)
    # Work of the turbulence's vertical gusts: in a downdraft the altitude hold climbs out of
    # it. `gust_fuel_kg` is that climb priced at the table's fuel flow per m/s of climb (kg,
    # + = cost, - = saved): the part of a turbulent flight's fuel no plan can know.
    gust_fuel_kg: float = 0.0
    table: PerformanceTable | None = None
    _gust_m: float = 0.0  # ∫ w_down dt since the last pricing (m)

    @classmethod
    def start(cls, *, frame: LocalFrame, zones: tuple[DangerZone, ...], lat_deg: float,
              lon_deg: float, alt_m: float, tas_mps: float, heading_rad: float, fuel_kg: float,
              payload_kg: float, wind_en_mps: tuple[float, float], turbulence: int, seed: int,
              settings: WorldSettings | None = None,
              table: PerformanceTable | None = None) -> World:
        """A trimmed aircraft over the take-off waypoint, wind and seeded turbulence set;
        `table` prices the gusts' work in turbulence (`gust_fuel_kg`)."""
        settings = settings or WorldSettings()
        ac = Aircraft()
        start_trimmed(ac, lat_rad=math.radians(lat_deg), lon_rad=math.radians(lon_deg),
                      alt_m=alt_m, tas_mps=tas_mps, heading_rad=heading_rad, fuel_kg=fuel_kg,
                      payload_kg=payload_kg)
        return cls._in_air(ac, frame, zones, wind_en_mps, turbulence, seed, settings, table)

    @classmethod
    def on_runway(cls, *, frame: LocalFrame, zones: tuple[DangerZone, ...], lat_deg: float,
                  lon_deg: float, elevation_m: float, heading_rad: float, fuel_kg: float,
                  payload_kg: float, wind_en_mps: tuple[float, float], turbulence: int,
                  seed: int, settings: WorldSettings | None = None,
                  table: PerformanceTable | None = None) -> World:
        """The aircraft at rest on a runway (elevation m MSL, true heading rad) before brake
        release, wind and seeded turbulence set; as `start` otherwise."""
        settings = settings or WorldSettings()
        ac = Aircraft()
        start_on_runway(ac, lat_rad=math.radians(lat_deg), lon_rad=math.radians(lon_deg),
                        elevation_m=elevation_m, heading_rad=heading_rad, fuel_kg=fuel_kg,
                        payload_kg=payload_kg)
        return cls._in_air(ac, frame, zones, wind_en_mps, turbulence, seed, settings, table)

    @classmethod
    def _in_air(cls, ac: Aircraft, frame: LocalFrame, zones: tuple[DangerZone, ...],
                wind_en_mps: tuple[float, float], turbulence: int, seed: int,
                settings: WorldSettings, table: PerformanceTable | None) -> World:
        """The world around a started aircraft: the steady wind and the seeded turbulence."""
        ac.set_wind_ned(wind_en_mps[1], wind_en_mps[0])
        if turbulence:
            ac.set_turbulence(severity=turbulence,
                              wind_20ft_mps=settings.turbulence_wind_20ft_mps, seed=seed)
        return cls(ac=ac, frame=frame, zones=list(zones), settings=settings,
                   table=table if turbulence else None)

    def state(self) -> AircraftState:
        """What JSBSim says now (SI): the sensors' input."""
        return self.ac.state()

    def advance(self, t_s: float, dt_s: float, e_m: float, n_m: float, alt_m: float) -> bool:
        """Account for `dt_s` flown to (e, n, alt) at mission time `t_s`; False when the flight
        cannot go on (below the floor)."""
        if alt_m < self.settings.floor_m:
            self.ended = f"below {self.settings.floor_m:.0f} m MSL at {t_s:.0f} s"
            return False
        self.exposure += exposure_rate_per_s(self.zones, (e_m, n_m, alt_m)) * dt_s
        if self.table is not None:
            self._gust_m += self.ac.get("atmosphere/turb-down-fps") * M_PER_FT * dt_s
        return True

    def sample_exposure(self, t_s: float) -> None:
        """Keep the exposure flown by mission time `t_s` (the trace `exposure_at` reads), and
        price the gusts' work since the last sample at the present condition."""
        self.exposure_trace.append((t_s, self.exposure))
        if self.table is not None and self._gust_m:
            st = self.ac.state()
            self.gust_fuel_kg += self.table.climb_fuel_slope(st.tas_mps, st.alt_m,
                                                             st.mass_kg) * self._gust_m
            self._gust_m = 0.0

    def inject_failure(self, t_s: float, event: Event) -> None:
        """A fuel leak, a partial power loss or an engine stop, from mission time `t_s`."""
        self.failures.append(FailureOnset(event, t_s))
        if isinstance(event, FuelLeakEvent):
            self.ac.set_fuel_leak(tank=event.tank, rate_kg_s=event.rate_kg_s)
        elif isinstance(event, PowerLossEvent):
            self.ac.set_power_fraction(event.power_fraction)
        else:
            self.ac.stop_engine()

    def set_wind(self, wind_from_deg: float, wind_mps: float) -> None:
        """A new steady wind (from `wind_from_deg` true, m/s)."""
        we, wn = wind_from_to_en_mps(wind_from_deg, wind_mps)
        self.ac.set_wind_ned(wn, we)

    def add_zone(self, zone: DangerZone) -> None:
        """A threat that now exists (mission ENU)."""
        self.zones.append(zone)
