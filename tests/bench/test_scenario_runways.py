"""`[[runways]]`, a TOW's / LW's `runway` and `[flight]` (issue #15, item 1): the file's values
are loaded as written (and the threshold lands where a km position says in the mission frame);
a runway is referenced only by a TOW or an LW, must exist and lie within 30 km of it; with
take-off or landing on, a TOW or LW without one gets a derived runway whose heading is checked
against an independent bearing (hand trigonometry at the origin, pymap3d's ENU/AER functions
elsewhere); heights are cross-checked; ranges, bad types, NaN and missing keys are refused with
one line naming the key; `extends` merges the new tables; nothing changes without [flight]."""

from __future__ import annotations

import dataclasses
import io
import math
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pymap3d
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bench.cli import main
from bench.errors import ScenarioError
from bench.scenario import load_scenario
from bench.scenario.runways import guidance_runway
from bench.scenario.spec import FlightSpec

ROOT = Path(__file__).resolve().parents[2] / "scenarios"
EARTH_RADIUS_M = 6371e3  # the sphere of the test's own "point on the ground" (drop e²+n²/2R)

# TOW at the origin; the successors of W_TOW (ENU1, ENU2) have their centroid at (50, 25) km,
# the subsets before W_LW (EXU1, EXU2) theirs at (25, 90) km.
BASE = """\
name = "rw"

[origin]
lat_deg = 43.6
lon_deg = 1.4

[aircraft]
fuel_kg = 250.0
payload_kg = 204.0
reserve_kg = 30.0

[[waypoints]]
id = "TOW"
type = "TOW"
east_km = 0.0
north_km = 0.0
alt_m = 1500.0

[[waypoints]]
id = "ENU1"
type = "ENU"
east_km = 50.0
north_km = 0.0
alt_m = 3000.0

[[waypoints]]
id = "ENU2"
type = "ENU"
east_km = 50.0
north_km = 50.0
alt_m = 3000.0

[[waypoints]]
id = "EXU1"
type = "EXU"
east_km = 40.0
north_km = 80.0
alt_m = 3000.0

[[waypoints]]
id = "EXU2"
type = "EXU"
east_km = 10.0
north_km = 100.0
alt_m = 3000.0

[[waypoints]]
id = "LW1"
type = "LW"
east_km = -20.0
north_km = 60.0
alt_m = 1500.0

[[waypoints]]
id = "LW2"
type = "LW"
east_km = -25.0
north_km = 40.0
alt_m = 1500.0

[[subsets]]
id = "W_TOW"
nodes = ["TOW"]
disjunctive = true
successors = ["W_ENU"]

[[subsets]]
id = "W_ENU"
nodes = ["ENU1", "ENU2"]
disjunctive = true
successors = ["W_EXU"]

[[subsets]]
id = "W_EXU"
nodes = ["EXU1", "EXU2"]
disjunctive = true
successors = ["W_LW"]

[[subsets]]
id = "W_LW"
nodes = ["LW1", "LW2"]
disjunctive = true
successors = []
"""

RUNWAYS = """
[[runways]]
id = "R1"
east_km = 1.0
north_km = -2.0
elevation_m = 164.0
heading_deg = 150.0
length_m = 1800.0
width_m = 45.0

[[runways]]
id = "R2"
lat_deg = 43.95
lon_deg = 1.1
elevation_m = -12.5
heading_deg = 0.0
length_m = 300.0
"""


