"""Glide reach against closed forms and brute force: the calm-air range of a parabolic polar,
the speed-to-fly in head, tail and crosswind against an exhaustive speed search, the turn's
geometry against the shared start-turn construction and its height against the polar at bank,
the turn's drift in wind against a kinematic integration, whole plans re-flown by an independent
kinematic evaluator (hypothesis), the JSBSim polar's range against aircraft.glide's own
integration, and the ordering and the out-of-reach answer."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.flight_path import G0_MPS2, start_turn
from planner.glide import (
    GlideModel,
    GlideSettings,
    GlideStart,
    GlideStatus,
    LandingField,
    glide_reach,
)


@dataclass(frozen=True)
class ParabolicPolar:
    """sink = A V^3 + B / V (a parabolic drag polar at fixed density, small flight-path
    angle): best ratio V/sink = 1 / (2 sqrt(A B)) at V* = (B / A)^(1/4); at load factor n the
    same speed sinks A V^3 + B n^2 / V. No change with altitude or mass."""

    a: float = 3.256e-5  # E = 15 at V* = 32 m/s: A B = 1/900, B/A = 32^4
    b: float = 34.13
    v_min: float = 22.0
    v_max: float = 70.0

    @property
    def v_star(self) -> float:
        return (self.b / self.a) ** 0.25

    @property
    def ratio_max(self) -> float:
        """Largest horizontal-over-vertical speed: sqrt(E^2 - 1), E = V/sink at V*."""
        e = 1.0 / (2.0 * math.sqrt(self.a * self.b))
        return math.sqrt(e * e - 1.0)

    def sink(self, v: np.ndarray | float, n: float = 1.0) -> np.ndarray | float:
        return self.a * v**3 + self.b * n * n / v

    def min_tas_mps(self, mass_kg: float, alt_m: float) -> float:
        return self.v_min

    def max_tas_mps(self, mass_kg: float, alt_m: float) -> float:
        return self.v_max

    def sinks_mps(self, tas_mps: np.ndarray, mass_kg: float, alt_m: float) -> np.ndarray:
        v = np.asarray(tas_mps, dtype=float)
        return np.where((v >= self.v_min - 1e-9) & (v <= self.v_max + 1e-9), self.sink(v), np.nan)


POLAR = ParabolicPolar()
FINE = GlideSettings(band_m=50.0, speeds=241)


def test_the_reference_polar_is_a_glide_model():
    assert isinstance(POLAR, GlideModel)
    assert 1.0 / (2.0 * math.sqrt(POLAR.a * POLAR.b)) == pytest.approx(15.0, abs=0.01)
    assert POLAR.v_star == pytest.approx(32.0, abs=0.01)  # inside the speed band


def _start(heading_deg: float = 0.0, tas: float | None = None, alt: float = 3000.0
           ) -> GlideStart:
    return GlideStart(0.0, 0.0, alt, 850.0, math.radians(heading_deg),
                      POLAR.v_star if tas is None else tas)


def test_calm_air_range_is_height_times_glide_ratio():
    """Straight ahead, no turn, at V*: arrival = h0 - d / E', reach = (h0 - h_app) E'."""
    fld = LandingField("N", 0.0, 20000.0, 400.0, 300.0)
    opt = glide_reach(_start(), (0.0, 0.0), [fld], POLAR, FINE).best
    e = POLAR.ratio_max
    assert opt.turn.direction == 0 and opt.turn.height_loss_m == 0.0
    assert opt.arrival_alt_m == pytest.approx(3000.0 - 20000.0 / e, abs=0.5)
    assert opt.margin_m == pytest.approx(3000.0 - 20000.0 / e - 700.0, abs=0.5)
    assert opt.status is GlideStatus.REACHABLE
    assert opt.tas_mps == pytest.approx(POLAR.v_star, abs=0.05)
    assert opt.reach_m == pytest.approx(20000.0)  # capped at the field
    far = LandingField("far", 0.0, 60000.0, 400.0, 300.0)
    out = glide_reach(_start(), (0.0, 0.0), [far], POLAR, FINE).best
    assert out.status is GlideStatus.OUT_OF_REACH
    assert out.reach_m == pytest.approx((3000.0 - 700.0) * e, rel=1e-4)
    assert out.ground_reach_m == pytest.approx((3000.0 - 400.0) * e, rel=1e-4)
    assert out.reach_en == pytest.approx((0.0, out.reach_m), abs=1e-6)
    assert out.margin_m == pytest.approx(3000.0 - 60000.0 / e - 700.0, abs=0.5)
    assert out.time_to_field_s == pytest.approx(60000.0 / e / POLAR.sink(POLAR.v_star), rel=1e-3)
    # faster than V* at the start: the speed's energy (V0^2 - V*^2) / 2g is height
    fast = glide_reach(_start(tas=POLAR.v_star + 12.0), (0.0, 0.0), [fld], POLAR, FINE).best
    gain = ((POLAR.v_star + 12.0) ** 2 - POLAR.v_star**2) / (2.0 * G0_MPS2)
    assert fast.arrival_alt_m - opt.arrival_alt_m == pytest.approx(gain, abs=0.5)


def _brute_force(along: float, cross: float) -> tuple[float, float]:
    """(TAS, ground distance per metre of height) maximising it over 200,001 speeds."""
    v = np.linspace(POLAR.v_min, POLAR.v_max, 200001)
    s = POLAR.sink(v)
    vh2 = v**2 - s**2 - cross**2
    r = np.where(vh2 > 0, (np.sqrt(np.maximum(vh2, 0.0)) + along) / s, -np.inf)
    k = int(np.argmax(r))
    return float(v[k]), float(r[k])


@pytest.mark.parametrize(("wind_en", "label"), [
    ((0.0, 8.0), "tailwind 8"), ((0.0, -10.0), "headwind 10"), ((0.0, -16.0), "headwind 16"),
    ((8.0, -5.0), "cross 8 head 5"), ((-12.0, 0.0), "crosswind 12"),
])
def test_speed_to_fly_against_a_brute_force_search(wind_en, label):
    fld = LandingField("N", 0.0, 15000.0, 0.0, 300.0)
    v_ref, r_ref = _brute_force(wind_en[1], wind_en[0])
    # heading already crabbed into the crosswind for the track north: no turn
    crab = math.asin(-wind_en[0] / math.sqrt(v_ref**2 - float(POLAR.sink(v_ref)) ** 2))
    opt = glide_reach(_start(heading_deg=math.degrees(crab)), wind_en, [fld], POLAR, FINE).best
    assert opt.turn.change_rad < 1e-3
    assert opt.tas_mps == pytest.approx(v_ref, abs=0.05), label
    assert opt.ground_speed_mps == pytest.approx(r_ref * float(POLAR.sink(v_ref)), abs=0.02)
    # the arrival height is the distance over that ratio (energy from V* to the speed-to-fly)
    energy = (POLAR.v_star**2 - v_ref**2) / (2.0 * G0_MPS2)
    assert opt.arrival_alt_m == pytest.approx(3000.0 + energy - 15000.0 / r_ref, abs=0.5)
    if wind_en[1] < 0:
        assert v_ref > POLAR.v_star + 1.0  # faster into the wind
    if wind_en == (0.0, 8.0):
        assert v_ref < POLAR.v_star - 1.0  # slower downwind


@pytest.mark.parametrize("bank_deg", [15.0, 30.0])
def test_calm_turn_is_the_start_turn_circle_and_costs_the_polar_at_bank(bank_deg):
    """Heading east, the field to the south-west: a right turn of R = V^2/(g tan phi) until the
    track points at it, as planner.flight_path.start_turn draws it; its height is the
    parabolic polar at load factor n, A V^3 + B n^2 / V, over the turn's time theta V/(g tan)."""
    phi = math.radians(bank_deg)
    settings = GlideSettings(band_m=50.0, speeds=241, turn_bank_rad=phi)
    fld = LandingField("SW", -9000.0, -12000.0, 0.0, 300.0)
    opt = glide_reach(_start(heading_deg=90.0), (0.0, 0.0), [fld], POLAR, settings).best
    turn = opt.turn
    # V_min sqrt(n) is below V*: the turn is flown at V* (as the planner's speed grid finds it)
    assert turn.tas_mps == pytest.approx(POLAR.v_star, abs=0.05)
    v = turn.tas_mps
    radius = v * v / (G0_MPS2 * math.tan(phi))
    ref = start_turn(math.radians(90.0), (fld.east_m, fld.north_m), radius)
    assert turn.direction == 1 and ref.arc is not None and ref.arc.direction == 1
    assert turn.radius_m == pytest.approx(radius, rel=1e-9)
    assert turn.change_rad == pytest.approx(ref.arc.sweep_rad, abs=1e-6)
    assert turn.exit_en == pytest.approx(ref.exit_en, abs=0.01)
    assert opt.distance_m == pytest.approx(ref.straight_m, abs=0.01)
    n = 1.0 / math.cos(phi)
    t = ref.arc.sweep_rad * v / (G0_MPS2 * math.tan(phi))
    loss = float(POLAR.sink(v, n)) * t
    assert turn.time_s == pytest.approx(t, rel=1e-6)
    assert turn.height_loss_m == pytest.approx(loss, rel=0.003)  # speed-grid interpolation
    assert opt.arrival_alt_m == pytest.approx(3000.0 - loss - ref.straight_m / POLAR.ratio_max,
                                              abs=1.0)
    assert loss > 30.0  # a turn of ~150 deg costs tens of metres here


