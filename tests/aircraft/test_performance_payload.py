"""The table of a given payload: against fresh JSBSim trims of that loading, and the default
(nominal payload) table against the outputs of format 1, bit for bit."""

import json
from pathlib import Path

import numpy as np
import pytest

from aircraft.calibrate import max_level_speed_mps, stall_speed_mps, trim_at_mass
from aircraft.errors import PerformanceTableError, TrimFailure
from aircraft.loading import EMPTY_MASS_KG, cg_loading
from aircraft.performance import PerformanceTable
from aircraft.sim import PROJECT_ROOT
from aircraft.trim import trim

DATA = Path(__file__).parent / "data"
TANK_CAPACITY_KG = 300.0


@pytest.fixture(scope="module")
def tables():
    return {p: PerformanceTable(payload_kg=p) for p in (60.0, 150.0, 330.0)}


def _fresh(ac, payload_kg, *, tas, alt, mass, vs=0.0, throttle=None):
    """A trim of the real loading: the payload on its point mass, the rest as fuel."""
    return trim(ac, tas_mps=tas, alt_m=alt, fuel_kg=mass - EMPTY_MASS_KG - payload_kg,
                payload_kg=payload_kg, vs_mps=vs, throttle=throttle)


def _mass_range(payload_kg):
    """Masses a flight with this payload can have (5 kg of fuel up to full tanks, MTOW)."""
    return (max(600.0, EMPTY_MASS_KG + payload_kg + 5.0),
            min(1016.0, EMPTY_MASS_KG + payload_kg + TANK_CAPACITY_KG))


def test_150_kg_at_900_kg_3000_m_42_6_mps_is_the_trim_of_that_loading(ac, table, tables):
    point = _fresh(ac, 150.0, tas=42.6, alt=3000.0, mass=900.0)
    predicted = float(tables[150.0].fuel_flow_kg_s(42.6, 3000.0, 900.0))
    assert predicted / point.fuel_flow_kg_s - 1 == pytest.approx(0.0, abs=0.002)
    # the nominal table, whose 204 kg sit further forward, is 1.2 % high here
    assert float(table.fuel_flow_kg_s(42.6, 3000.0, 900.0)) / point.fuel_flow_kg_s - 1 > 0.01


@pytest.mark.parametrize("payload_kg", [60.0, 150.0, 330.0])
def test_payload_table_matches_retrimmed_points(ac, tables, payload_kg):
    tab = tables[payload_kg]
    lo_mass, hi_mass = _mass_range(payload_kg)
    rng = np.random.default_rng(int(payload_kg) + 20261215)
    errors = []
    while len(errors) < 25:
        alt, mass = rng.uniform(0.0, 8000.0), rng.uniform(lo_mass, hi_mass)
        lo, hi = tab.tas_limits_mps(alt, mass)
        tas = rng.uniform(lo, hi)
        vs = rng.choice([0.0, tab.climb_rate_mps(tas, alt, mass),
                         -tab.descent_rate_mps(tas, alt, mass)])
        try:
            point = _fresh(ac, payload_kg, tas=tas, alt=alt, mass=mass, vs=vs)
        except TrimFailure:
            continue
        predicted = float(tab.fuel_flow_kg_s(tas, alt, mass, vs))
        errors.append((predicted - point.fuel_flow_kg_s) / point.fuel_flow_kg_s)
    errors = np.abs(errors)
    assert errors.max() < 0.01, f"worst relative fuel-flow error {errors.max():.4f} > 0.01"


@pytest.mark.parametrize(("payload_kg", "alt", "mass"), [(150.0, 3700.0, 950.0),
                                                         (60.0, 1300.0, 700.0)])
def test_payload_band_and_climb_match_fresh_trims(ac, tables, payload_kg, alt, mass):
    tab = tables[payload_kg]
    # the calibration's own bisections, at this payload's centre of gravity (a real loading
    # here), off the grid in altitude and mass
    v_stall = stall_speed_mps(ac, alt, mass, payload_kg)
    v_max = max_level_speed_mps(ac, alt, mass, 1.2 * v_stall, payload_kg)
    assert tab.stall_speed_mps(alt, mass) == pytest.approx(v_stall, rel=0.01)
    lo, hi = tab.tas_limits_mps(alt, mass)
    assert lo == pytest.approx(1.2 * v_stall, rel=0.01)
    assert hi == pytest.approx(v_max, rel=0.01)
    tas = 0.5 * (lo + hi)
    full = _fresh(ac, payload_kg, tas=tas, alt=alt, mass=mass, vs=None, throttle=0.98)
    assert tab.max_climb_rate_mps(tas, alt, mass) == pytest.approx(full.vs_mps, abs=0.05)
    level = _fresh(ac, payload_kg, tas=tas, alt=alt, mass=mass)
    assert float(tab.throttle(tas, alt, mass)) == pytest.approx(level.throttle, abs=0.005)
    assert float(tab.shaft_power_w(tas, alt, mass)) == pytest.approx(level.shaft_power_w,
                                                                      rel=0.01)


