"""Landing controller: its phases and signs on a stub state, then real landings in JSBSim from
the FAF to a stop (calm, crosswind, engine out) and a whole approach from 800 m above the field,
measured against the runway's touchdown zone, a gear's limit sink rate, the closed-form braking
distance and the glide path's trigonometry."""

from __future__ import annotations

import math
from dataclasses import dataclass

import pytest

from guidance.landing import (
    LandingController,
    LandingInput,
    LandingSettings,
    crosswind_mps,
    headwind_mps,
)
from guidance.runway import Runway

G = 9.80665
LANDING_MASS_KG = 850.0  # MTOW 1,016 kg less ~165 kg of fuel burned
NORTH = Runway(0.0, 0.0, 100.0, 0.0, 1500.0)  # threshold at 0 N 0 E, 100 m, landing north


def _stub(t: float, *, north_m: float = 0.0, east_m: float = 0.0, height_m: float = 50.0,
          tas: float = 34.0, vs: float = -1.8, heading: float = 0.0, pitch: float = 0.03,
          mains: bool = False, nose: bool = False, gs: float | None = None,
          wind_en: tuple[float, float] = (0.0, 0.0)) -> LandingInput:
    """A state at (east, north) metres of NORTH's threshold, the main wheels `height_m` above
    the runway (pymap3d's ENU, independent of guidance.frames)."""
    import pymap3d

    lat, lon, _ = pymap3d.enu2geodetic(east_m, north_m, 0.0, 0.0, 0.0, 100.0)
    st = LandingSettings(vref_mps=34.0)
    alt = (100.0 + height_m + st.gear_below_cg_m * math.cos(pitch)
           + st.gear_aft_of_cg_m * math.sin(pitch))
    speed = tas if gs is None else gs
    return LandingInput(t, float(lat), float(lon), alt, tas, speed * math.cos(heading),
                        speed * math.sin(heading), vs, heading, pitch, 0.0, 0.0, 0.0, 0.0, 0.0,
                        mains, nose, wind_en[1], wind_en[0])


def test_wind_components_of_a_runway():
    east = Runway(0.0, 0.0, 0.0, math.pi / 2, 1000.0)  # landing east
    # a wind blowing north (from the south): across an eastbound runway, to its left
    assert crosswind_mps(east, 5.0, 0.0) == pytest.approx(-5.0)
    assert headwind_mps(east, 5.0, 0.0) == pytest.approx(0.0, abs=1e-12)
    assert headwind_mps(east, 0.0, -7.0) == pytest.approx(7.0)  # blowing west: a headwind
    assert crosswind_mps(NORTH, 0.0, 3.0) == pytest.approx(3.0)  # blowing east: to the right


def test_glide_path_and_wheel_height_are_the_trigonometry():
    st = LandingSettings(vref_mps=34.0, glide_path_rad=math.radians(4.0), aim_point_m=250.0)
    ctl = LandingController(NORTH, st, 0.01)
    assert ctl.path_height_m(-1000.0) == pytest.approx(1250.0 * math.tan(math.radians(4.0)))
    assert ctl.path_height_m(250.0) == 0.0 and ctl.path_height_m(600.0) == 0.0
    # CG 2 m above the runway, 5 deg nose up: mains 0.90 m below and 0.25 m aft of the CG
    pitch = math.radians(5.0)
    expected = 2.0 - (0.90 * math.cos(pitch) + 0.25 * math.sin(pitch))
    assert ctl.wheel_height_m(102.0, pitch) == pytest.approx(expected)


