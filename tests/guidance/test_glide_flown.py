"""Engine-out glide guidance: its laws on a stub state, then real JSBSim glides after an engine
stop at 3,000 m, feathered, in a 15 kt wind: to a field the planner says is within reach (it
arrives over it with the height the planner predicted, then orbits down to the approach
height) and to one it says is out of reach (the glide ends short of it, where predicted)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from guidance.frames import LocalFrame
from guidance.glide import GlideController, GlideLawSettings, GlidePhase, GlideRoute
from guidance.guide import GuidanceInput
from planner.glide import GlidePlan, GlideStart, GlideStatus, LandingField, glide_reach

KT = 0.514444
LAT0, LON0 = 0.3, 0.4  # the plan's ENU frame origin (deg)


@dataclass(frozen=True)
class _Route:
    """A hand-made route for the stub checks (GlideRoute's fields)."""

    turn_direction: int = 1
    turn_bank_rad: float = math.radians(20.0)
    turn_tas_mps: float = 38.0
    turn_sink_mps: float = 2.6
    field_en: tuple[float, float] = (0.0, 20000.0)
    approach_alt_m: float = 500.0
    schedule_alt_m: tuple[float, ...] = (0.0, 4000.0)
    track_tas_mps: tuple[float, ...] = (32.0, 40.0)
    track_sink_mps: tuple[float, ...] = (2.0, 2.6)
    orbit_alt_m: tuple[float, ...] = (0.0, 4000.0)
    orbit_tas_mps: tuple[float, ...] = (33.0, 41.0)
    orbit_sink_mps: tuple[float, ...] = (2.2, 2.8)
    orbit_centre_en: tuple[float, float] = (-500.0, 20000.0)
    orbit_radius_m: float = 500.0
    orbit_direction: int = -1


def _at(frame: LocalFrame, t: float, east: float, north: float, alt: float, ve: float, vn: float,
        tas: float) -> GuidanceInput:
    lat, lon, _ = frame.to_geodetic(east, north, 0.0)
    return GuidanceInput(t, lat, lon, alt, vn, ve, tas, 850.0)


def test_law_phases_and_speed_by_pitch_on_a_stub():
    frame = LocalFrame(LAT0, LON0)
    route = _Route()
    assert isinstance(route, GlideRoute)
    ctl = GlideController(route, frame)
    # heading west, the field north: a right turn at the planned bank
    c = ctl.update(_at(frame, 0.0, 0.0, 0.0, 3000.0, -38.0, 0.0, 38.0))
    assert c.phase is GlidePhase.TURN and c.bank_rad == pytest.approx(math.radians(20.0))
    # on the turn's speed: the planned sink is the vertical-speed set-point
    assert c.vs_mps == pytest.approx(-2.6) and c.tas_mps == 38.0
    # 4 m/s too fast: 1 m/s less descent (kp = 0.25), and the integral grows
    c1 = ctl.update(_at(frame, 0.25, 0.0, 0.0, 3000.0, -38.0, 5.0, 42.0))
    c2 = ctl.update(_at(frame, 0.5, 0.0, 0.0, 3000.0, -38.0, 5.0, 42.0))
    assert c1.vs_mps == pytest.approx(-1.6, abs=0.02) and c2.vs_mps > c1.vs_mps
    # the ground track points at the field: the turn ends, the track begins (wings level-ish)
    c = ctl.update(_at(frame, 10.0, 0.0, 0.0, 3000.0, 0.0, 38.0, 38.0))
    assert c.phase is GlidePhase.TRACK and abs(c.bank_rad) < 0.01
    assert ctl.turn_end is not None
    # the track's speed comes from the schedule at this altitude
    c = ctl.update(_at(frame, 10.25, 0.0, 10.0, 2000.0, 0.0, 38.0, 36.0))
    assert c.tas_mps == pytest.approx(36.0) and c.phase is GlidePhase.TRACK
    # too slow by 20 m/s: the command saturates at the descent limit, no wind-up
    for k in range(40):
        c = ctl.update(_at(frame, 11.0 + 0.25 * k, 0.0, 20.0, 2000.0, 0.0, 38.0, 16.0))
    assert c.vs_mps == -GlideLawSettings().descent_rate_max_mps
    # abeam the field above the approach height: orbit, left-hand (negative bank feed-forward)
    c = ctl.update(_at(frame, 600.0, 0.0, 20001.0, 900.0, 0.0, 35.0, 35.0))
    assert c.phase is GlidePhase.ORBIT and ctl.arrival == (600.0, 900.0)
    c = ctl.update(_at(frame, 620.0, -500.0, 20500.0, 800.0, -35.0, 0.0, 35.0))
    assert c.bank_rad < -math.radians(10.0) and abs(c.xtrack_m) < 1.0
    c = ctl.update(_at(frame, 700.0, -1000.0, 20000.0, 499.0, 0.0, -35.0, 35.0))
    assert c.phase is GlidePhase.DONE and c.finished
    with pytest.raises(TypeError, match="GlideRoute"):
        GlideController(object(), frame)


def test_a_field_already_below_goes_straight_to_the_orbit_and_a_full_circle_ends_the_turn():
    frame = LocalFrame(LAT0, LON0)
    near = GlideController(_Route(field_en=(300.0, 0.0), orbit_centre_en=(300.0, 500.0)), frame)
    c = near.update(_at(frame, 0.0, 0.0, 0.0, 3000.0, 0.0, 38.0, 38.0))
    assert c.phase is GlidePhase.ORBIT and near.arrival == (0.0, 3000.0)
    # circling the field clockwise 2 km out (a right turn keeps it 90 deg to the right): the
    # track never points at it, and the turn gives up after a full circle of course change
    ctl = GlideController(_Route(field_en=(0.0, 0.0)), frame)
    phases = []
    for k in range(80):
        b = math.radians(10.0 * k)  # bearing of the aircraft from the field
        c = ctl.update(_at(frame, 0.25 * k, 2000.0 * math.sin(b), 2000.0 * math.cos(b), 3000.0,
                           38.0 * math.cos(b), -38.0 * math.sin(b), 38.0))
        phases.append(c.phase)
        if c.phase is not GlidePhase.TURN:
            break
    assert phases[-1] is GlidePhase.TRACK and 36 <= len(phases) <= 40


# ----- JSBSim glides -------------------------------------------------------------------------

MASS_KG = 850.0
STOP_ALT_M = 3000.0
CRUISE_TAS_MPS = 40.0
WIND_KT = 15.0
WIND_FROM_DEG = 20.0  # blowing from NNE: a head/crosswind on a northbound track


def _wind_en(wind_from_deg: float) -> tuple[float, float]:
    """(east, north) velocity of a 15 kt wind blowing from `wind_from_deg`."""
    to = math.radians(wind_from_deg + 180.0)
    return (WIND_KT * KT * math.sin(to), WIND_KT * KT * math.cos(to))


@dataclass(frozen=True)
class Glide:
    """What one JSBSim glide measured (SI), next to its plan."""

    plan: GlidePlan
    arrival_alt_m: float | None  # flown, abeam the field on the track
    end_alt_m: float
    end_distance_m: float  # from the field when the glide ended
    end_phase: GlidePhase
    turn_end_en: tuple[float, float] | None
    max_tas_error_mps: float  # on the track, after the first 60 s
    mean_tas_track_mps: float
    orbit_radius_error_m: float  # mean |distance to the centre - R| in the orbit
    time_s: float


def fly_glide(field: LandingField, heading_deg: float, *, wind_from_deg: float = WIND_FROM_DEG,
              stop_at_m: float | None = None) -> tuple[Glide, object]:
    """Cruise at 3,000 m, stop the engine, feather, plan with the feathered polar, fly the plan
    until DONE (or down to `stop_at_m`)."""
    from aircraft.flight import start_trimmed
    from aircraft.glide import GlidePolar
    from aircraft.loading import loading_for_mass
    from aircraft.sim import Aircraft
    from aircraft.units import KG_PER_LB, M_PER_FT

    ac = Aircraft("male")
    fuel, payload = loading_for_mass(MASS_KG)
    start_trimmed(ac, lat_rad=math.radians(LAT0), lon_rad=math.radians(LON0), alt_m=STOP_ALT_M,
                  tas_mps=CRUISE_TAS_MPS, heading_rad=math.radians(heading_deg), fuel_kg=fuel,
                  payload_kg=payload)
    we, wn = _wind_en(wind_from_deg)
    ac.set_wind_ned(wn, we)
    ac.step(120 * 5)
    ac.stop_engine()
    ac.set("fcs/feather-cmd-norm", 1.0)
    ac.set("ap/airspeed-hold", 0)
    ac.set("fcs/throttle-cmd-norm[0]", 0.0)
    ac.set("ap/heading-hold", 0)
    ac.set("ap/altitude-hold", 0)
    frame = LocalFrame(LAT0, LON0)
    s = ac.state()
    e, n, _ = frame.to_enu(math.degrees(s.lat_rad), math.degrees(s.lon_rad), 0.0)
    start = GlideStart(float(e), float(n), s.alt_m, ac.mass_kg, s.heading_rad, s.tas_mps)
    reach = glide_reach(start, (we, wn), [field], GlidePolar(propeller="feathered"))
    plan = reach.best.plan
    ctl = GlideController(plan, frame)
    nodes = {k: ac.node(p) for k, p in (
        ("t", "simulation/sim-time-sec"), ("lat", "position/lat-geod-deg"),
        ("lon", "position/long-gc-deg"), ("alt", "position/h-sl-ft"),
        ("vn", "velocities/v-north-fps"), ("ve", "velocities/v-east-fps"),
        ("vt", "velocities/vtrue-fps"), ("w", "inertia/weight-lbs"))}
    writes = {k: ac.node(p) for k, p in (
        ("bank", "ap/roll-setpoint-rad"), ("vs", "ap/vs-setpoint-mps"),
        ("tas", "ap/tas-setpoint-mps"), ("climb", "ap/climb-rate-max-mps"),
        ("descent", "ap/descent-rate-max-mps"))}
    t0 = nodes["t"].get_double_value()
    track_err: list[float] = []
    track_tas: list[float] = []
    orbit_err: list[float] = []
    steps = round(0.25 / ac.dt_s)  # guidance at 4 Hz, as the bench's loop
    while True:
        g = {k: v.get_double_value() for k, v in nodes.items()}
        x = GuidanceInput(g["t"], g["lat"], g["lon"], g["alt"] * M_PER_FT, g["vn"] * M_PER_FT,
                          g["ve"] * M_PER_FT, g["vt"] * M_PER_FT, g["w"] * KG_PER_LB)
        c = ctl.update(x)
        writes["bank"].set_double_value(c.bank_rad)
        writes["vs"].set_double_value(c.vs_mps)
        writes["tas"].set_double_value(c.tas_mps)
        writes["climb"].set_double_value(c.climb_rate_max_mps)
        writes["descent"].set_double_value(c.descent_rate_max_mps)
        if c.phase is GlidePhase.TRACK and x.time_s - t0 > 60.0:
            track_err.append(x.tas_mps - c.tas_mps)
            track_tas.append(x.tas_mps)
        if c.phase is GlidePhase.ORBIT:
            pe, pn = frame.horizontal_state(x.lat_deg, x.lon_deg, 0.0, 0.0)[:2]
            orbit_err.append(abs(math.hypot(pe - plan.orbit_centre_en[0],
                                            pn - plan.orbit_centre_en[1]) - plan.orbit_radius_m))
        if c.finished or (stop_at_m is not None and x.alt_m <= stop_at_m) or \
                x.time_s - t0 > 3000.0:
            break
        ac.step(steps)
    glide = Glide(plan=plan, arrival_alt_m=None if ctl.arrival is None else ctl.arrival[1],
                  end_alt_m=x.alt_m, end_distance_m=c.distance_to_field_m, end_phase=c.phase,
                  turn_end_en=None if ctl.turn_end is None else ctl.turn_end[1:],
                  max_tas_error_mps=max(map(abs, track_err)) if track_err else math.nan,
                  mean_tas_track_mps=float(np.mean(track_tas)) if track_tas else math.nan,
                  orbit_radius_error_m=float(np.mean(orbit_err)) if orbit_err else math.nan,
                  time_s=x.time_s - t0)
    return glide, reach


REACHABLE = LandingField("LW1", 3000.0, 24000.0, 200.0, 300.0)  # ~24 km NNE, 200 m
OUT_OF_REACH = LandingField("LW2", 4000.0, 38000.0, 200.0, 300.0)  # ~38 km, into the wind


@pytest.fixture(scope="module")
def reachable_glide() -> tuple[Glide, object]:
    return fly_glide(REACHABLE, heading_deg=250.0)


@pytest.fixture(scope="module")
def short_glide() -> tuple[Glide, object]:
    return fly_glide(OUT_OF_REACH, heading_deg=20.0, stop_at_m=OUT_OF_REACH.elevation_m)


@pytest.mark.slow
def test_a_field_within_reach_is_reached_with_the_predicted_height(reachable_glide):
    """Heading 250 deg, the field 24 km NNE into a 15 kt wind from 020: a 114 deg turn (56 m)
    and 24.0 km at 37 m/s TAS, 29 m/s over the ground. Measured 2026-12-21: planned arrival
    974 m, flown 981 m (+7 m); over seven headings, winds and fields (`_sweep`) -2..+13 m."""
    glide, reach = reachable_glide
    option = reach.best
    assert option.status is GlideStatus.REACHABLE and option.turn.direction != 0
    assert glide.arrival_alt_m is not None
    height_used = STOP_ALT_M - glide.plan.arrival_alt_m
    assert glide.arrival_alt_m == pytest.approx(glide.plan.arrival_alt_m,
                                                abs=max(100.0, 0.1 * height_used))
    assert glide.end_phase is GlidePhase.DONE
    assert glide.end_alt_m == pytest.approx(glide.plan.approach_alt_m, abs=15.0)
    assert glide.end_distance_m < 2.0 * glide.plan.orbit_radius_m + 200.0
    assert glide.max_tas_error_mps < 2.0
    assert glide.orbit_radius_error_m < 30.0


@pytest.mark.slow
def test_a_field_out_of_reach_is_not_reached(short_glide):
    """38 km into the wind: predicted 621 m short of the approach height, the glide reaching
    the field's elevation 3.81 km before it. Measured 2026-12-21: 3.60 km short (0.6 % of the
    34 km glided)."""
    glide, reach = short_glide
    option = reach.best
    assert option.status is GlideStatus.OUT_OF_REACH and not reach.any_reachable
    assert glide.arrival_alt_m is None  # never abeam the field
    # it ends on the ground (the field's elevation) short of the field, where predicted
    short_predicted = option.distance_m - option.ground_reach_m
    assert glide.end_distance_m > 0.5 * short_predicted
    assert glide.end_distance_m == pytest.approx(short_predicted, abs=0.03 * option.distance_m)


def _sweep() -> None:
    """Predicted against flown arrival over a spread of headings, winds (15 kt) and fields:
    `python tests/guidance/test_glide_flown.py` (~20 s)."""
    cases = ((250.0, 20.0, 3000.0, 24000.0), (90.0, 200.0, -5000.0, 20000.0),
             (0.0, 110.0, 10000.0, 15000.0), (180.0, 290.0, 8000.0, 27000.0),
             (45.0, 20.0, 2000.0, 30000.0), (300.0, 200.0, -12000.0, 28000.0),
             (135.0, 110.0, -8000.0, 18000.0))
    print("heading wind-from distance turn(deg) turn-loss tas gs planned flown error margin")
    for heading, wind_from, east, north in cases:
        glide, reach = fly_glide(LandingField("X", east, north, 200.0, 300.0), heading,
                                 wind_from_deg=wind_from)
        o = reach.best
        print(f"{heading:5.0f} {wind_from:5.0f} {o.distance_m:8.0f} "
              f"{math.degrees(o.turn.change_rad):5.0f} {o.turn.height_loss_m:5.0f} "
              f"{o.tas_mps:6.2f} {o.ground_speed_mps:6.2f} {o.arrival_alt_m:7.0f} "
              f"{glide.arrival_alt_m:7.0f} {glide.arrival_alt_m - o.arrival_alt_m:+5.0f} "
              f"{o.margin_m:6.0f}", flush=True)


if __name__ == "__main__":
    _sweep()
