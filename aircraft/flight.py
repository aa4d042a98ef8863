"""Start a flight in trimmed, autopilot-held cruise: the usual first step of every run."""

from __future__ import annotations

import math

from aircraft.sim import Aircraft
from aircraft.trim import TrimPoint, trim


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
    ac.set_initial_conditions(lat_rad=lat_rad, lon_rad=lon_rad, alt_m=alt_m, tas_mps=tas_mps,
                              heading_rad=heading_rad, alpha_rad=point.alpha_rad)
    ac.set("fcs/elevator-cmd-norm", point.elevator_norm)
    ac.set("fcs/throttle-cmd-norm[0]", point.throttle)
    ac.set("propulsion/engine[0]/blade-angle", point.blade_deg)
    ac.start_engine()
    # Settle engine and propeller at the trimmed blade angle (governor off: JSBSim's steady-state
    # march uses 0.5 s steps, too coarse for the governor), then hand the blade to the governor.
    ac.set("propulsion/engine[0]/constant-speed-mode", 0)
    ac.set_trim_mode(True)
    ac.run_ic()
    ac.settle_propulsion()
    ac.run_ic()
    ac.set_trim_mode(False)
    ac.set("propulsion/engine[0]/constant-speed-mode", 1)
    ac.set_autopilot(altitude_m=alt_m, tas_mps=tas_mps, heading_rad=heading_rad)
    ac.engage_autopilot(alpha_rad=point.alpha_rad, elevator_norm=point.elevator_norm,
                        throttle=point.throttle)
    if not math.isfinite(ac.get("propulsion/engine[0]/engine-rpm")):
        raise RuntimeError("engine state not finite after start")
    return point