def test_phases_and_signs_on_a_stub():
    st = LandingSettings(vref_mps=34.0)
    ctl = LandingController(NORTH, st, dt_s=0.1, elevator_trim_norm=-0.2, throttle_trim=0.4)
    far = -3500.0  # the path 194 m high: above the 150 m gate, no stabilisation check yet
    on_path = ctl.path_height_m(far)
    c = ctl.update(_stub(0.0, north_m=far, height_m=on_path))
    assert c.phase == "final" and c.along_m == pytest.approx(far, abs=0.5)
    assert c.path_error_m == pytest.approx(0.0, abs=0.05)
    assert c.elevator_norm == pytest.approx(-0.2, abs=0.05)  # the hand-over's elevator, held
    # the same state 20 m high on a fresh controller: nose down (elevator towards positive)
    high = LandingController(NORTH, st, 0.1, elevator_trim_norm=-0.2, throttle_trim=0.4)
    low = LandingController(NORTH, st, 0.1, elevator_trim_norm=-0.2, throttle_trim=0.4)
    for k in range(10):
        ch = high.update(_stub(0.1 * k, north_m=far, height_m=on_path + 20.0))
        cl = low.update(_stub(0.1 * k, north_m=far, height_m=on_path - 20.0))
    assert ch.path_error_m == pytest.approx(20.0, abs=0.1)
    assert ch.elevator_norm > cl.elevator_norm
    # right of the centreline: bank left (aileron negative); slow: more throttle
    right = LandingController(NORTH, st, 0.1, throttle_trim=0.4)
    c = right.update(_stub(0.0, north_m=far, east_m=20.0, height_m=on_path, tas=31.0))
    assert c.xtrack_m == pytest.approx(20.0, abs=0.05) and c.aileron_norm < 0.0
    assert c.throttle > 0.4
    # below the flare height: flare; main wheels down: touchdown, power off
    c = ctl.update(_stub(1.0, north_m=150.0, height_m=3.0))
    assert c.phase == "flare"
    c = ctl.update(_stub(2.0, north_m=250.0, height_m=0.0, vs=-0.3, mains=True))
    assert c.phase == "touchdown" and c.throttle == 0.0 and c.brake_norm == 0.0
    assert ctl.touchdown_time_s == 2.0
    # nose wheel down: rollout, brakes ramped in; right of the centreline: steer left, rudder
    # the other sign (positive rudder yaws the nose left)
    c = ctl.update(_stub(3.0, north_m=300.0, east_m=2.0, height_m=0.0, vs=0.0, mains=True,
                         nose=True, tas=30.0))
    assert c.phase == "rollout" and c.brake_norm == 0.0
    c = ctl.update(_stub(3.5, north_m=310.0, east_m=2.0, height_m=0.0, vs=0.0, mains=True,
                         nose=True, tas=28.0))
    assert c.brake_norm == pytest.approx(0.5 * st.brake_norm)
    assert c.steer_norm < 0.0 < c.rudder_norm and c.elevator_norm == 0.0
    c = ctl.update(_stub(9.0, north_m=500.0, height_m=0.0, vs=0.0, mains=True, nose=True,
                         tas=0.3))
    assert c.phase == "stopped" and c.brake_norm == 1.0
    assert [p for _, p in ctl.phases] == ["final", "flare", "touchdown", "rollout", "stopped"]
    assert ctl.go_around_reason is None


def test_go_around_on_crosswind_and_when_not_stabilised():
    st = LandingSettings(vref_mps=34.0, crosswind_limit_mps=8.0)
    ctl = LandingController(NORTH, st, 0.1)
    c = ctl.update(_stub(0.0, north_m=-3000.0, height_m=ctl.path_height_m(-3000.0),
                         wind_en=(9.0, 0.0)))
    assert c.phase == "go_around" and c.throttle == 1.0
    assert ctl.go_around_reason.startswith("crosswind 9.0 m/s over the limit 8.0")
    # below the 150 m gate, 12 m/s over Vref for 3 s: not stabilised (a shorter excursion is
    # a gust)
    fast = LandingController(NORTH, st, 0.1)
    for k in range(31):
        north = -2000.0 + 4.6 * k
        c = fast.update(_stub(0.1 * k, north_m=north, height_m=fast.path_height_m(north),
                              tas=46.0))
        assert (c.phase == "go_around") == (k == 30), k
    assert "over Vref" in fast.go_around_reason
    # above the gate the same state is still being captured
    high = LandingController(NORTH, st, 0.1)
    c = high.update(_stub(0.0, north_m=-3500.0, height_m=high.path_height_m(-3500.0),
                          tas=46.0))
    assert c.phase == "final" and high.go_around_reason is None
    # engine out: no go-around is possible, the reason is still told; throttle stays 0
    dead = LandingController(NORTH, LandingSettings(vref_mps=34.0, engine_out=True,
                                                    unstable_for_s=0.0), 0.1)
    c = dead.update(_stub(0.0, north_m=-2000.0, height_m=dead.path_height_m(-2000.0),
                          tas=46.0))
    assert c.phase == "final" and c.throttle == 0.0 and "over Vref" in dead.go_around_reason