def _write(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def _sub(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


def _with_runway(text: str, wp: str, runway: str) -> str:
    """`text` with `runway = "..."` on waypoint `wp`."""
    return _sub(text, f'id = "{wp}"\n', f'id = "{wp}"\nrunway = "{runway}"\n')


def _error(tmp_path: Path, text: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario(_write(tmp_path, text))
    return info.value


def _ground_point(e_m: float, n_m: float) -> tuple[float, float]:
    """The point (deg) at east / north of the origin, on the ground (the sphere's drop), by
    pymap3d (not the loader's frame)."""
    lat, lon, _ = pymap3d.enu2geodetic(e_m, n_m, -(e_m**2 + n_m**2) / (2 * EARTH_RADIUS_M),
                                       43.6, 1.4, 0.0)
    return float(lat), float(lon)


def _angle_diff_deg(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


# --- no [flight], no runways: nothing changes ---------------------------------------------------

def test_without_the_new_tables_a_scenario_has_no_runway(tmp_path):
    sc = load_scenario(ROOT / "nominal.toml")
    assert sc.flight == FlightSpec() and not sc.flight.takeoff and not sc.flight.landing
    assert sc.runways == () and sc.waypoint_runways == ()
    assert all(sc.runway_of(w.id) is None for w in sc.waypoints)


def test_whole_flight_is_nominal_plus_runways():
    ref = load_scenario(ROOT / "nominal.toml")
    sc = load_scenario(ROOT / "whole_flight.toml")
    new = ("flight", "runways", "waypoint_runways")
    skip = ("path", "name", "description", "text", "sources", *new)

    def rest(s):
        return {f.name: getattr(s, f.name) for f in dataclasses.fields(s) if f.name not in skip}
    assert rest(sc) == rest(ref)  # the mission is nominal's: only its two ends are added
    assert sc.flight.takeoff and sc.flight.landing
    tow = sc.runway_of("TOW")
    assert (tow.id, tow.elevation_m, tow.heading_deg, tow.length_m, tow.derived) == (
        "RWY15", 164.0, 90.0, 1800.0, False)
    for lw in ("LW1", "LW2"):
        r = sc.runway_of(lw)
        assert r.derived and r.elevation_m == 150.0 and r.length_m == 1500.0


# --- the file's values --------------------------------------------------------------------------

def test_runways_round_trip(tmp_path):
    text = _with_runway(BASE + RUNWAYS, "TOW", "R1")
    sc = load_scenario(_write(tmp_path, text))
    r1, r2 = sc.runways
    assert (r1.id, r1.elevation_m, r1.heading_deg, r1.length_m, r1.width_m, r1.derived) == (
        "R1", 164.0, 150.0, 1800.0, 45.0, False)
    assert (r2.id, r2.lat_deg, r2.lon_deg, r2.elevation_m, r2.heading_deg, r2.length_m) == (
        "R2", 43.95, 1.1, -12.5, 0.0, 300.0)
    assert r2.width_m == 30.0  # the default
    # a km threshold lands at that ENU position of the mission frame
    assert r1.east_m == pytest.approx(1000.0, abs=1e-6)
    assert r1.north_m == pytest.approx(-2000.0, abs=1e-6)
    # the far end: length_m along the heading (flat over 1.8 km, 2 km from the origin: the frame's
    # north is true north there to 0.001 deg)
    de, dn = r1.end_east_m - r1.east_m, r1.end_north_m - r1.north_m
    assert math.hypot(de, dn) == pytest.approx(1800.0, abs=0.5)
    assert _angle_diff_deg(math.degrees(math.atan2(de, dn)), 150.0) < 0.01
    assert sc.runway_of("TOW") is r1 and sc.runway_of("LW1") is None
    assert sc.waypoint_runways == (("TOW", "R1"),)
    g = guidance_runway(r1)
    assert (g.threshold_lat_deg, g.threshold_lon_deg, g.elevation_m, g.length_m) == (
        r1.lat_deg, r1.lon_deg, 164.0, 1800.0)
    assert g.heading_rad == pytest.approx(150.0 * math.pi / 180.0, rel=1e-15)


def test_several_waypoints_share_a_runway(tmp_path):
    text = BASE + RUNWAYS.replace('lat_deg = 43.95\nlon_deg = 1.1', 'east_km = -22.0\n'
                                  'north_km = 50.0')
    text = _with_runway(_with_runway(text, "LW1", "R2"), "LW2", "R2")
    sc = load_scenario(_write(tmp_path, text))
    assert sc.runway_of("LW1") is sc.runway_of("LW2") is sc.runways[1]


# --- references ---------------------------------------------------------------------------------

def test_a_runway_on_another_waypoint_type_is_refused(tmp_path):
    err = _error(tmp_path, _with_runway(BASE + RUNWAYS, "ENU1", "R1"))
    assert err.key == "waypoints[1].runway"
    assert err.reason == "ENU waypoints have no runway (only a TOW or an LW names one)"


def test_an_unknown_runway_is_refused_with_the_closest_id(tmp_path):
    err = _error(tmp_path, _with_runway(BASE + RUNWAYS, "TOW", "R11"))
    assert err.key == "waypoints[0].runway"
    assert err.reason == "'R11' names no runway (did you mean 'R1'?)"


def test_a_runway_far_from_its_waypoint_is_refused(tmp_path):
    # R1's threshold east of the origin: 29.5 km is accepted, 30.5 km refused (flat distance,
    # the ellipsoid's differs by metres here)
    text = _with_runway(BASE + RUNWAYS, "TOW", "R1")
    load_scenario(_write(tmp_path, _sub(text, "east_km = 1.0\nnorth_km = -2.0",
                                        "east_km = 29.5\nnorth_km = 0.0")))
    err = _error(tmp_path, _sub(text, "east_km = 1.0\nnorth_km = -2.0",
                                "east_km = 30.5\nnorth_km = 0.0"))
    assert err.key == "waypoints[0].runway"
    assert err.reason == "runway 'R1' is 30.5 km from TOW, beyond 30 km"


def test_a_duplicate_or_reserved_runway_id_is_refused(tmp_path):
    err = _error(tmp_path, BASE + RUNWAYS.replace('"R2"', '"R1"'))
    assert (err.key, err.reason) == ("runways[1].id", "duplicate id 'R1'")
    err = _error(tmp_path, BASE + RUNWAYS.replace('"R2"', '"derived:LW1"'))
    assert err.key == "runways[1].id" and "derived runways" in err.reason


# --- bounds, types, ranges, missing and unknown keys --------------------------------------------

@pytest.mark.parametrize(("old", "new", "key", "words"), [
    ("elevation_m = 164.0", "elevation_m = -400.5", "runways[0].elevation_m", "outside -400..4500"),
    ("elevation_m = 164.0", "elevation_m = 4500.5", "runways[0].elevation_m", "outside -400..4500"),
    ("heading_deg = 150.0", "heading_deg = 360.0", "runways[0].heading_deg", "outside [0, 360)"),
    ("heading_deg = 150.0", "heading_deg = -0.5", "runways[0].heading_deg", "outside [0, 360)"),
    ("length_m = 1800.0", "length_m = 299.0", "runways[0].length_m", "outside 300..5000 m"),
    ("length_m = 1800.0", "length_m = -1800.0", "runways[0].length_m", "outside 300..5000 m"),
    ("length_m = 1800.0", "length_m = 5001.0", "runways[0].length_m", "outside 300..5000 m"),
    ("width_m = 45.0", "width_m = 9.5", "runways[0].width_m", "outside 10..100 m"),
    ("width_m = 45.0", "width_m = 101.0", "runways[0].width_m", "outside 10..100 m"),
    ("length_m = 1800.0", "length_m = nan", "runways[0].length_m", "must be finite"),
    ("heading_deg = 150.0", "heading_deg = inf", "runways[0].heading_deg", "must be finite"),
    ("length_m = 1800.0", 'length_m = "1800"', "runways[0].length_m", "expected a number"),
    ("elevation_m = 164.0", "elevation_m = true", "runways[0].elevation_m", "got a boolean"),
    ('id = "R1"', "id = 1", "runways[0].id", "expected a string"),
    ("length_m = 1800.0", "length_m = [1500.0, 2000.0]", "runways[0].length_m",
     "a range [min, max] is not allowed here"),
    ("length_m = 1800.0", "", "runways[0].length_m", "missing"),
    ("heading_deg = 150.0", "", "runways[0].heading_deg", "missing"),
    ("elevation_m = 164.0", "", "runways[0].elevation_m", "missing"),
    ('id = "R1"\n', "", "runways[0].id", "missing"),
    ("east_km = 1.0\nnorth_km = -2.0", "", "runways[0].lat_deg", "missing"),
    ("east_km = 1.0\n", "east_km = 1.0\nlat_deg = 43.6\n", "runways[0].east_km", "not both"),
    ("length_m = 1800.0", "lenght_m = 1800.0", "runways[0].lenght_m",
     "unknown key (did you mean 'length_m'?)"),
])
def test_bad_runway_values_are_refused(tmp_path, old, new, key, words):
    err = _error(tmp_path, BASE + _sub(RUNWAYS, old, new))
    assert err.key == key and words in err.reason, (err.key, err.reason)


def test_runway_bounds_are_inclusive_where_documented(tmp_path):
    text = BASE + RUNWAYS
    for old, new in (("elevation_m = 164.0", "elevation_m = -400.0"),
                     ("elevation_m = 164.0", "elevation_m = 4500.0"),
                     ("heading_deg = 150.0", "heading_deg = 359.99"),
                     ("length_m = 1800.0", "length_m = 5000"), ("width_m = 45.0", "width_m = 10"),
                     ("width_m = 45.0", "width_m = 100.0")):
        load_scenario(_write(tmp_path, _sub(text, old, new)))


@pytest.mark.parametrize(("line", "key", "words"), [
    ("takeoff = 1", "flight.takeoff", "expected a boolean"),
    ('landing = "yes"', "flight.landing", "expected a boolean"),
    ("field_elevation_m = 5000.0", "flight.field_elevation_m", "outside -400..4500 m MSL"),
    ("climb_out_agl_m = 49.0", "flight.climb_out_agl_m", "outside 50..500 m"),
    ("climb_out_agl_m = 501.0", "flight.climb_out_agl_m", "outside 50..500 m"),
    ("pattern_agl_m = 149.0", "flight.pattern_agl_m", "outside 150..1000 m"),
    ("pattern_agl_m = 1001.0", "flight.pattern_agl_m", "outside 150..1000 m"),
    ("glide_path_deg = 2.4", "flight.glide_path_deg", "outside 2.5..5 deg"),
    ("glide_path_deg = 5.1", "flight.glide_path_deg", "outside 2.5..5 deg"),
    ("crosswind_limit_kt = -1.0", "flight.crosswind_limit_kt", "outside 0..40 kt"),
    ("crosswind_limit_kt = 41.0", "flight.crosswind_limit_kt", "outside 0..40 kt"),
    ("crosswind_limit_kt = nan", "flight.crosswind_limit_kt", "must be finite"),
    ("crosswind_limit_kt = [10.0, 20.0]", "flight.crosswind_limit_kt",
     "a range [min, max] is not allowed here"),
    ("glide_path_deg = [3.0, 4.0]", "flight.glide_path_deg",
     "a range [min, max] is not allowed here"),
    ("take_off = true", "flight.take_off", "unknown key (did you mean 'takeoff'?)"),
])
def test_bad_flight_values_are_refused(tmp_path, line, key, words):
    err = _error(tmp_path, BASE + f"\n[flight]\n{line}\n")
    assert err.key == key and words in err.reason, (err.key, err.reason)


def test_flight_values_are_read_in_si(tmp_path):
    sc = load_scenario(_write(tmp_path, BASE + "\n[flight]\nclimb_out_agl_m = 200\n"
                              "pattern_agl_m = 400.0\nglide_path_deg = 4.5\n"
                              "crosswind_limit_kt = 20.0\nfield_elevation_m = 12.0\n"))
    f = sc.flight
    assert (f.takeoff, f.landing, f.climb_out_agl_m, f.pattern_agl_m, f.glide_path_deg,
            f.field_elevation_m) == (False, False, 200.0, 400.0, 4.5, 12.0)
    assert f.crosswind_limit_mps == pytest.approx(20.0 * 1852.0 / 3600.0, rel=1e-12)
    assert FlightSpec().crosswind_limit_mps == pytest.approx(15.0 * 1852.0 / 3600.0, rel=1e-12)
    assert sc.runways == ()  # both off: nothing derived


# --- derived runways ----------------------------------------------------------------------------

def test_a_derived_take_off_runway_points_at_the_first_legs_centroid(tmp_path):
    sc = load_scenario(_write(tmp_path, BASE + "\n[flight]\ntakeoff = true\n"
                              "field_elevation_m = 120.0\n"))
    r = sc.runway_of("TOW")
    assert r.derived and r.id == "derived:TOW"
    assert (r.elevation_m, r.length_m, r.width_m) == (120.0, 1500.0, 30.0)
    assert (r.east_m, r.north_m) == pytest.approx((0.0, 0.0), abs=1e-6)
    # at the origin, the frame's north is true north: the bearing to the centroid (50, 25) km is
    # atan2(50, 25) (a normal section and the geodesic differ by far less than 0.001 deg)
    assert _angle_diff_deg(r.heading_deg, math.degrees(math.atan2(50.0, 25.0))) < 1e-3
    assert sc.runway_of("LW1") is None and sc.runway_of("LW2") is None  # landing off


def test_a_derived_landing_runway_is_aligned_with_the_last_leg(tmp_path):
    sc = load_scenario(_write(tmp_path, BASE + "\n[flight]\nlanding = true\n"))
    assert sc.runway_of("TOW") is None  # take-off off
    c_lat, c_lon = _ground_point(25e3, 90e3)  # the EXUs' centroid
    for wp, (e_km, n_km) in (("LW1", (-20.0, 60.0)), ("LW2", (-25.0, 40.0))):
        r = sc.runway_of(wp)
        assert r.derived and r.id == f"derived:{wp}" and r.elevation_m == 0.0
        lat, lon = _ground_point(1e3 * e_km, 1e3 * n_km)
        assert (r.lat_deg, r.lon_deg) == pytest.approx((lat, lon), abs=1e-6)
        # reference: the azimuth at the LW towards the centroid (pymap3d's AER), reversed:
        # the direction of travel at the LW when coming from the centroid
        az = float(pymap3d.geodetic2aer(c_lat, c_lon, 0.0, lat, lon, 0.0)[0])
        want = (az + 180.0) % 360.0
        assert _angle_diff_deg(r.heading_deg, want) < 0.005, (wp, r.heading_deg, want)
        # the frame's grid bearing differs by the meridians' convergence (~0.17 deg here): the
        # heading is the true one at the threshold, not the grid's
        grid = math.degrees(math.atan2(e_km - 25.0, n_km - 90.0)) % 360.0
        assert 0.1 < _angle_diff_deg(r.heading_deg, grid) < 0.3
    # on the nominal mission, from the EXUs (east) to LW1 (north-west of them): heading west
    nominal = load_scenario(ROOT / "whole_flight.toml")
    assert 250.0 < nominal.runway_of("LW1").heading_deg < 300.0


def test_a_named_runway_wins_over_a_derived_one(tmp_path):
    text = _with_runway(BASE + RUNWAYS, "TOW", "R1") + "\n[flight]\ntakeoff = true\n" \
        "landing = true\n"
    sc = load_scenario(_write(tmp_path, text))
    assert sc.runway_of("TOW").id == "R1"
    assert [r.id for r in sc.runways] == ["R1", "R2", "derived:LW1", "derived:LW2"]
    assert [r.derived for r in sc.runways] == [False, False, True, True]


def test_a_runway_that_cannot_be_derived_is_refused(tmp_path):
    text = _sub(BASE, 'successors = ["W_ENU"]', "successors = []")
    err = _error(tmp_path, text + "\n[flight]\ntakeoff = true\n")
    assert err.key == "waypoints[0]"
    assert err.reason == ("no runway, and none can be derived: the successors of subset "
                          "'W_TOW' hold no waypoint (give `runway`)")
    # the centroid of the next waypoints on the TOW itself: no bearing
    text = _sub(_sub(BASE, "east_km = 50.0\nnorth_km = 0.0", "east_km = 0.0\nnorth_km = 30.0"),
                "east_km = 50.0\nnorth_km = 50.0", "east_km = 0.0\nnorth_km = -30.0")
    err = _error(tmp_path, text + "\n[flight]\ntakeoff = true\n")
    assert err.key == "waypoints[0]" and "is at TOW itself" in err.reason
    load_scenario(_write(tmp_path, text))  # without take-off, nothing is derived


# --- height cross-checks -------------------------------------------------------------------------

def test_waypoints_must_clear_the_highest_runway_in_use(tmp_path):
    text = _with_runway(BASE + RUNWAYS, "TOW", "R1")
    high = _sub(text, "elevation_m = 164.0", "elevation_m = 1360.0")  # + 150 = 1,510 m
    load_scenario(_write(tmp_path, high))  # [flight] off: not checked
    err = _error(tmp_path, high + "\n[flight]\ntakeoff = true\n")
    assert err.key == "waypoints[0].alt_m"
    assert err.reason == ("1500 m is below 1510 m: [flight] climb_out_agl_m 150 m above the "
                          "highest runway in use, 'R1' of TOW (1360 m)")
    load_scenario(_write(tmp_path, _sub(high, "1360.0", "1350.0") + "\n[flight]\n"
                         "takeoff = true\n"))  # exactly 150 m below the lowest waypoint
    # landing only: the TOW's runway is not in use
    load_scenario(_write(tmp_path, high + "\n[flight]\nlanding = true\n"))


def test_an_event_waypoint_must_clear_it_too(tmp_path):
    event = ('\n[[events]]\nid = "O3"\ntype = "objective"\nat_s = 100.0\nprofit = 1000.0\n'
             'entry = [{ id = "ENO31", east_km = 60.0, north_km = 30.0, alt_m = 1000.0 }]\n'
             'exit = [{ id = "EXO31", east_km = 70.0, north_km = 30.0, alt_m = 3000.0 }]\n'
             'reachable_from = ["W_ENU"]\nleads_to = ["W_EXU"]\n')
    text = _with_runway(BASE + RUNWAYS, "TOW", "R1") + event
    text = _sub(text, "elevation_m = 164.0", "elevation_m = 900.0")
    load_scenario(_write(tmp_path, text))
    err = _error(tmp_path, text + "\n[flight]\ntakeoff = true\n")
    assert err.key == "events[0].entry[0].alt_m" and "below 1050 m" in err.reason


def test_a_landing_waypoint_must_be_a_circuit_above_its_runway(tmp_path):
    text = BASE + "\n[flight]\nlanding = true\nfield_elevation_m = 1250.0\n"
    err = _error(tmp_path, text)  # 1,500 m is below 1,250 + 300
    assert err.key == "waypoints[5].alt_m"
    assert err.reason.startswith("1500 m is below 1550 m: [flight] pattern_agl_m 300 m above "
                                 "its runway 'derived:LW1' (1250 m)")
    load_scenario(_write(tmp_path, _sub(text, "1250.0", "1200.0")))
    load_scenario(_write(tmp_path, _sub(text, "landing = true", "takeoff = true")))


# --- extends -------------------------------------------------------------------------------------

def test_extends_merges_flight_by_key_and_runways_by_id(tmp_path):
    base = _write(tmp_path, _with_runway(BASE + RUNWAYS, "TOW", "R1")
                  + "\n[flight]\ntakeoff = true\nglide_path_deg = 4.0\n", "base.toml")
    child = _write(tmp_path, 'extends = "base.toml"\nname = "child"\n\n[flight]\n'
                   'landing = true\n\n[[runways]]\nid = "R1"\neast_km = 0.5\nnorth_km = 0.5\n'
                   'elevation_m = 200.0\nheading_deg = 90.0\nlength_m = 2000.0\n\n'
                   '[[runways]]\nid = "R3"\nlat_deg = 43.0\nlon_deg = 1.0\nelevation_m = 0.0\n'
                   'heading_deg = 10.0\nlength_m = 900.0\n', "child.toml")
    sc = load_scenario(child)
    assert (sc.flight.takeoff, sc.flight.landing, sc.flight.glide_path_deg) == (True, True, 4.0)
    assert [r.id for r in sc.runways] == ["R1", "R2", "R3", "derived:LW1", "derived:LW2"]
    r1 = sc.runways[0]
    assert (r1.elevation_m, r1.heading_deg, r1.length_m, r1.width_m) == (200.0, 90.0, 2000.0,
                                                                         30.0)  # whole entry
    # a defect the base wrote names the base; one the child wrote names the child
    bad = _write(tmp_path, child.read_text().replace("length_m = 900.0", "length_m = 9.0"),
                 "child.toml")
    with pytest.raises(ScenarioError) as info:
        load_scenario(bad)
    assert (info.value.path, info.value.key) == (str(bad), "runways[1].length_m")
    base.write_text(base.read_text().replace("glide_path_deg = 4.0", "glide_path_deg = 9.0"))
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert (info.value.path, info.value.key) == (str(base), "flight.glide_path_deg")


# --- through the command line --------------------------------------------------------------------

HOSTILE = [("length_m = 1800.0", "length_m = nan"), ("length_m = 1800.0", "length_m = -5.0"),
           ("heading_deg = 150.0", 'heading_deg = "south"'), ("elevation_m = 164.0", ""),
           ("width_m = 45.0", "width_m = [20, 40]")]


def test_hostile_values_exit_2_with_one_line(tmp_path):
    for i, (old, new) in enumerate(HOSTILE):
        path = _write(tmp_path, BASE + _sub(RUNWAYS, old, new), f"h{i}.toml")
        err, out = io.StringIO(), io.StringIO()
        with redirect_stderr(err), redirect_stdout(out):
            code = main(["plan", str(path)])
        lines = err.getvalue().strip().splitlines()
        assert code == 2 and len(lines) == 1, err.getvalue()
        assert lines[0].startswith(f"bench plan: error: {path}: runways[0].")
        assert "Traceback" not in err.getvalue()
    # once in its own process: the exit code and the line as a user sees them
    path = tmp_path / "h0.toml"
    proc = subprocess.run([sys.executable, "-m", "bench", "plan", str(path)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip() == f"bench plan: error: {path}: runways[0].length_m: must be finite"


# --- a small fuzz of the new keys ----------------------------------------------------------------

_VALUES = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6),
                    st.booleans(), st.text(max_size=8),
                    st.lists(st.floats(-1e4, 1e4), max_size=3), st.none())
_RUNWAY_KEYS = ("id", "east_km", "north_km", "lat_deg", "elevation_m", "heading_deg",
                "length_m", "width_m", "lenght_m")
_FLIGHT_KEYS = ("takeoff", "landing", "field_elevation_m", "climb_out_agl_m", "pattern_agl_m",
                "glide_path_deg", "crosswind_limit_kt", "crosswind_kt")


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) \
            else repr(v)
    if isinstance(v, str):
        return '"' + "".join(c if c.isalnum() else "_" for c in v) + '"'
    if isinstance(v, list):
        return "[" + ", ".join(repr(x) for x in v) + "]"
    return repr(v)


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(runway=st.dictionaries(st.sampled_from(_RUNWAY_KEYS), _VALUES, max_size=4),
       flight=st.dictionaries(st.sampled_from(_FLIGHT_KEYS), _VALUES, max_size=3),
       ref=st.sampled_from(["", "R1", "R2", "derived:TOW", "X"]))
def test_random_runway_and_flight_values_load_or_name_the_key(tmp_path, runway, flight, ref):
    # each drawn key replaces (None: deletes) R1's or [flight]'s; the TOW may name a runway
    lines = RUNWAYS.split("\n")
    for key, value in runway.items():
        lines = [ln for ln in lines if not ln.startswith(f"{key} =")]
        if value is not None:
            lines.insert(3, f"{key} = {_toml_value(value)}")
    text = BASE + "\n".join(lines) + "\n[flight]\n" + "".join(
        f"{k} = {_toml_value(v)}\n" for k, v in flight.items() if v is not None)
    if ref:
        text = _with_runway(text, "TOW", ref)
    path = _write(tmp_path, text)
    try:
        load_scenario(path)
    except ScenarioError as exc:
        assert exc.path == str(path) and "\n" not in str(exc)
        assert exc.key.split(".")[0].split("[")[0] in ("runways", "flight", "waypoints"), exc
