"""Approach geometry: the FAF, the pattern, the straight-in and the descending orbit, against
trigonometry and hand-placed points; every plan flyable by guidance's own check."""

from __future__ import annotations

import itertools
import math

import pymap3d
import pytest

from guidance.approach import DESCENT_LEG_FRACTION, ApproachSettings, plan_approach
from guidance.flight_plan import check_flyable
from guidance.guide import fly_by_bank_rad
from guidance.path import path_leg_lengths_m
from guidance.runway import Runway
from planner.flight_path import turn_radius_m

TAS_MPS = 36.0
#: landing east from a threshold at 45 N 7 E, 250 m
EAST = Runway(45.0, 7.0, 250.0, math.pi / 2, 1500.0)


def _at(along_m: float, xtrack_m: float) -> tuple[float, float]:
    """Geodetic point of a runway position of EAST: east = along, north = -xtrack (pymap3d,
    independent of guidance.frames)."""
    lat, lon, _ = pymap3d.enu2geodetic(along_m, -xtrack_m, 0.0, 45.0, 7.0, 250.0)
    return float(lat), float(lon)


def test_runway_positions_and_touchdown_zone():
    lat, lon = _at(400.0, 12.0)
    along, xtrack = EAST.along_xtrack_m(lat, lon)
    assert along == pytest.approx(400.0, abs=0.01) and xtrack == pytest.approx(12.0, abs=0.01)
    assert EAST.geodetic_of(400.0, 12.0)[:2] == pytest.approx((lat, lon), abs=1e-9)
    assert EAST.touchdown_zone_m() == (150.0, 500.0)  # the first third of 1,500 m
    assert Runway(0.0, 0.0, 0.0, 0.0, 3000.0).touchdown_zone_m() == (150.0, 914.4)  # 3,000 ft
    assert EAST.on_runway(1499.0, 14.9) and not EAST.on_runway(1501.0, 0.0)
    assert not EAST.on_runway(-1.0, 0.0) and not EAST.on_runway(700.0, 15.1)
    with pytest.raises(ValueError, match="length_m"):
        Runway(0.0, 0.0, 0.0, 0.0, -10.0)


def test_approach_and_landing_share_the_glide_path_by_default():
    from guidance.landing import LandingSettings

    landing = LandingSettings(vref_mps=34.0)
    approach = ApproachSettings()
    assert approach.glide_path_rad == landing.glide_path_rad
    assert approach.aim_point_m == landing.aim_point_m


def test_faf_distance_is_pattern_height_over_tan_of_the_glide_path():
    for height, deg in ((300.0, 3.0), (200.0, 5.0), (450.0, 4.0)):
        st = ApproachSettings(pattern_height_m=height, glide_path_rad=math.radians(deg))
        assert st.aim_point_m - st.faf_along_m == pytest.approx(height / math.tan(
            math.radians(deg)))
    assert ApproachSettings().faf_along_m == pytest.approx(200.0 - 5724.3, abs=0.1)


def _names_points(approach):
    return [w.name for w in approach.plan.waypoints], approach.points_along_xtrack_m


def test_left_pattern_from_abeam_the_field():
    lat, lon = _at(500.0, -3000.0)  # left of the runway, at pattern height
    a = plan_approach(EAST, lat, lon, 250.0 + 300.0, tas_mps=TAS_MPS)
    names, pts = _names_points(a)
    assert a.kind == "pattern" and a.orbit_sides == 0
    assert names == ["ARR", "DS", "DE", "FI", "FAF"]
    faf = 200.0 - 300.0 / math.tan(math.radians(3.0))
    expected = [(1500.0, -1500.0), (faf - 1500.0, -1500.0), (faf - 1500.0, 0.0), (faf, 0.0)]
    for p, q in zip(pts[1:], expected, strict=True):
        assert p == pytest.approx(q)
    assert all(w.alt_m == pytest.approx(550.0) for w in a.plan.waypoints)
    # the final leg flies the runway heading (east); downwind the opposite way
    faf_wp, fi_wp, ds_wp, de_wp = (a.plan.waypoints[i] for i in (4, 3, 1, 2))
    e, n, _ = pymap3d.geodetic2enu(faf_wp.lat_deg, faf_wp.lon_deg, 0.0, fi_wp.lat_deg,
                                   fi_wp.lon_deg, 0.0)
    # east at the threshold; seen in FI's own frame 7 km west, less the meridian convergence
    # (7 km x tan(45 deg) / R_earth = 0.06 deg)
    assert math.atan2(e, n) == pytest.approx(math.pi / 2, abs=2e-3)
    e, n, _ = pymap3d.geodetic2enu(de_wp.lat_deg, de_wp.lon_deg, 0.0, ds_wp.lat_deg,
                                   ds_wp.lon_deg, 0.0)
    assert math.atan2(e, n) == pytest.approx(-math.pi / 2, abs=2e-3)
    right = plan_approach(EAST, lat, lon, 550.0, tas_mps=TAS_MPS,
                          settings=ApproachSettings(traffic="right"))
    assert right.points_along_xtrack_m[1] == pytest.approx((1500.0, 1500.0))


def test_straight_in_when_aligned_and_low_enough():
    st = ApproachSettings()
    fi = st.faf_along_m - st.final_straight_m
    lat, lon = _at(fi - 4000.0, 800.0)  # 11 deg off the centreline seen from FI
    a = plan_approach(EAST, lat, lon, 250.0 + 380.0, tas_mps=TAS_MPS)
    assert a.kind == "straight_in" and [w.name for w in a.plan.waypoints] == ["ARR", "FI",
                                                                                 "FAF"]
    # the descent that fits: 80 % of the leg's duration at 2.5 m/s in calm air
    drop = DESCENT_LEG_FRACTION * 2.5 * math.hypot(4000.0, 800.0) / TAS_MPS
    assert a.plan.waypoints[1].alt_m == pytest.approx(max(550.0, 630.0 - drop), abs=0.1)
    # the same point too high for that descent, or out of the sector: the pattern
    assert plan_approach(EAST, lat, lon, 550.0 + drop + 5.0, tas_mps=TAS_MPS).kind == "pattern"
    lat2, lon2 = _at(fi - 4000.0, 3000.0)  # 37 deg off
    assert plan_approach(EAST, lat2, lon2, 550.0, tas_mps=TAS_MPS).kind == "pattern"