def test_a_steep_turn_is_flown_faster_to_keep_the_stall_margin():
    slow = ParabolicPolar(v_min=31.0)  # V* = 32: at 40 deg, V_min sqrt(n) ~ 35.4 > V*
    phi = math.radians(40.0)
    fld = LandingField("W", -15000.0, -100.0, 0.0, 300.0)
    opt = glide_reach(_start(heading_deg=90.0), (0.0, 0.0), [fld], slow,
                      GlideSettings(turn_bank_rad=phi)).best
    n = 1.0 / math.cos(phi)
    v = 31.0 * math.sqrt(n)
    assert opt.turn.tas_mps == pytest.approx(v, rel=1e-9)
    assert opt.turn.sink_mps == pytest.approx(float(slow.sink(v, n)), rel=0.003)


def _fly_turn(heading: float, direction: int, v: float, phi: float, wind: tuple[float, float],
              target: tuple[float, float], dt: float = 0.001) -> tuple[float, float, float]:
    """Constant-bank turn in the air mass, drifting with the wind, until the ground track points
    at `target`: (east, north, time) by explicit integration."""
    omega = G0_MPS2 * math.tan(phi) / v
    e = n = t = 0.0
    psi = heading
    while True:
        ve, vn = v * math.sin(psi) + wind[0], v * math.cos(psi) + wind[1]
        aim = direction * math.remainder(math.atan2(target[0] - e, target[1] - n)
                                         - math.atan2(ve, vn), 2.0 * math.pi)
        if -0.2 < aim <= 0.0:
            return e, n, t
        e, n, t = e + ve * dt, n + vn * dt, t + dt
        psi += direction * omega * dt


