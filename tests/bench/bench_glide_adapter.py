"""Measurement, not a test: the glide of `bench.sim.flight.GlideGuidance` (the glide law's
vertical speed expressed through the autopilot's altitude hold, flown by the bench's
`FlightLoop` at 5 Hz) against the glide helper's own flight (vertical speed written directly,
4 Hz, `tests/guidance/test_glide_flown.py`), on the helper's cases: the arrival height over the
field against planner.glide's prediction.

    python tests/bench/bench_glide_adapter.py      (~1 min)

Measured 2026-12-21 (~15 s): heading 250, field 24 km NNE, wind 15 kt from 020: +6.9 m direct,
+6.9 m through the hold; heading 090, field 20.6 km NNW, wind from 200: +4.4 m and +4.6 m.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "guidance"))

import test_glide_flown as helper

from bench.sim.flight import GlideGuidance
from bench.sim.loop import FlightLoop
from guidance.frames import LocalFrame
from guidance.glide import GlideController
from planner.glide import GlideStart, LandingField, glide_reach


def fly_through_the_hold(field: LandingField, heading_deg: float, wind_from_deg: float
                         ) -> tuple[float, float]:
    """(planned, flown) arrival altitude (m MSL) of the glide flown by the bench's loop."""
    from aircraft.flight import start_trimmed
    from aircraft.glide import GlidePolar
    from aircraft.loading import loading_for_mass
    from aircraft.sim import Aircraft

    ac = Aircraft("male")
    fuel, payload = loading_for_mass(helper.MASS_KG)
    start_trimmed(ac, lat_rad=math.radians(helper.LAT0), lon_rad=math.radians(helper.LON0),
                  alt_m=helper.STOP_ALT_M, tas_mps=helper.CRUISE_TAS_MPS,
                  heading_rad=math.radians(heading_deg), fuel_kg=fuel, payload_kg=payload)
    we, wn = helper._wind_en(wind_from_deg)
    ac.set_wind_ned(wn, we)
    ac.step(120 * 5)
    ac.stop_engine()
    # as bench.sim.flight.Flight._glide
    ac.set("fcs/feather-cmd-norm", 1.0)
    ac.set("fcs/throttle-cmd-norm[0]", 0.0)
    ac.set("ap/airspeed-hold", 0)
    ac.set("ap/altitude-hold", 1)
    frame = LocalFrame(helper.LAT0, helper.LON0)
    s = ac.state()
    e, n, _ = frame.to_enu(math.degrees(s.lat_rad), math.degrees(s.lon_rad), 0.0)
    start = GlideStart(float(e), float(n), s.alt_m, ac.mass_kg, s.heading_rad, s.tas_mps)
    plan = glide_reach(start, (we, wn), [field], GlidePolar(propeller="feathered")).best.plan
    loop = FlightLoop(ac, guidance_hz=5.0)
    ctl = GlideController(plan, frame)
    loop.fly(GlideGuidance(ctl, leg=0, tick_s=loop.steps_per_tick * ac.dt_s),
             until_time_s=loop.time_s + 3000.0)
    return plan.arrival_alt_m, ctl.arrival[1]


def main() -> None:
    cases = ((helper.REACHABLE, 250.0, helper.WIND_FROM_DEG),
             (LandingField("X", -5000.0, 20000.0, 200.0, 300.0), 90.0, 200.0))
    for field, heading, wind_from in cases:
        glide, _ = helper.fly_glide(field, heading, wind_from_deg=wind_from)
        planned, flown = fly_through_the_hold(field, heading, wind_from)
        print(f"heading {heading:3.0f}, wind from {wind_from:3.0f}: planned {planned:.1f} m, "
              f"direct vs {glide.arrival_alt_m - glide.plan.arrival_alt_m:+.1f} m, "
              f"through the hold {flown - planned:+.1f} m", flush=True)


if __name__ == "__main__":
    main()
