"""Start a flight: in trimmed, autopilot-held cruise (the usual first step of a run), or at rest
on a runway before the take-off."""

from __future__ import annotations

from aircraft.errors import TrimFailure
from aircraft.sim import Aircraft
from aircraft.trim import TrimPoint, hold_state, trim
from aircraft.units import M_PER_FT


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


#: wheels this far above the runway at the initial condition (m): they settle on it in the
#: run-up (JSBSim's gear compresses under the weight within a second)
WHEELS_ABOVE_RUNWAY_M = 0.85


def start_on_runway(
    ac: Aircraft,
    *,
    lat_rad: float,
    lon_rad: float,
    elevation_m: float,
    heading_rad: float,
    fuel_kg: float,
    payload_kg: float,
) -> None:
    """The aircraft at rest on a runway at `elevation_m` (m MSL), on the brakes' point, facing
    `heading_rad`, engine running, autopilot off: the state before brake release. The
    terrain (JSBSim's flat ground) is at the runway's elevation."""
    ac.set_loading(fuel_kg=fuel_kg, payload_kg=payload_kg)
    ac.set_initial_conditions(lat_rad=lat_rad, lon_rad=lon_rad, alt_m=elevation_m + 10.0,
                              tas_mps=0.0, heading_rad=heading_rad,
                              terrain_elevation_m=elevation_m)
    ac.set("ic/h-agl-ft", WHEELS_ABOVE_RUNWAY_M / M_PER_FT)
    ac.run_ic()
    ac.start_engine()


def engage_autopilot_from_manual(ac: Aircraft) -> None:
    """Hand the controls from direct commands (the take-off) to the autopilot without a jump:
    the trim biases are set so that every loop's output equals the present command (pitch at
    the present attitude and climb rate, elevator and throttle where they are), altitude hold
    engaged with its set-point asking the present climb rate, the present airspeed held, wings
    level, and the integrators start at 0. Guidance then moves the set-points."""
    vs = -ac.get("velocities/v-down-fps") * M_PER_FT
    tas = ac.get("velocities/vtrue-fps") * M_PER_FT
    theta = ac.get("attitude/theta-rad")
    elevator = ac.get("fcs/elevator-cmd-norm")
    throttle = min(ac.get("fcs/throttle-cmd-norm[0]"), ac.get("ap/throttle-max"))
    # the loops' laws (Systems/autopilot.xml) at zero error, solved for their trim bias
    pitch_trim = theta - vs / max(tas, 15.0)
    elevator_trim = elevator - 0.8 * ac.get("velocities/q-aero-rad_sec")
    throttle_trim = throttle - 0.04 * vs
    for cmd in ("fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm", "fcs/steer-cmd-norm",
                "fcs/left-brake-cmd-norm", "fcs/right-brake-cmd-norm"):
        ac.set(cmd, 0.0)
    # altitude hold, its set-point where the hold's law (0.1 /s) asks the present climb rate
    ac.set_autopilot(altitude_m=ac.get("position/h-sl-ft") * M_PER_FT + vs / 0.1, tas_mps=tas,
                     roll_rad=0.0)
    ac.engage_autopilot(alpha_rad=pitch_trim, elevator_norm=elevator_trim,
                        throttle=throttle_trim)