def test_flare_height_follows_the_sink_rate_and_a_long_float_goes_around():
    dead = LandingSettings(vref_mps=38.0, glide_path_rad=math.radians(7.0), engine_out=True)
    ctl = LandingController(NORTH, dead, 0.1)
    # 5.2 m/s of sink (7 deg at 42 m/s): the flare starts 3 s above the runway, at 15.6 m
    c = ctl.update(_stub(0.0, north_m=70.0, height_m=16.0, tas=42.0, vs=-5.2))
    assert c.phase == "final" and c.throttle == 0.0
    c = ctl.update(_stub(0.1, north_m=74.0, height_m=15.5, tas=42.0, vs=-5.2))
    assert c.phase == "flare"
    # powered, still in the air past the touchdown zone (the first third of 1,500 m): go
    # around
    ctl = LandingController(NORTH, LandingSettings(vref_mps=34.0), 0.1)
    assert ctl.update(_stub(0.0, north_m=150.0, height_m=3.0)).phase == "flare"
    c = ctl.update(_stub(8.0, north_m=510.0, height_m=1.0, tas=33.0, vs=-0.2))
    assert c.phase == "go_around" and ctl.go_around_reason.startswith("long landing")
    assert c.throttle == 1.0


# ----- JSBSim landings ----------------------------------------------------------------------

@dataclass(frozen=True)
class Landing:
    """What one JSBSim landing measured (SI); touchdown = first main-wheel contact."""

    phases: tuple[str, ...]
    go_around_reason: str | None
    touchdown_along_m: float
    touchdown_sink_mps: float
    touchdown_xtrack_m: float
    touchdown_tas_mps: float
    touchdown_pitch_rad: float
    touchdown_roll_rad: float
    touchdown_crab_rad: float  # heading less the runway's
    max_rollout_xtrack_m: float
    stop_along_m: float
    stop_xtrack_m: float
    structure_contact: bool  # tail or a wing tip touched
    max_pitch_on_ground_rad: float
    braking_speed_mps: float  # ground speed when the brakes reached their full setting
    braking_m: float  # from there to the stop
    cg_x_m: float  # structural frame, at the stop
    fuel_kg: float  # burned from the FAF to the stop
    time_s: float  # from the FAF to the stop
    faf_along_m: float  # where the landing controller took over
    faf_path_error_m: float  # height above the glide path there
    end_height_m: float  # of the main wheels when the flight ended (10 s into a go-around)
    final_tas_mean_mps: float  # on the glide path between 80 m and 30 m of height
    final_path_error_max_m: float  # worst |height above the glide path| below 150 m


def _runway() -> Runway:
    return Runway(0.5, 0.2, 0.0, math.radians(70.0), 1500.0)


def _vref_mps() -> float:
    """Vref = 1.3 x the 1-g stall at the landing mass, sea level (performance table)."""
    from aircraft.performance import PerformanceTable

    return 1.3 * PerformanceTable().stall_speed_mps(0.0, LANDING_MASS_KG)


def _wind_ned(runway: Runway, cross_mps: float) -> tuple[float, float]:
    """(north, east) air-mass velocity blowing `cross_mps` to the right of the runway."""
    s, c = runway.unit_en
    return -cross_mps * s, cross_mps * c


def _start_at_faf(runway: Runway, settings: LandingSettings, faf_height_m: float,
                  cross_mps: float):
    """The aircraft trimmed level at Vref over the FAF, crabbed for the wind, autopilot on."""
    from aircraft.flight import start_trimmed
    from aircraft.loading import loading_for_mass
    from aircraft.sim import Aircraft

    faf_along = settings.aim_point_m - faf_height_m / math.tan(settings.glide_path_rad)
    lat, lon, alt = runway.geodetic_of(faf_along, 0.0, faf_height_m + settings.gear_below_cg_m)
    ac = Aircraft("male")
    fuel, payload = loading_for_mass(LANDING_MASS_KG)
    crab = math.asin(-cross_mps / settings.vref_mps)
    start_trimmed(ac, lat_rad=math.radians(lat), lon_rad=math.radians(lon), alt_m=alt,
                  tas_mps=settings.vref_mps, heading_rad=runway.heading_rad + crab,
                  fuel_kg=fuel, payload_kg=payload)
    if cross_mps:
        ac.set_wind_ned(*_wind_ned(runway, cross_mps))
    return ac


