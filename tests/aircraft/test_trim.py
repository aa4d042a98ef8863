"""Our own trim converges across the envelope, fails cleanly outside, and obeys physics."""

import math

import pytest

from aircraft.calibrate import trim_at_mass
from aircraft.errors import TrimFailure
from aircraft.trim import trim
from aircraft.units import G0_MPS2


def isa_density(alt_m: float) -> float:
    """ISA troposphere density (ICAO Doc 7488), independent of JSBSim."""
    t = 288.15 - 0.0065 * alt_m
    p = 101325.0 * (t / 288.15) ** (G0_MPS2 / (287.05287 * 0.0065))
    return p / (287.05287 * t)


@pytest.mark.parametrize("alt_m", [0.0, 3000.0, 6000.0])
@pytest.mark.parametrize("mass_kg", [716.0, 1016.0])
@pytest.mark.parametrize("frac", [0.1, 0.5, 0.9])
def test_level_trim_converges_inside_envelope(ac, table, alt_m, mass_kg, frac):
    lo, hi = table.tas_limits_mps(alt_m, mass_kg)
    tas = lo + frac * (hi - lo)
    p = trim_at_mass(ac, tas_mps=tas, alt_m=alt_m, mass_kg=mass_kg)
    assert 0.0 < p.throttle <= 0.98
    assert abs(ac.get("accelerations/udot-ft_sec2")) * 0.3048 < 1e-3
    assert abs(ac.get("accelerations/wdot-ft_sec2")) * 0.3048 < 1e-3
    # Vertical balance in level flight: lift + thrust sin(alpha) = apparent weight, with
    # JSBSim's gravitation at the trim point (the equator) less the Earth-rotation centrifugal
    # term omega^2 R (0.034 m/s2).
    lift_n = ac.get("forces/fwz-aero-lbs") * 4.4482216  # JSBSim reports lift positive here
    vertical_n = lift_n + p.thrust_n * math.sin(p.alpha_rad)
    g_apparent = ac.get("accelerations/gravity-ft_sec2") * 0.3048 - 7.2921159e-5**2 * 6378137.0
    assert vertical_n == pytest.approx(p.mass_kg * g_apparent, rel=0.005)


def test_climb_and_descent_trims_need_the_right_power(ac):
    level = trim_at_mass(ac, tas_mps=40.0, alt_m=3000.0, mass_kg=900.0, vs_mps=0.0)
    climb = trim_at_mass(ac, tas_mps=40.0, alt_m=3000.0, mass_kg=900.0, vs_mps=1.5)
    descent = trim_at_mass(ac, tas_mps=40.0, alt_m=3000.0, mass_kg=900.0, vs_mps=-1.5)
    # Extra thrust power of a climb is m g vs (closed form); shaft power adds it over the
    # propeller efficiency, which for this propeller is 0.6-0.9.
    extra_thrust_w = (climb.thrust_n - level.thrust_n) * 40.0
    assert extra_thrust_w == pytest.approx(900.0 * G0_MPS2 * 1.5, rel=0.03)
    eta = extra_thrust_w / (climb.shaft_power_w - level.shaft_power_w)
    assert 0.6 < eta < 0.9
    assert descent.fuel_flow_kg_s < level.fuel_flow_kg_s < climb.fuel_flow_kg_s


def test_stall_matches_closed_form(table):
    # 1-g stall TAS where the trim reaches its alpha cap (13 deg, CL = 1.53 in the lift table)
    for alt_m, mass_kg in ((0.0, 1016.0), (5000.0, 800.0)):
        v_closed = math.sqrt(2 * mass_kg * G0_MPS2 / (isa_density(alt_m) * 13.0 * 1.53))
        assert table.stall_speed_mps(alt_m, mass_kg) == pytest.approx(v_closed, rel=0.02)


def test_too_slow_fails_with_stall_reason(ac):
    with pytest.raises(TrimFailure, match=r"alpha would exceed.*stall"):
        trim(ac, tas_mps=22.0, alt_m=3000.0, fuel_kg=300.0, payload_kg=204.0)


def test_too_fast_fails_with_power_reason(ac):
    with pytest.raises(TrimFailure, match=r"TAS 70.00 m/s.*needs more power"):
        trim(ac, tas_mps=70.0, alt_m=3000.0, fuel_kg=300.0, payload_kg=204.0)


def test_too_steep_climb_fails_with_power_reason(ac):
    with pytest.raises(TrimFailure, match="needs more power"):
        trim(ac, tas_mps=55.0, alt_m=7000.0, fuel_kg=300.0, payload_kg=204.0, vs_mps=4.0)


def test_full_throttle_trim_solves_for_climb_rate(ac):
    p = trim(ac, tas_mps=40.0, alt_m=0.0, fuel_kg=300.0, payload_kg=204.0, vs_mps=None,
             throttle=0.98)
    assert 2.5 < p.vs_mps < 6.0
    assert p.throttle == 0.98
