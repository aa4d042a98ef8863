"""Data of situation awareness: what JSBSim says (`Truth`), what the monitor believes
(`Estimate`) and what it raises (`Alarm`). SI units throughout."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from aircraft.sim import AircraftState

class AlarmKind(StrEnum):
    """What an alarm says has failed."""

    FUEL_LEAK = "fuel_leak"
    POWER_LOSS = "power_loss"
    ENGINE_STOP = "engine_stop"


ALARM_KINDS = tuple(k.value for k in AlarmKind)


@dataclass(frozen=True)
class Truth:
    """What JSBSim says, SI; `fuel_flow_kg_s` is the engine's burn (what a flowmeter sees,
    a leak not included), `vs_mps` positive up, `throttle` 0..1; `tank_fuel_kg` the contents
    of each tank (empty: one gauge reads the total, as before per-tank probes); `air_vs_mps`
    the climb rate through the air mass, TAS x sin(air-path angle) (None: taken as `vs_mps`,
    i.e. no vertical wind), what a vertical gust makes differ from `vs_mps`."""

    time_s: float
    fuel_kg: float
    fuel_flow_kg_s: float
    tas_mps: float
    gs_mps: float
    vs_mps: float
    alt_m: float
    mass_kg: float
    throttle: float
    rpm: float
    tank_fuel_kg: tuple[float, ...] = ()
    air_vs_mps: float | None = None

    @classmethod
    def from_state(cls, st: AircraftState) -> Truth:
        """The fields of an `aircraft.sim.AircraftState` that sensors measure."""
        return cls(time_s=st.time_s, fuel_kg=st.fuel_kg, fuel_flow_kg_s=st.fuel_flow_kg_s,
                   tas_mps=st.tas_mps, gs_mps=st.ground_speed_mps, vs_mps=st.vs_mps,
                   alt_m=st.alt_m, mass_kg=st.mass_kg, throttle=st.throttle,
                   rpm=st.engine_rpm, tank_fuel_kg=tuple(st.tank_fuel_kg),
                   air_vs_mps=st.tas_mps * air_path_sin(st))


def air_path_sin(st: AircraftState) -> float:
    """Sine of the air-path angle from attitude and the air angles (the flight-mechanics
    identity sin g = cos a cos b sin t - (sin f sin b + cos f sin a cos b) cos t, with t, f
    pitch and roll, a, b angle of attack and sideslip)."""
    ca, sa = math.cos(st.alpha_rad), math.sin(st.alpha_rad)
    cb, sb = math.cos(st.beta_rad), math.sin(st.beta_rad)
    ct, stt = math.cos(st.pitch_rad), math.sin(st.pitch_rad)
    cf, sf = math.cos(st.roll_rad), math.sin(st.roll_rad)
    return ca * cb * stt - (sf * sb + cf * sa * cb) * ct


@dataclass(frozen=True)
class Estimate:
    """What the planner is given: fuel and leak with their sigmas (kg, kg/s), the thrust
    deficit (fraction of what a healthy engine gives at the same throttle), the estimated
    maximum level TAS (m/s) and its ratio to the healthy one, the ratio of the engine's fuel
    flow to the healthy table's at the same condition (a leak is not in it: it is
    `leak_est_kg_s`), the latched alarms, and the leak's bound: the fuel on board at which
    the leaking tank runs dry."""

    time_s: float
    fuel_est_kg: float
    fuel_std_kg: float
    leak_est_kg_s: float
    leak_std_kg_s: float
    thrust_deficit_frac: float
    max_tas_est_mps: float
    max_tas_factor: float
    fuel_flow_factor: float
    alarms: tuple[str, ...]
    #: fuel on board (kg, this estimate's scale) at which the leaking tank is predicted empty
    #: and the leak stops, and its sigma; 0: no bound known (the leak flows until landing)
    leak_stop_fuel_kg: float = 0.0
    leak_stop_std_kg: float = 0.0
    leak_tank: int = -1  # the tank located as leaking, -1 while none is
    engine_flow_kg_s: float = 0.0  # the flowmeter smoothed (`TankSettings.flow_tau_s`)

    def as_log(self) -> dict:
        """Message for topic /awareness (schema bench.Awareness)."""
        return {"time_s": max(0.0, float(self.time_s)), "fuel_est_kg": float(self.fuel_est_kg),
                "fuel_std_kg": float(self.fuel_std_kg),
                "leak_est_kg_s": float(self.leak_est_kg_s),
                "leak_std_kg_s": float(self.leak_std_kg_s),
                "thrust_deficit_frac": float(self.thrust_deficit_frac),
                "max_tas_est_mps": max(0.0, float(self.max_tas_est_mps)),
                "alarms": list(self.alarms)}


@dataclass(frozen=True)
class Alarm:
    """An alarm raised once (latched): kind in `ALARM_KINDS`, sim time of the Truth that
    raised it, one line with the estimate and its sigma."""

    kind: AlarmKind
    time_s: float
    message: str
    estimate: Estimate