def land(ac, runway: Runway, settings: LandingSettings, *, wind_ned: tuple[float, float],
         max_s: float = 400.0) -> Landing:
    """Hand the aircraft over to the landing controller (autopilot off) and fly to a stop."""
    if settings.engine_out:
        ac.stop_engine()
    ctl = LandingController(runway, settings, ac.dt_s,
                            elevator_trim_norm=ac.get("fcs/elevator-pos-norm"),
                            throttle_trim=ac.get("fcs/throttle-pos-norm[0]"))
    for mode in ("ap/roll-engaged", "ap/pitch-engaged", "ap/airspeed-hold", "ap/yaw-damper"):
        ac.set(mode, 0)
    mains = [ac.node(f"gear/unit[{i}]/WOW") for i in (1, 2)]
    nose = ac.node("gear/unit[0]/WOW")
    structure = [ac.node(f"contact/unit[{i}]/WOW") for i in range(3, 6)]
    writes = [(ac.node(n), field) for n, field in (
        ("fcs/throttle-cmd-norm[0]", "throttle"), ("fcs/left-brake-cmd-norm", "brake_norm"),
        ("fcs/right-brake-cmd-norm", "brake_norm"), ("fcs/steer-cmd-norm", "steer_norm"),
        ("fcs/rudder-cmd-norm", "rudder_norm"), ("fcs/aileron-cmd-norm", "aileron_norm"),
        ("fcs/elevator-cmd-norm", "elevator_norm"))]
    wn, we = wind_ned
    fuel0 = ac.fuel_kg
    t0 = ac.time_s
    td = None
    faf = None
    max_x = max_pitch_ground = path_max = 0.0
    touched = False
    braking = None
    final_tas: list[float] = []
    while True:
        s = ac.state()
        x = LandingInput(s.time_s, math.degrees(s.lat_rad), math.degrees(s.lon_rad), s.alt_m,
                         s.tas_mps, s.v_north_mps, s.v_east_mps, s.vs_mps, s.heading_rad,
                         s.pitch_rad, s.roll_rad, s.beta_rad, s.p_rad_s, s.q_rad_s, s.r_rad_s,
                         any(m.get_double_value() > 0 for m in mains),
                         nose.get_double_value() > 0, wn, we)
        cmd = ctl.update(x)
        for node, field in writes:
            node.set_double_value(getattr(cmd, field))
        touched |= any(w.get_double_value() > 0 for w in structure)
        if faf is None:
            faf = (cmd.along_m, cmd.path_error_m)
        if cmd.phase == "final" and cmd.height_m < 150.0:
            path_max = max(path_max, abs(cmd.path_error_m))
            if 30.0 < cmd.height_m < 80.0:
                final_tas.append(s.tas_mps)
        if td is None and x.mains_on_ground:
            crab = math.atan2(math.sin(s.heading_rad - runway.heading_rad),
                              math.cos(s.heading_rad - runway.heading_rad))
            td = (cmd.along_m, -s.vs_mps, cmd.xtrack_m, s.tas_mps, s.pitch_rad, s.roll_rad, crab)
        if td is not None:
            max_x = max(max_x, abs(cmd.xtrack_m))
            if x.mains_on_ground or x.nose_on_ground:
                max_pitch_ground = max(max_pitch_ground, s.pitch_rad)
        if (braking is None and cmd.phase == "rollout"
                and cmd.brake_norm >= settings.brake_norm):
            braking = (s.ground_speed_mps, cmd.along_m)
        if cmd.phase == "stopped" or s.time_s - t0 > max_s or (
                cmd.phase == "go_around" and s.time_s - ctl.phases[-1][0] > 10.0):
            break
        ac.step()
    if td is None:
        td = (math.nan,) * 7
    if braking is None:
        braking = (math.nan, math.nan)
    return Landing(
        phases=tuple(p for _, p in ctl.phases), go_around_reason=ctl.go_around_reason,
        touchdown_along_m=td[0], touchdown_sink_mps=td[1], touchdown_xtrack_m=td[2],
        touchdown_tas_mps=td[3], touchdown_pitch_rad=td[4], touchdown_roll_rad=td[5],
        touchdown_crab_rad=td[6], max_rollout_xtrack_m=max_x, stop_along_m=cmd.along_m,
        stop_xtrack_m=cmd.xtrack_m, structure_contact=touched,
        max_pitch_on_ground_rad=max_pitch_ground, braking_speed_mps=braking[0],
        braking_m=cmd.along_m - braking[1], cg_x_m=ac.get("inertia/cg-x-in") * 0.0254,
        fuel_kg=fuel0 - ac.fuel_kg, time_s=ac.time_s - t0, faf_along_m=faf[0],
        faf_path_error_m=faf[1], end_height_m=cmd.height_m, final_path_error_max_m=path_max,
        final_tas_mean_mps=sum(final_tas) / len(final_tas) if final_tas else math.nan)


