"""Engine-out glide: the trim obeys the model's own drag polar, the table matches fresh trims,
the best glide scales as the closed form says, and a glide flown in JSBSim covers the distance
the table predicts."""

import itertools
import math
import shutil

import pytest

from aircraft.errors import PerformanceTableError
from aircraft.glide import GlidePolar
from aircraft.loading import loading_for_mass
from aircraft.sim import PROJECT_ROOT, Aircraft
from aircraft.trim import trim_glide

# The model's aerodynamics as male.xml writes them (README "The aircraft model"), used here as
# the closed-form reference: CL = CL_wing(alpha) + 0.35 de, CD = 0.048 + 0.021 (CL_wing - 0.2)^2
# + 0.03 |de|, CL_wing linear at 5.5 /rad (0.35 at alpha 0) up to 13 deg, de = 0.349 x norm.
CD0, K, CL_OFFSET = 0.048, 0.021, 0.2
CL_DE, CD_DE, DE_RAD = 0.35, 0.03, 0.349
S_M2 = 13.0


def cl_wing(alpha_rad: float) -> float:
    """male.xml's lift table between -5 and 13.5 deg (piecewise linear, checked points)."""
    table = ((-5.0, -0.13), (0.0, 0.35), (5.0, 0.83), (8.0, 1.118), (10.0, 1.31), (11.0, 1.39),
             (12.0, 1.46), (13.0, 1.53), (13.5, 1.55))
    a = math.degrees(alpha_rad)
    for (a0, c0), (a1, c1) in itertools.pairwise(table):
        if a0 <= a <= a1:
            return c0 + (c1 - c0) * (a - a0) / (a1 - a0)
    raise ValueError(f"alpha {a} deg outside the checked range")


def polar_ratio(alpha_rad: float, elevator_norm: float, propeller_drag_coeff: float = 0.0
                ) -> float:
    """L/D of the aircraft from the closed-form coefficients at a trimmed alpha and elevator."""
    de = elevator_norm * DE_RAD
    clw = cl_wing(alpha_rad)
    cl = clw + CL_DE * de
    cd = CD0 + K * (clw - CL_OFFSET) ** 2 + CD_DE * abs(de) + propeller_drag_coeff
    return cl / cd


def isa_rho(alt_m: float) -> float:
    return 1.225 * (1 - 2.25577e-5 * alt_m) ** 4.2559


@pytest.fixture(scope="module")
def feathered() -> GlidePolar:
    return GlidePolar(propeller="feathered")


@pytest.fixture(scope="module")
def windmilling() -> GlidePolar:
    return GlidePolar(propeller="windmilling")


@pytest.mark.parametrize(("tas", "alt", "mass"), [(36.0, 2000.0, 760.0), (47.0, 5200.0, 980.0)])
def test_feathered_glide_trim_is_the_closed_form_polar(tas, alt, mass):
    """A stopped propeller has no force in JSBSim, so the glide ratio is the airframe's L/D."""
    fuel, payload = loading_for_mass(mass)
    p = trim_glide(Aircraft("male"), tas_mps=tas, alt_m=alt, fuel_kg=fuel, payload_kg=payload,
                   propeller="feathered")
    assert abs(p.thrust_n) < 1e-6 and p.engine_rpm < 1.0 and p.fuel_flow_kg_s == 0.0
    ratio = -1.0 / math.tan(p.gamma_rad)
    assert ratio == pytest.approx(polar_ratio(p.alpha_rad, p.elevator_norm), rel=0.003)


def test_windmilling_loses_exactly_the_propeller_drag():
    """The windmilling glide is steeper by the propeller's drag (its negative thrust), taken as a
    drag coefficient on top of the clean polar."""
    mass, alt, tas = 900.0, 3000.0, 40.0
    fuel, payload = loading_for_mass(mass)
    p = trim_glide(Aircraft("male"), tas_mps=tas, alt_m=alt, fuel_kg=fuel, payload_kg=payload,
                   propeller="windmilling")
    assert p.thrust_n < -100.0 and p.engine_rpm > 1000.0  # a real windmill, not a stopped prop
    assert p.fuel_flow_kg_s == 0.0
    cd_prop = -p.thrust_n / (0.5 * isa_rho(alt) * tas**2 * S_M2)
    ratio = -1.0 / math.tan(p.gamma_rad)
    # the thrust line is within ~1 deg of the flight path at these alphas: 1 % allowance
    assert ratio == pytest.approx(polar_ratio(p.alpha_rad, p.elevator_norm, cd_prop), rel=0.01)
    assert ratio < 0.8 * polar_ratio(p.alpha_rad, p.elevator_norm)