def test_default_table_gives_the_outputs_of_format_1_bit_for_bit(table):
    doc = json.loads((DATA / "table_format1_outputs.json").read_text())
    explicit = PerformanceTable(payload_kg=204.0)
    for t in (table, explicit):
        for p in doc["points"]:
            tas, alt, mass, vs = (float.fromhex(p[k]) for k in ("tas_mps", "alt_m", "mass_kg",
                                                                "vs_mps"))
            v = np.array([tas, tas + 1.7, 0.5 * (tas + 40.0)])
            got = {
                "fuel_flow_kg_s": t.fuel_flow_kg_s(v, alt, mass, vs),
                "fuel_flow_slope": t.fuel_flow_slope(v, alt, mass, vs),
                "throttle": t.throttle(v, alt, mass, vs),
                "shaft_power_w": t.shaft_power_w(v, alt, mass, vs),
                "fuel_flow_scalar": [t.fuel_flow_kg_s(tas, alt, mass, vs)],
                "fuel_flow_level": [t.fuel_flow_kg_s(tas, alt, mass)],
                "climb_curves": np.concatenate(t.climb_curves(tas, alt, mass)),
                "tas_limits_mps": t.tas_limits_mps(alt, mass),
                "stall_speed_mps": [t.stall_speed_mps(alt, mass)],
                "max_climb_rate_mps": [t.max_climb_rate_mps(tas, alt, mass)],
                "climb_rate_mps": [t.climb_rate_mps(tas, alt, mass)],
                "descent_rate_mps": [t.descent_rate_mps(tas, alt, mass)],
            }
            for key, expected in p["values"].items():
                assert [float(x).hex() for x in got[key]] == expected, (key, p)


def test_payloads_near_the_nominal_one_give_nearly_its_table(table):
    near = PerformanceTable(payload_kg=203.5)
    v = np.linspace(36.0, 56.0, 6)
    for mass in (760.0, 850.0, 1000.0):  # masses a 204 kg payload can fly at
        np.testing.assert_allclose(near.fuel_flow_kg_s(v, 3000.0, mass),
                                   table.fuel_flow_kg_s(v, 3000.0, mass), rtol=2e-3)


@pytest.mark.parametrize(("mass", "payload"), [(1016.0, 150.0), (700.0, 300.0),
                                               (900.0, 150.0)])
def test_cg_loading_has_the_mass_and_centre_of_gravity_of_the_payload(ac, mass, payload):
    # hand sums from the model file: empty 512 kg at x 3.55 m, payload at (3.00, -0.15) m,
    # fuel spread over tanks at x 3.20 and 3.60 m, z 0
    fuel = mass - 512.0 - payload
    x_cg = (512.0 * 3.55 + payload * 3.00 + fuel * 3.40) / mass
    z_cg = payload * -0.15 / mass
    load = cg_loading(mass, payload, payload_location_m=ac.payload_location_m,
                      fuel_location_m=ac.fuel_location_m, fuel_capacity_kg=ac.fuel_capacity_kg)
    assert 5.0 <= load.fuel_kg <= 300.0
    assert (load.payload_location_m is None) == (5.0 <= fuel <= 300.0)
    ac.set_loading(fuel_kg=load.fuel_kg, payload_kg=load.payload_kg,
                   payload_location_m=load.payload_location_m)
    ac.run_ic()
    assert ac.mass_kg == pytest.approx(mass, rel=1e-6)
    assert ac.get("inertia/cg-x-in") * 0.0254 == pytest.approx(x_cg, abs=1e-6)
    assert ac.get("inertia/cg-z-in") * 0.0254 == pytest.approx(z_cg, abs=1e-6)


def test_a_moved_point_mass_goes_back_with_the_next_default_loading(ac):
    ac.set_loading(fuel_kg=100.0, payload_kg=150.0)
    before = ac.get("inertia/pointmass-location-X-inches")
    trim_at_mass(ac, tas_mps=42.0, alt_m=3000.0, mass_kg=1016.0, payload_kg=100.0)
    assert ac.get("inertia/pointmass-location-X-inches") != before
    ac.set_loading(fuel_kg=100.0, payload_kg=150.0)
    assert ac.get("inertia/pointmass-location-X-inches") == before


@pytest.mark.parametrize("payload_kg", [-1.0, 400.5])
def test_a_payload_outside_0_400_kg_is_refused(payload_kg):
    with pytest.raises(PerformanceTableError, match=rf"payload_kg = {payload_kg:g} kg outside"):
        PerformanceTable(payload_kg=payload_kg)


def test_a_format_1_table_is_refused_with_the_way_out(tmp_path):
    src = PROJECT_ROOT / "aircraft" / "male"
    for name in ("performance.csv", "envelope.csv"):
        text = (src / name).read_text().replace("# format_version=2", "# format_version=1")
        (tmp_path / name).write_text(text)
    with pytest.raises(PerformanceTableError,
                       match=r"format_version '1', expected 2; regenerate with `bench calibrate`"):
        PerformanceTable(tmp_path)