def test_turn_in_wind_ends_where_a_kinematic_integration_does():
    wind = (6.0, -7.0)
    fld = LandingField("NW", -8000.0, 14000.0, 0.0, 300.0)
    opt = glide_reach(_start(heading_deg=135.0), wind, [fld], POLAR, FINE).best
    turn = opt.turn
    e, n, t = _fly_turn(math.radians(135.0), turn.direction, turn.tas_mps, turn.bank_rad, wind,
                        (fld.east_m, fld.north_m))
    assert turn.exit_en == pytest.approx((e, n), abs=0.5)
    assert turn.time_s == pytest.approx(t, abs=0.02)
    assert 0.0 < turn.change_rad < math.pi  # the short way round


def test_jsbsim_polar_range_is_aircraft_glides_own_integration():
    """The feathered JSBSim polar, straight into a track with the wind along it: the reach down
    to the approach height is aircraft.glide.GlidePolar.glide_range_m's (an independent
    integration of the same table)."""
    from aircraft.glide import GlidePolar

    polar = GlidePolar(propeller="feathered")
    assert isinstance(polar, GlideModel)
    mass, h0 = 850.0, 3000.0
    v0, _ = polar.best_glide(mass, h0)
    for along in (0.0, 8.0, -10.0):
        start = GlideStart(0.0, 0.0, h0, mass, 0.0, v0)
        far = LandingField("far", 0.0, 90000.0, 200.0, 300.0)
        opt = glide_reach(start, (0.0, along), [far], polar, FINE).best
        ref = polar.glide_range_m(h0, mass, along, to_alt_m=500.0, step_m=50.0)
        assert opt.turn.direction == 0
        assert opt.reach_m == pytest.approx(ref, rel=0.003), along