@pytest.mark.parametrize("propeller", ["windmilling", "feathered"])
def test_table_matches_fresh_trims_between_its_nodes(propeller, feathered, windmilling):
    polar = feathered if propeller == "feathered" else windmilling
    ac = Aircraft("male")
    for tas, alt, mass in ((41.0, 2200.0, 770.0), (45.0, 3700.0, 930.0)):
        fuel, payload = loading_for_mass(mass)
        p = trim_glide(ac, tas_mps=tas, alt_m=alt, fuel_kg=fuel, payload_kg=payload,
                       propeller=propeller)
        assert polar.sink_mps(tas, mass, alt) == pytest.approx(-p.vs_mps, rel=0.01)


def test_best_glide_scales_as_the_closed_form(feathered, windmilling):
    """V_bg ~ sqrt(m / rho) at a fixed lift coefficient; the offset polar's (L/D)max is
    1 / (2 k (CL* - CL0)) at CL* = sqrt(CD0 / k + CL0^2) = 1.525, at the stall: so the best glide
    at or above 1.2 x stall sits on that floor, and its L/D is the polar's at CL_stall / 1.44
    less the elevator's trim drag."""
    cl_star = math.sqrt(CD0 / K + CL_OFFSET**2)
    ld_max = 1.0 / (2 * K * (cl_star - CL_OFFSET))
    assert cl_star == pytest.approx(1.525, abs=0.001) and ld_max == pytest.approx(17.97, abs=0.01)
    for alt in (0.0, 3000.0):
        v_ref, ld_ref = feathered.best_glide(1016.0, alt)
        for mass in (700.0, 850.0):
            v, ld = feathered.best_glide(mass, alt)
            assert v == pytest.approx(v_ref * math.sqrt(mass / 1016.0), rel=0.01)
            assert ld == pytest.approx(ld_ref, rel=0.02)
        cl_floor = 1.53 / 1.2**2
        ld_clean = cl_floor / (CD0 + K * (cl_floor - CL_OFFSET) ** 2)
        assert 0.9 * ld_clean < ld_ref < ld_clean < ld_max
        assert v_ref == pytest.approx(feathered.min_tas_mps(1016.0, alt), rel=0.005)
        _, ld_w = windmilling.best_glide(1016.0, alt)
        assert ld_w < 0.8 * ld_ref  # the windmilling propeller's drag


def test_glide_range_integrates_the_polar_and_the_wind(windmilling):
    still = windmilling.glide_range_m(3000.0, 850.0, 0.0, to_alt_m=500.0)
    _, ld_top = windmilling.best_glide(850.0, 3000.0)
    _, ld_low = windmilling.best_glide(850.0, 500.0)
    assert 2500.0 * min(ld_top, ld_low) <= still <= 2500.0 * max(ld_top, ld_low)
    tail = windmilling.glide_range_m(3000.0, 850.0, 10.0, to_alt_m=500.0)
    head = windmilling.glide_range_m(3000.0, 850.0, -10.0, to_alt_m=500.0)
    # at the still-air best speed a tailwind w adds w x (time aloft); flying faster into the
    # headwind loses less than w x time
    v, _ = windmilling.best_glide(850.0, 1750.0)
    t_aloft = 2500.0 / windmilling.sink_mps(v, 850.0, 1750.0)
    assert tail > still + 0.95 * 10.0 * t_aloft
    assert still - 10.0 * t_aloft * 1.05 < head < still - 0.5 * 10.0 * t_aloft
    assert windmilling.glide_range_m(500.0, 850.0, 0.0, to_alt_m=500.0) == 0.0


