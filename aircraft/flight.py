"""Start a flight in trimmed, autopilot-held cruise: the usual first step of every run."""

from __future__ import annotations

from aircraft.errors import TrimFailure
from aircraft.sim import Aircraft
from aircraft.trim import TrimPoint, hold_state, trim


def start_trimmed(
    ac: Aircraft,
    *,
    lat_rad: float,
    lon_rad: float,
    alt_m: float,
    tas_mps: float,
    heading_rad: float,
    fuel_kg: float,
    payload_kg: float,
) -> TrimPoint:
    """Trim level flight at the given point, set it as the initial state, and engage the
    autopilot holding that altitude, airspeed and heading. Returns the trim point."""
    point = trim(ac, tas_mps=tas_mps, alt_m=alt_m, fuel_kg=fuel_kg, payload_kg=payload_kg)
    ac.set_loading(fuel_kg=fuel_kg, payload_kg=payload_kg)
    # Same sequence as every trim evaluation, at the solution and the real position; the
    # governor is off while JSBSim's steady-state march (0.5 s steps) settles the propeller,
    # then takes the blade over from the trimmed angle.
    ac.set("propulsion/engine[0]/constant-speed-mode", 0)
    ac.set_trim_mode(True)
    hold_state(ac, lat_rad=lat_rad, lon_rad=lon_rad, heading_rad=heading_rad, alt_m=alt_m,
               tas_mps=tas_mps, alpha_rad=point.alpha_rad, gamma_rad=0.0,
               elevator_norm=point.elevator_norm, throttle=point.throttle,
               blade_deg=point.blade_deg)
    ac.set_trim_mode(False)
    ac.set("propulsion/engine[0]/constant-speed-mode", 1)
    if ac.get("propulsion/engine[0]/set-running") < 0.5:
        raise TrimFailure(f"engine did not keep running at the trimmed point ({point})")
    ac.set_autopilot(altitude_m=alt_m, tas_mps=tas_mps, heading_rad=heading_rad)
    ac.engage_autopilot(alpha_rad=point.alpha_rad, elevator_norm=point.elevator_norm,
                        throttle=point.throttle)
    return point