def test_fields_are_sorted_best_first_and_the_least_short_is_named_when_none_reach():
    fields = [LandingField("far", 0.0, 45000.0, 0.0, 300.0),
              LandingField("near", 0.0, 10000.0, 0.0, 300.0),
              LandingField("mid", 20000.0, 0.0, 500.0, 300.0),
              LandingField("farther", 0.0, -70000.0, 0.0, 300.0)]
    reach = glide_reach(_start(), (0.0, 0.0), fields, POLAR, FINE)
    ids = [o.field_id for o in reach.options]
    assert reach.any_reachable and ids[0] == "near"
    statuses = [o.status for o in reach.options]
    assert statuses == sorted(statuses, key=lambda s: s is not GlideStatus.REACHABLE)
    reachable = [o.margin_m for o in reach.options if o.status is GlideStatus.REACHABLE]
    short = [o.margin_m for o in reach.options if o.status is GlideStatus.OUT_OF_REACH]
    assert reachable == sorted(reachable, reverse=True) and short == sorted(short, reverse=True)
    assert all(o.plan.field_id == o.field_id for o in reach.options)
    none = glide_reach(_start(), (0.0, 0.0), [fields[0], fields[3]], POLAR, FINE)
    assert not none.any_reachable and none.best.field_id == "far"
    assert none.best.margin_m < 0.0 and none.best.reach_m < none.best.distance_m
    # a margin required above the approach height turns a near miss into out of reach
    near = reach.options[0]
    strict = glide_reach(_start(), (0.0, 0.0), [fields[1]], POLAR,
                         GlideSettings(band_m=50.0, speeds=241,
                                       min_margin_m=near.margin_m + 1.0)).best
    assert strict.status is GlideStatus.OUT_OF_REACH


def test_plan_orbit_is_tangent_to_the_track_at_the_field():
    wind = (3.0, -4.0)
    fld = LandingField("N", 1000.0, 15000.0, 100.0, 300.0)
    plan = glide_reach(_start(), wind, [fld], POLAR, FINE).best.plan
    ce, cn = plan.orbit_centre_en
    fe, fn = plan.field_en
    assert math.hypot(ce - fe, cn - fn) == pytest.approx(plan.orbit_radius_m, rel=1e-9)
    # perpendicular to the track, on the left for a left-hand orbit
    ue, un = math.sin(plan.course_rad), math.cos(plan.course_rad)
    assert (ce - fe) * ue + (cn - fn) * un == pytest.approx(0.0, abs=1e-6)
    assert ue * (cn - fn) - un * (ce - fe) > 0.0  # cross product: centre to the left
    v = float(np.interp(plan.arrival_alt_m, plan.orbit_alt_m, plan.orbit_tas_mps))
    assert plan.orbit_radius_m == pytest.approx(
        (v + 5.0) ** 2 / (G0_MPS2 * math.tan(plan.orbit_bank_rad)), rel=0.01)
    assert plan.orbit_time_s == pytest.approx(
        (plan.arrival_alt_m - plan.approach_alt_m)
        / float(np.interp(plan.arrival_alt_m, plan.orbit_alt_m, plan.orbit_sink_mps)),
        rel=0.01)
    assert list(plan.schedule_alt_m) == sorted(plan.schedule_alt_m)
    assert list(plan.orbit_alt_m) == sorted(plan.orbit_alt_m)
    assert plan.orbit_alt_m[0] < plan.approach_alt_m < plan.arrival_alt_m < plan.orbit_alt_m[-1]


def test_bad_input_is_refused():
    fld = LandingField("N", 0.0, 10000.0, 0.0)
    with pytest.raises(ValueError, match="no landing fields"):
        glide_reach(_start(), (0.0, 0.0), [], POLAR)
    with pytest.raises(ValueError, match="not finite"):
        glide_reach(GlideStart(0.0, math.nan, 3000.0, 850.0, 0.0, 30.0), (0.0, 0.0), [fld],
                    POLAR)
    with pytest.raises(ValueError, match="'bad'"):
        glide_reach(_start(), (0.0, 0.0), [LandingField("bad", 0.0, 1.0, 0.0, -5.0)], POLAR)
    with pytest.raises(ValueError, match="turn_bank_rad"):
        GlideSettings(turn_bank_rad=math.radians(70.0))
    with pytest.raises(ValueError, match="orbit_direction"):
        GlideSettings(orbit_direction=0)


def test_start_from_the_ground_velocity_and_the_wind():
    # flying north at 30 m/s TAS in a 10 m/s wind blowing east: ground velocity (10, 30)
    s = GlideStart.from_ground_velocity(5.0, 6.0, 3000.0, 850.0, 10.0, 30.0, (10.0, 0.0))
    assert s.heading_rad == pytest.approx(0.0, abs=1e-12) and s.tas_mps == pytest.approx(30.0)
    assert (s.east_m, s.north_m, s.alt_m, s.mass_kg) == (5.0, 6.0, 3000.0, 850.0)