def test_stale_or_missing_table_is_refused(tmp_path):
    with pytest.raises(PerformanceTableError, match="no glide table"):
        GlidePolar(tmp_path / "glide.csv")
    from aircraft.sim import PROJECT_ROOT
    stale = tmp_path / "glide.csv"
    text = (PROJECT_ROOT / "aircraft" / "male" / "glide.csv").read_text()
    stale.write_text(text.replace("# model_sha256=", "# model_sha256=0", 1))
    with pytest.raises(PerformanceTableError, match="model_sha256 differs"):
        GlidePolar(stale)
    shutil.copy(PROJECT_ROOT / "aircraft" / "male" / "glide.csv", tmp_path / "ok.csv")
    with pytest.raises(PerformanceTableError, match="propeller state"):
        GlidePolar(tmp_path / "ok.csv", propeller="reversed")


def _fly_glide(polar: GlidePolar, mass_kg: float, top_m: float, bottom_m: float
               ) -> tuple[float, float]:
    """Fly a straight engine-out glide in JSBSim from above `top_m` to `bottom_m`, holding the
    table's best-glide TAS by pitch (a PI speed loop over a PI pitch loop on the elevator) and
    the heading with the autopilot's roll channel; returns (ground distance between the two
    altitudes, largest speed error after `top_m`)."""
    import pymap3d.vincenty

    ac = Aircraft("male")
    fuel, payload = loading_for_mass(mass_kg)
    start_m = top_m + 100.0
    v0, _ = polar.best_glide(mass_kg, start_m)
    tp = trim_glide(ac, tas_mps=v0, alt_m=start_m, fuel_kg=fuel, payload_kg=payload,
                    propeller=polar.propeller)
    ac.set_loading(fuel_kg=fuel, payload_kg=payload)
    ac.set_initial_conditions(lat_rad=0.0, lon_rad=0.0, alt_m=start_m, tas_mps=v0,
                              heading_rad=0.0, alpha_rad=tp.alpha_rad, gamma_rad=tp.gamma_rad)
    # the engine stops while turning: the propeller windmills on at its fine-pitch stop
    ac.set("propulsion/engine[0]/constant-speed-mode", 0)
    ac.set("propulsion/engine[0]/blade-angle", 10.0)
    ac.start_engine()
    ac.set("fcs/throttle-cmd-norm[0]", 0.6)
    ac.run_ic()
    ac.settle_propulsion()
    ac.stop_engine()
    ac.set("fcs/throttle-cmd-norm[0]", 0.0)
    ac.run_ic()
    ac.settle_propulsion()
    ac.set("fcs/elevator-cmd-norm", tp.elevator_norm)
    ac.set_autopilot(heading_rad=0.0, bank_limit_rad=0.35)
    ac.set("ap/roll-engaged", 1)
    ac.set("ap/yaw-damper", 1)
    theta_trim = tp.alpha_rad + tp.gamma_rad
    steps, dt = 6, ac.dt_s * 6  # control at 20 Hz
    i_pitch = i_speed = 0.0
    v_target, next_target_s = v0, 0.0
    top = bottom = None
    worst = 0.0
    while bottom is None:
        s = ac.state()
        if s.time_s >= next_target_s:
            v_target, _ = polar.best_glide(mass_kg, s.alt_m)
            next_target_s = s.time_s + 1.0
        err_v = s.tas_mps - v_target
        theta_cmd = theta_trim + 0.02 * err_v + i_speed
        i_speed += 0.004 * err_v * dt
        err_theta = theta_cmd - s.pitch_rad
        elevator = tp.elevator_norm - (2.5 * err_theta + i_pitch) + 0.8 * s.q_rad_s
        i_pitch += 1.0 * err_theta * dt
        ac.set("fcs/elevator-cmd-norm", max(-1.0, min(1.0, elevator)))
        if top is None and s.alt_m <= top_m:
            top = s
        if top is not None:
            worst = max(worst, abs(err_v))
        if s.alt_m <= bottom_m:
            bottom = s
        ac.step(steps)
    assert ac.get("propulsion/engine[0]/propeller-rpm") > 1000.0  # windmilled all the way
    dist = pymap3d.vincenty.vdist(math.degrees(top.lat_rad), math.degrees(top.lon_rad),
                                  math.degrees(bottom.lat_rad), math.degrees(bottom.lon_rad))[0]
    return float(dist), worst