def fly_from_faf(*, cross_mps: float = 0.0, engine_out: bool = False,
                 glide_path_deg: float = 3.0, vref_mps: float | None = None,
                 faf_height_m: float = 200.0) -> Landing:
    """From the FAF at `faf_height_m` (trimmed level at Vref) to a stop, on a 1,500 m runway
    heading 070 at sea level."""
    runway = _runway()
    settings = LandingSettings(vref_mps=vref_mps or _vref_mps(),
                               glide_path_rad=math.radians(glide_path_deg),
                               engine_out=engine_out)
    ac = _start_at_faf(runway, settings, faf_height_m, cross_mps)
    return land(ac, runway, settings, wind_ned=_wind_ned(runway, cross_mps))


def gear_limit_sink_mps(mass_kg: float, wing_area_m2: float = 13.0) -> float:
    """The limit descent velocity the landing gear of a light aeroplane is designed for:
    V = 4.4 (W/S)^(1/4) ft/s with W/S in lb/ft^2, not less than 7 nor more than 10 ft/s
    (14 CFR 23.473(d) before the 2017 rewrite; CS-23.473(d) alike), in m/s."""
    w_over_s_psf = mass_kg * G / wing_area_m2 / 47.880259
    return min(max(4.4 * w_over_s_psf ** 0.25, 7.0), 10.0) * 0.3048


def closed_form_braking_m(landing: Landing, brake_norm: float) -> float:
    """s = v^2 / (2 a) from the speed where the brakes are fully on: a = (mu_b N_main +
    mu_r N_nose) / m, the braked mains' coefficient mu_b = mu_r + brake (mu_s - mu_r)
    (JSBSim's FGLGear::ComputeBrakeForceCoefficient) with male.xml's mu_r = 0.02 and
    mu_s = 0.8; the loads on the wheels from the static balance about the CG plus the load the
    braking moves to the nose wheel (CG 0.85 m above the ground; wheels at x = 1.20 and
    3.80 m); no lift, drag or thrust."""
    mu_r, mu_s, h, x_nose, x_main = 0.02, 0.8, 0.85, 1.20, 3.80
    mu_b = mu_r + brake_norm * (mu_s - mu_r)
    a_n, a_m = landing.cg_x_m - x_nose, x_main - landing.cg_x_m
    # N_n + N_m = W; N_n a_n = N_m a_m + (mu_b N_m + mu_r N_n) h  (moments about the CG)
    f_main = (a_n - mu_r * h) / (a_n + a_m + (mu_b - mu_r) * h)
    decel = G * (mu_b * f_main + mu_r * (1.0 - f_main))
    return landing.braking_speed_mps**2 / (2.0 * decel)


@pytest.fixture(scope="module")
def calm() -> Landing:
    return fly_from_faf()


#: The crosswind tested (m/s; 10 m/s = 19 kt), from either side: the controller's limit. 11 m/s
#: passes too (7.3 deg of bank at touchdown), 12 m/s does not (7.7 deg); the rudder's end is
#: near (male.xml's Cn_beta = -Cn_dr: full rudder holds 20 deg of sideslip, 11.8 m/s at Vref).
CROSSWIND_TESTED_MPS = 10.0


def tip_strike_roll_rad() -> float:
    """Bank at which a wing tip touches the runway with one main wheel on it (male.xml: tips
    at y = 8.40 m, z = +0.20 m; mains at y = 1.00 m, z = -0.90 m): atan(1.10 / 7.40)."""
    return math.atan2(0.20 + 0.90, 8.40 - 1.00)


@pytest.fixture(scope="module", params=[CROSSWIND_TESTED_MPS, -CROSSWIND_TESTED_MPS],
                ids=["from-left", "from-right"])
def crosswind(request) -> Landing:
    return fly_from_faf(cross_mps=request.param)


def _assert_landed(landing: Landing, runway: Runway) -> None:
    first, last = runway.touchdown_zone_m()
    assert landing.phases == ("final", "flare", "touchdown", "rollout", "stopped")
    assert first <= landing.touchdown_along_m <= last
    assert landing.touchdown_sink_mps < 1.0 < gear_limit_sink_mps(LANDING_MASS_KG)
    # within 3 m of the centreline at touchdown, 5 m on the rollout: the main wheels (1 m
    # either side) stay 9 m inside the edges of the 30 m runway
    assert abs(landing.touchdown_xtrack_m) < 3.0
    assert landing.max_rollout_xtrack_m < 5.0
    assert not landing.structure_contact
    assert landing.max_pitch_on_ground_rad < math.radians(7.0)  # tail at ~7.5 deg
    assert runway.on_runway(landing.stop_along_m, landing.stop_xtrack_m)