@dataclass(frozen=True)
class DensityPolar:
    """The parabolic polar with ISA density: A = A0 sigma, B = B0 / sigma (the speeds for a
    lift coefficient grow as 1 / sqrt(sigma)), band 22..70 m/s at sea level likewise."""

    a0: float = 3.256e-5
    b0: float = 34.13

    @staticmethod
    def sigma(alt_m: float) -> float:
        return (1.0 - 2.25577e-5 * alt_m) ** 4.2559

    def sink(self, v, alt_m: float, n: float = 1.0):
        s = self.sigma(alt_m)
        return self.a0 * s * v**3 + self.b0 / s * n * n / v

    def min_tas_mps(self, mass_kg: float, alt_m: float) -> float:
        return 22.0 / math.sqrt(self.sigma(alt_m))

    def max_tas_mps(self, mass_kg: float, alt_m: float) -> float:
        return 70.0 / math.sqrt(self.sigma(alt_m))

    def sinks_mps(self, tas_mps: np.ndarray, mass_kg: float, alt_m: float) -> np.ndarray:
        v = np.asarray(tas_mps, dtype=float)
        lo, hi = self.min_tas_mps(mass_kg, alt_m), self.max_tas_mps(mass_kg, alt_m)
        return np.where((v >= lo - 1e-9) & (v <= hi + 1e-9), self.sink(v, alt_m), np.nan)


def _simulate(plan, start: GlideStart, wind: tuple[float, float], polar: DensityPolar,
              dt: float = 0.1) -> tuple[float, float]:
    """An independent evaluator: the plan flown by kinematics (a constant-bank turn in the
    drifting air mass until the track points at the field, then homing on it, crabbed, at the
    schedule's TAS), the sink from the polar at bank. Returns (arrival altitude, time)."""
    e, n, h, t, psi = start.east_m, start.north_m, start.alt_m, 0.0, start.heading_rad
    fe, fn = plan.field_en
    h += (start.tas_mps**2 - float(np.interp(h, plan.schedule_alt_m, plan.track_tas_mps)) ** 2
          ) / (2.0 * G0_MPS2)
    d, phi = plan.turn_direction, plan.turn_bank_rad
    while d:
        v = plan.turn_tas_mps
        ve, vn = v * math.sin(psi) + wind[0], v * math.cos(psi) + wind[1]
        aim = d * math.remainder(math.atan2(fe - e, fn - n) - math.atan2(ve, vn), 2.0 * math.pi)
        if -0.2 < aim <= 0.0:  # the track has just swung onto the field (not: it is behind)
            break
        e, n, t = e + ve * dt, n + vn * dt, t + dt
        h -= float(polar.sink(v, h, 1.0 / math.cos(phi))) * dt
        psi += d * G0_MPS2 * math.tan(phi) / v * dt
    while True:
        v = float(np.interp(h, plan.schedule_alt_m, plan.track_tas_mps))
        s = float(polar.sink(v, h))
        vh = math.sqrt(v * v - s * s)
        dist = math.hypot(fe - e, fn - n)
        ue, un = (fe - e) / dist, (fn - n) / dist
        cross = wind[0] * un - wind[1] * ue
        gs = math.sqrt(vh * vh - cross * cross) + wind[0] * ue + wind[1] * un
        if dist <= gs * dt:
            return h - s * dist / gs, t + dist / gs
        e, n, h, t = e + ue * gs * dt, n + un * gs * dt, h - s * dt, t + dt


@given(heading_deg=st.floats(0.0, 359.0), bearing_deg=st.floats(0.0, 359.0),
       distance_m=st.floats(8000.0, 35000.0), wind_to_deg=st.floats(0.0, 359.0),
       wind_mps=st.floats(0.0, 12.0))
@settings(max_examples=15, deadline=None)
def test_the_plan_flown_by_an_independent_kinematic_evaluator_arrives_as_predicted(
        heading_deg, bearing_deg, distance_m, wind_to_deg, wind_mps):
    polar = DensityPolar()
    b, w = math.radians(bearing_deg), math.radians(wind_to_deg)
    wind = (wind_mps * math.sin(w), wind_mps * math.cos(w))
    start = GlideStart(0.0, 0.0, 3000.0, 850.0, math.radians(heading_deg), 36.0)
    fld = LandingField("F", distance_m * math.sin(b), distance_m * math.cos(b), 100.0, 300.0)
    opt = glide_reach(start, wind, [fld], polar, GlideSettings(band_m=25.0)).best
    alt, time_s = _simulate(opt.plan, start, wind, polar)
    # the evaluator's Euler steps (0.1 s) and the planner's 25 m bands: within 0.35 m and
    # 0.05 % over 30 random cases (measured 2026-12-21)
    assert opt.arrival_alt_m == pytest.approx(alt, abs=1.0)
    assert opt.time_to_field_s == pytest.approx(time_s, rel=0.002)