def test_a_high_arrival_orbits_down_to_pattern_height():
    lat, lon = _at(1500.0, -1500.0 - 4000.0)  # 4 km beyond DS, 800 m above the field
    a = plan_approach(EAST, lat, lon, 250.0 + 800.0, tas_mps=TAS_MPS)
    side_drop = DESCENT_LEG_FRACTION * 2.5 * 1500.0 / TAS_MPS
    arrival_drop_max = DESCENT_LEG_FRACTION * 2.5 * math.hypot(4000.0, 1500.0) / TAS_MPS
    # fewest sides: the arrival leg (at most its diagonal to the far corner) and n sides
    # lose the 500 m to pattern height
    n = a.orbit_sides
    assert n >= math.ceil((500.0 - arrival_drop_max) / side_drop)
    names, pts = _names_points(a)
    assert names[n + 1:] == ["DS", "DE", "FI", "FAF"] and names[1].startswith("ORB")
    # the orbit's corners lie on the square between the downwind line and the centreline,
    # over the runway's far end, flown in the traffic direction (left turns) to DS
    corners = [(1500.0, -1500.0), (0.0, -1500.0), (0.0, 0.0), (1500.0, 0.0)]
    for k, p in enumerate(pts[1:n + 2]):
        assert p == pytest.approx(corners[(k - n) % 4])
    alts = [w.alt_m for w in a.plan.waypoints]
    assert alts[n + 1] == pytest.approx(550.0)  # at pattern height by DS
    assert alts[n] > 550.0  # and not before: no side more than the descent needs
    assert all(b <= a_ for a_, b in itertools.pairwise(alts))  # only down


def _ground_speeds(plan, wind_en: tuple[float, float]) -> list[float]:
    """Ground speed of each leg at TAS_MPS in the wind: the wind triangle on the leg's
    course (pymap3d's ENU at the leg's start)."""
    out = []
    for a, b in itertools.pairwise(plan.waypoints):
        e, n, _ = pymap3d.geodetic2enu(b.lat_deg, b.lon_deg, 0.0, a.lat_deg, a.lon_deg, 0.0)
        ue, un = e / math.hypot(e, n), n / math.hypot(e, n)
        along, cross = wind_en[0] * ue + wind_en[1] * un, wind_en[0] * un - wind_en[1] * ue
        out.append(along + math.sqrt(TAS_MPS**2 - cross**2))
    return out


class _Band:
    """An envelope for `check_flyable`: the performance table's band at sea level and 850 kg
    (31.9-52.8 m/s), a 3 m/s climb: the descents are what is checked here."""

    def tas_limits_mps(self, alt_m: float, mass_kg: float) -> tuple[float, float]:
        return 31.9, 52.8

    def max_climb_rate_mps(self, tas_mps: float, alt_m: float, mass_kg: float) -> float:
        return 3.0


def test_every_plan_is_flyable_by_guidance_check():
    table = _Band()
    for along, xtrack, height in ((-12000.0, 500.0, 350.0), (500.0, -3000.0, 300.0),
                                  (3000.0, 4000.0, 1000.0), (-2000.0, 6000.0, 700.0)):
        lat, lon = _at(along, xtrack)
        for wind in ((0.0, 0.0), (-6.0, 4.0)):
            a = plan_approach(EAST, lat, lon, 250.0 + height, tas_mps=TAS_MPS, wind_en_mps=wind)
            radius = turn_radius_m(TAS_MPS + math.hypot(*wind), fly_by_bank_rad())
            assert a.turn_radius_m == pytest.approx(radius)
            check_flyable(a.plan, table, mass_kg=850.0,
                          leg_lengths_m=path_leg_lengths_m(a.plan, a.turn_radius_m),
                          ground_speeds_mps=_ground_speeds(a.plan, wind))


def test_geometry_errors_name_the_field():
    lat, lon = _at(-9000.0, 0.0)
    with pytest.raises(ValueError, match="downwind_offset_m 500 m is shorter than two turn"):
        plan_approach(EAST, lat, lon, 550.0, tas_mps=TAS_MPS,
                      settings=ApproachSettings(downwind_offset_m=500.0))
    with pytest.raises(ValueError, match="traffic"):
        ApproachSettings(traffic="up")
    with pytest.raises(ValueError, match="glide_path_rad"):
        ApproachSettings(glide_path_rad=math.radians(12.0))


def test_an_arrival_at_an_orbit_corner_enters_the_orbit_a_side_earlier():
    # an LW at its runway's threshold is a corner of the descending orbit (the square between
    # the downwind line and the centreline over the far end): no leg may start and end there
    runway = Runway(0.5, 0.2, 0.0, math.radians(70.0), 1500.0)
    for height in range(600, 1500, 37):  # every count of orbit sides
        lat, lon, alt = runway.geodetic_of(0.0, 0.0, float(height))
        approach = plan_approach(runway, lat, lon, alt, tas_mps=36.0,
                                 settings=ApproachSettings(downwind_offset_m=1500.0))
        pts = approach.points_along_xtrack_m
        gaps = [math.dist(a, b) for a, b in itertools.pairwise(pts)]
        assert min(gaps) > 2 * approach.turn_radius_m