@pytest.mark.slow
def test_a_flown_glide_covers_the_predicted_distance(windmilling):
    """3,000 m to 500 m at 850 kg, windmilling: ~26 km in ~750 s. Measured 2026-12-21: flown
    25.96 km, predicted 25.78 km (-0.7 %); the flight's speed stays within 0.1 m/s of its
    target, so the error is the table's (interpolation and the trim's steady state)."""
    flown, worst = _fly_glide(windmilling, 850.0, 3000.0, 500.0)
    predicted = windmilling.glide_range_m(3000.0, 850.0, 0.0, to_alt_m=500.0)
    assert worst < 0.5
    assert predicted == pytest.approx(flown, rel=0.02)


def test_feather_command_reaches_the_feathered_polars_state():
    """The model feathers without any change: JSBSim's feather command (fcs/feather-cmd-norm)
    drives a governed blade to the coarse-pitch stop (`maxpitch`, 50 deg) and the windmilling
    propeller of a stopped engine comes to rest: the state the feathered polar is trimmed in."""
    ac = Aircraft("male")
    fuel, payload = loading_for_mass(850.0)
    ac.set_loading(fuel_kg=fuel, payload_kg=payload)
    ac.set_initial_conditions(lat_rad=0.0, lon_rad=0.0, alt_m=3000.0, tas_mps=37.0,
                              heading_rad=0.0, alpha_rad=0.1, gamma_rad=-0.08)
    ac.start_engine()
    ac.set("fcs/throttle-cmd-norm[0]", 0.5)
    ac.run_ic()
    ac.settle_propulsion()
    ac.stop_engine()
    ac.step(120 * 5)
    assert ac.get("propulsion/engine[0]/propeller-rpm") > 1000.0  # windmilling, governed
    assert ac.get("propulsion/engine[0]/thrust-lbs") < 0.0
    ac.set("fcs/feather-cmd-norm", 1.0)
    ac.step(120 * 15)
    assert ac.get("propulsion/engine[0]/blade-angle") > 49.5
    assert ac.get("propulsion/engine[0]/propeller-rpm") < 1.0
    assert ac.get("propulsion/engine[0]/thrust-lbs") == 0.0


def test_a_recalibrated_sub_grid_writes_the_shipped_rows(tmp_path):
    # the writer (aircraft.calibrate.write_table_csv, shared with the performance table) and
    # the trims: a sub-grid trimmed again gives the shipped file's rows at those points, text
    # for text, and the written file loads
    from aircraft.glide import GlideGrid, GlidePolar, _read, calibrate_glide

    grid = GlideGrid(tas_mps=(38.0, 42.0, 46.0), alt_m=(3000.0,), mass_kg=(850.0, 1016.0))
    path = calibrate_glide(tmp_path / "glide.csv", grid=grid)
    _, fresh = _read(path)
    _, shipped = _read(PROJECT_ROOT / "aircraft" / "male" / "glide.csv")

    def key(r):
        return (r["propeller"], r["tas_mps"], r["alt_m"], r["mass_kg"])
    by_key = {key(r): r for r in shipped}
    assert fresh and all(by_key[key(r)] == r for r in fresh)
    GlidePolar(path)


def test_vectorised_sinks_and_the_speed_band_are_the_scalar_polar(feathered):
    """`sinks_mps` (the planner's GlideModel call) is `sink_mps` at every speed, NaN outside
    min_tas_mps..max_tas_mps; the band's top is where the scalar polar ends too (at most the
    table's fastest trim, 70 m/s, less between nodes, whose normalised ranges overlap)."""
    import numpy as np

    from planner.glide import GlideModel

    assert isinstance(feathered, GlideModel)
    for mass, alt in ((700.0, 800.0), (930.0, 3700.0)):
        lo, hi = feathered.min_tas_mps(mass, alt), feathered.max_tas_mps(mass, alt)
        assert 60.0 < hi <= 70.0 + 1e-9 and lo < hi
        assert math.isnan(feathered.sink_mps(hi + 0.01, mass, alt))
        assert math.isfinite(feathered.sink_mps(hi - 0.01, mass, alt))
        v = np.array([lo - 1.0, lo, 0.5 * (lo + hi), hi, hi + 1.0])
        sinks = feathered.sinks_mps(v, mass, alt)
        assert np.isnan(sinks[0]) and np.isnan(sinks[-1])
        for tas, sink in zip(v[1:-1], sinks[1:-1], strict=True):
            assert sink == pytest.approx(feathered.sink_mps(float(tas), mass, alt), rel=1e-12)