@pytest.mark.slow
def test_calm_landing_from_the_faf_to_a_stop(calm):
    runway = _runway()
    _assert_landed(calm, runway)
    assert calm.go_around_reason is None
    assert abs(calm.touchdown_crab_rad) < math.radians(1.0)
    assert abs(calm.touchdown_roll_rad) < math.radians(1.0)
    # on the glide path from 150 m down to the flare
    assert calm.faf_path_error_m == pytest.approx(0.0, abs=0.5)
    assert calm.final_path_error_max_m < 3.0


@pytest.mark.slow
def test_landing_roll_matches_the_closed_form_braking_distance(calm):
    st = LandingSettings(vref_mps=30.0)
    estimate = closed_form_braking_m(calm, st.brake_norm)
    # the closed form leaves out the lift (less load on the wheels, a longer roll) and the
    # drag (a shorter one), which nearly cancel from 30 m/s, and the pitch on the nose strut
    # (measured: 145.5 m against 145.3 m flown)
    assert estimate == pytest.approx(calm.braking_m, rel=0.05)


@pytest.mark.slow
def test_crosswind_landing_decrabs_and_stays_on_the_centreline(crosswind):
    runway = _runway()
    _assert_landed(crosswind, runway)
    # crabbed by ~17 deg on final; the rudder takes it out before the wheels touch, the wing
    # held low into the wind (a degree of margin to the tip's geometry)
    assert abs(crosswind.touchdown_crab_rad) < math.radians(2.0)
    assert abs(crosswind.touchdown_roll_rad) < tip_strike_roll_rad() - math.radians(1.0)


@pytest.mark.slow
def test_light_turbulence_landing_stays_in_the_zone_and_under_the_gear_limit():
    # MIL-F-8785C light turbulence (JSBSim milspec 3) with 5 m/s of crosswind: gusts bring
    # the sink rate at touchdown up (0.4 m/s calm), still well under the gear's design limit
    runway = _runway()
    settings = LandingSettings(vref_mps=_vref_mps())
    ac = _start_at_faf(runway, settings, 200.0, 5.0)
    ac.set_turbulence(severity=3, wind_20ft_mps=5.0, seed=1)
    landing = land(ac, runway, settings, wind_ned=_wind_ned(runway, 5.0))
    first, last = runway.touchdown_zone_m()
    assert landing.phases[-1] == "stopped" and landing.go_around_reason is None
    assert first <= landing.touchdown_along_m <= last
    assert landing.touchdown_sink_mps < 0.6 * gear_limit_sink_mps(LANDING_MASS_KG)
    assert landing.max_rollout_xtrack_m < 5.0 and not landing.structure_contact


def _start_feathered_at_faf(runway: Runway, settings: LandingSettings, faf_height_m: float):
    """Engine out, the propeller feathered and stopped (a fresh instance: a propeller that
    never turned stays stopped), trimmed in the glide at Vref over the FAF."""
    from aircraft.loading import loading_for_mass
    from aircraft.sim import Aircraft
    from aircraft.trim import trim_glide

    faf_along = settings.aim_point_m - faf_height_m / math.tan(settings.glide_path_rad)
    lat, lon, alt = runway.geodetic_of(faf_along, 0.0, faf_height_m + settings.gear_below_cg_m)
    ac = Aircraft("male")
    fuel, payload = loading_for_mass(LANDING_MASS_KG)
    point = trim_glide(ac, tas_mps=settings.vref_mps, alt_m=alt, fuel_kg=fuel,
                       payload_kg=payload, propeller="feathered")
    ac.set_loading(fuel_kg=fuel, payload_kg=payload)
    ac.set("propulsion/engine[0]/constant-speed-mode", 0)  # the blade stays at its stop
    ac.set_trim_mode(True)
    ac.set_initial_conditions(lat_rad=math.radians(lat), lon_rad=math.radians(lon), alt_m=alt,
                              tas_mps=settings.vref_mps, heading_rad=runway.heading_rad,
                              alpha_rad=point.alpha_rad, gamma_rad=point.gamma_rad)
    ac.set("fcs/elevator-cmd-norm", point.elevator_norm)
    ac.set("propulsion/engine[0]/blade-angle", point.blade_deg)
    ac.stop_engine()
    ac.set("fcs/throttle-cmd-norm[0]", 0.0)
    ac.run_ic()
    ac.set_trim_mode(False)
    return ac


@pytest.mark.slow
def test_dead_stick_landing_feathered_on_a_5_deg_path_at_the_polar_speed():
    # feathered, the best glide ratio is 15.5 (3.7 deg, glide.csv): a 5 deg path is steeper,
    # flown where the polar's glide angle is 5 deg; started 4 m/s slower, the speed must
    # settle there with the throttle at 0
    from aircraft.glide import GlidePolar

    runway = _runway()
    settings = LandingSettings(vref_mps=38.0, glide_path_rad=math.radians(5.0),
                               engine_out=True)
    ac = _start_feathered_at_faf(runway, settings, 300.0)
    landing = land(ac, runway, settings, wind_ned=(0.0, 0.0))
    _assert_landed(landing, runway)
    assert ac.get("propulsion/engine[0]/propeller-rpm") == 0.0  # still feathered and stopped
    polar = GlidePolar(propeller="feathered")
    speeds = [v / 10.0 for v in range(330, 520)]
    angles = [abs(math.asin(polar.sink_mps(v, LANDING_MASS_KG, 50.0) / v) - math.radians(5.0))
              for v in speeds]
    polar_tas = speeds[angles.index(min(angles))]
    assert landing.final_tas_mean_mps == pytest.approx(polar_tas, abs=1.0)
    assert landing.final_path_error_max_m < 3.0


@pytest.mark.slow
def test_engine_out_landing_on_a_steep_path_at_throttle_zero():
    # windmilling, the best glide ratio is ~10 (glide.csv, 5.7 deg): a dead-stick path must be
    # steeper; 7 deg is flown at ~42 m/s, where the drag balances it
    landing = fly_from_faf(engine_out=True, glide_path_deg=7.0, vref_mps=38.0)
    runway = _runway()
    _assert_landed(landing, runway)
    assert landing.fuel_kg == 0.0


@pytest.mark.slow
def test_crosswind_over_the_limit_goes_around_at_full_power():
    landing = fly_from_faf(cross_mps=CROSSWIND_TESTED_MPS + 1.0)
    assert landing.phases == ("final", "go_around")
    assert landing.go_around_reason.startswith("crosswind 11.0 m/s over the limit 10.0")
    assert landing.end_height_m > 200.0 + 15.0  # climbing from the 200 m FAF after 10 s


# ----- the approach flown by guidance and the autopilot, then the landing ------------------

#: Approach TAS (m/s): Vref (34.6 m/s at 850 kg) plus a margin for the turns.
APPROACH_TAS_MPS = 36.0


@pytest.fixture(scope="module")
def approach_and_landing():
    return fly_approach_and_landing()


def fly_approach_and_landing():
    """From 800 m above the field, 5 km left of the runway and beyond its far end, flying
    against the landing direction: guidance (L1, fly-by turns) and the autopilot fly
    `plan_approach`'s plan to the FAF; the landing controller takes over there."""
    from aircraft.flight import start_trimmed
    from aircraft.loading import loading_for_mass
    from aircraft.performance import PerformanceTable
    from aircraft.sim import Aircraft
    from bench.sim.loop import fly_plan
    from guidance.approach import plan_approach
    from guidance.guide import Guidance

    runway = _runway()
    lat, lon, alt = runway.geodetic_of(3000.0, -5000.0, 800.0)
    course = runway.heading_rad + math.pi
    approach = plan_approach(runway, lat, lon, alt, tas_mps=APPROACH_TAS_MPS,
                             arrival_course_rad=course)
    ac = Aircraft("male")
    fuel, payload = loading_for_mass(LANDING_MASS_KG)
    start_trimmed(ac, lat_rad=math.radians(lat), lon_rad=math.radians(lon), alt_m=alt,
                  tas_mps=APPROACH_TAS_MPS, heading_rad=course, fuel_kg=fuel, payload_kg=payload)
    fuel0 = ac.fuel_kg
    flight = fly_plan(ac, Guidance(approach.plan, envelope=PerformanceTable()),
                      guidance_hz=4.0, max_time_s=1500.0)
    s = ac.state()
    at_faf = (*runway.along_xtrack_m(math.degrees(s.lat_rad), math.degrees(s.lon_rad)),
              s.alt_m, s.heading_rad, fuel0 - s.fuel_kg)
    landing = land(ac, runway, LandingSettings(vref_mps=_vref_mps()), wind_ned=(0.0, 0.0))
    return approach, flight, at_faf, landing


@pytest.mark.slow
def test_approach_from_800_m_orbits_down_flies_the_pattern_and_lands(approach_and_landing):
    approach, flight, (along, xtrack, alt, heading, _), landing = approach_and_landing
    runway = _runway()
    assert approach.kind == "pattern" and approach.orbit_sides > 0
    assert flight.finished
    assert [wp for wp, _ in flight.arrivals] == list(range(1, len(approach.plan.waypoints)))
    # at pattern height (300 m) by the downwind's start: the orbit lost the 500 m
    ds = [w.name for w in approach.plan.waypoints].index("DS")
    t_ds = dict(flight.arrivals)[ds]
    near = min(flight.samples, key=lambda x: abs(x.time_s - t_ds))
    assert near.alt_m == pytest.approx(300.0, abs=5.0)
    # the FAF: on the centreline, at pattern height, on the runway heading, and the glide
    # path's trigonometry puts it 300 / tan(3 deg) = 5,724 m before the aim point
    assert approach.faf_along_m == pytest.approx(200.0 - 300.0 / math.tan(math.radians(3.0)))
    assert along == pytest.approx(approach.faf_along_m, abs=15.0)
    assert abs(xtrack) < 5.0 and alt == pytest.approx(300.0, abs=3.0)
    assert abs(math.remainder(heading - runway.heading_rad, 2 * math.pi)) < math.radians(3.0)
    _assert_landed(landing, runway)


def _figures() -> None:
    """The measured figures of the report: `python tests/guidance/test_landing.py`."""
    cases = {f"crosswind {w:+.0f} m/s": dict(cross_mps=w)
             for w in (0.0, 5.0, 10.0, -10.0, 11.0, -11.0, 12.0, -12.0)}
    cases["engine out, windmilling, 7 deg"] = dict(engine_out=True, glide_path_deg=7.0,
                                                    vref_mps=38.0)
    runway = _runway()
    keys = ("touchdown_along_m", "touchdown_sink_mps", "touchdown_xtrack_m",
            "touchdown_tas_mps", "max_rollout_xtrack_m", "stop_along_m", "braking_m",
            "fuel_kg", "time_s")
    for name, kw in cases.items():
        kw.setdefault("vref_mps", None)
        landing = fly_from_faf(**kw) if abs(kw.get("cross_mps", 0.0)) <= 10.0 else None
        if landing is None:  # beyond the controller's limit: flown with the limit raised
            settings = LandingSettings(vref_mps=_vref_mps(), crosswind_limit_mps=20.0)
            ac = _start_at_faf(runway, settings, 200.0, kw["cross_mps"])
            landing = land(ac, runway, settings, wind_ned=_wind_ned(runway, kw["cross_mps"]))
        print(name, landing.phases[-1], landing.go_around_reason,
              {k: round(getattr(landing, k), 2) for k in keys},
              f"roll {math.degrees(landing.touchdown_roll_rad):.1f} deg",
              f"crab {math.degrees(landing.touchdown_crab_rad):.1f} deg",
              f"braking closed form {closed_form_braking_m(landing, 0.5):.1f} m")
    settings = LandingSettings(vref_mps=38.0, glide_path_rad=math.radians(5.0), engine_out=True)
    feathered = land(_start_feathered_at_faf(runway, settings, 300.0), runway, settings,
                     wind_ned=(0.0, 0.0))
    print("engine out, feathered, 5 deg", feathered.phases[-1],
          {k: round(getattr(feathered, k), 2) for k in (*keys, "final_tas_mean_mps")})
    print("gear limit sink", round(gear_limit_sink_mps(LANDING_MASS_KG), 2), "m/s")
    approach, flight, at_faf, landing = fly_approach_and_landing()
    print(f"approach: {approach.kind}, {approach.orbit_sides} orbit sides, "
          f"{flight.end_time_s - flight.start_time_s:.0f} s to the FAF, there along "
          f"{at_faf[0]:.0f} m (planned {approach.faf_along_m:.0f}), xtrack {at_faf[1]:.2f} m, "
          f"altitude {at_faf[2]:.1f} m, fuel {at_faf[4]:.2f} kg; landing from the FAF: "
          f"{ {k: round(getattr(landing, k), 2) for k in keys} }")


if __name__ == "__main__":
    _figures()
