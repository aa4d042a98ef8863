"""Leg geometry against independent references: sampling, a numerical geodesic, closed forms."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.flight_path import fillet
from planner.geometry import (
    bypass_arc_m,
    detour_vertices,
    distance_to_zone_edge_m,
    exposure_rate_per_s,
    inside_zone,
    leg_zone_fractions,
    polyline_lengths_m,
    profile_zone_fractions,
    sphere_chord_params,
)
from planner.mission import Costs, DangerZone, Mission, Node, NodeType, Subset
from planner.path_problem import path_data
from planner.plan import Leg, PlanState

coords = st.floats(-20_000.0, 20_000.0)


@settings(max_examples=200, deadline=None)
@given(st.tuples(coords, coords, st.floats(0, 5000)), st.tuples(coords, coords, st.floats(0, 5000)),
       st.floats(1000.0, 15_000.0))
def test_chord_parameters_match_dense_sampling(p, q, r):
    p, q, c = np.array(p), np.array(q), np.zeros(3)
    if np.linalg.norm(q - p) < 1.0:
        return
    t = (np.arange(20_000) + 0.5) / 20_000
    inside = np.linalg.norm(p[None] + t[:, None] * (q - p)[None] - c, axis=1) < r
    tt = sphere_chord_params(p, q, c, r)
    frac = 0.0 if tt is None else tt[1] - tt[0]
    assert abs(frac - inside.mean()) <= 2e-4


def numerical_geodesic_m(a: np.ndarray, b: np.ndarray, r: float, *, segments: int = 40,
                         sweeps: int = 12000) -> float:
    """Length of a curve-shortening relaxation on the sphere, started off the great circle."""
    t = np.linspace(0, 1, segments + 1)[1:-1, None]
    off = np.cross(a, b)
    off = off / np.linalg.norm(off)
    pts = (1 - t) * a + t * b + 0.4 * r * np.sin(np.pi * t) * off  # a bent start
    pts = r * pts / np.linalg.norm(pts, axis=1, keepdims=True)
    for _ in range(sweeps):  # each vertex to the mid-point of its neighbours, back on the sphere
        full = np.vstack([a, pts, b])
        mid = 0.5 * (full[:-2] + full[2:])
        pts = r * mid / np.linalg.norm(mid, axis=1, keepdims=True)
    full = np.vstack([a, pts, b])
    return float(np.sum(np.linalg.norm(np.diff(full, axis=0), axis=1)))


@settings(max_examples=10, deadline=None)
@given(st.floats(0.05, 2.5), st.floats(2000.0, 12_000.0), st.floats(0, 2 * math.pi))
def test_bypass_arc_matches_numerical_geodesic(alpha, r, phi):
    a = r * np.array([1.0, 0.0, 0.0])
    b = r * np.array([math.cos(alpha), math.sin(alpha) * math.cos(phi),
                      math.sin(alpha) * math.sin(phi)])
    d = float(np.linalg.norm(b - a))
    geo = numerical_geodesic_m(a, b, r)
    assert abs(bypass_arc_m(d, r) - geo) <= 2e-3 * geo, (bypass_arc_m(d, r), geo)
    assert math.isclose(bypass_arc_m(d, r), r * alpha, rel_tol=1e-9)


def one_leg_mission(start_xy, end_xy, zone_r=8000.0, lam=1e-4):
    nodes = (Node("TOW", NodeType.TOW, (*start_xy, 3000.0)),
             Node("LW", NodeType.LW, (*end_xy, 3000.0)))
    subsets = (Subset("A", ("TOW",), True, ("B",)), Subset("B", ("LW",), False, ()))
    zone = DangerZone("Z", (0.0, 0.0, 0.0), zone_r, lam)
    return Mission(nodes, subsets, (), (zone,), (0.0, 0.0), Costs())


def test_bypass_variant_removes_the_danger_and_adds_the_arc():
    m = one_leg_mission((-20_000.0, 1000.0), (20_000.0, 1000.0))
    direct = path_data(m, PlanState("TOW"), (Leg(1),))
    detour = path_data(m, PlanState("TOW"), (Leg(1, True),))
    assert direct.exposure_per_s[0] > 0 and detour.exposure_per_s[0] == 0.0
    # chord of the sphere at 3,000 m height and 1,000 m offset, replaced by the arc R·α
    rho = math.sqrt(8000.0**2 - 3000.0**2 - 1000.0**2)
    d = 2 * rho
    expected = 40_000.0 - d + 8000.0 * math.acos((2 * 8000.0**2 - d**2) / (2 * 8000.0**2))
    assert math.isclose(detour.ground_m[0], expected, rel_tol=1e-9)


def test_no_bypass_from_inside_the_zone():
    m = one_leg_mission((-1000.0, 0.0), (20_000.0, 0.0))
    assert m.arcs.zone_frac[0, 1, 0] > 0
    assert math.isnan(m.arcs.bypass_ground_m[0, 1])


@settings(max_examples=30, deadline=None)
@given(st.tuples(coords, coords, st.floats(0, 5000)), st.tuples(coords, coords, st.floats(0, 5000)))
def test_point_exposure_integrates_to_the_legs_zone_fractions(p, q):
    """Σλ·(time inside) of a leg from the point test, by dense sampling, against the chord."""
    p, q = np.array(p), np.array(q)
    if np.linalg.norm(q - p) < 1.0:
        return
    zones = (DangerZone("A", (0.0, 0.0, 0.0), 9000.0, 2e-4),
             DangerZone("B", (6000.0, -3000.0, 0.0), 5000.0, 5e-4))
    t = (np.arange(4000) + 0.5) / 4000
    sampled = np.mean([exposure_rate_per_s(zones, tuple(p + x * (q - p))) for x in t])
    frac, _, _ = leg_zone_fractions(p, q, float(np.hypot(*(q - p)[:2])), zones)
    assert abs(sampled - sum(z.kill_rate_per_s * f for z, f in zip(zones, frac, strict=True))) \
        <= 7e-4 * 2 / 4000 + 1e-12


def test_half_ball_membership_and_edge_distance_closed_forms():
    z = DangerZone("Z", (1000.0, 2000.0, 0.0), 5000.0, 1e-3)
    assert inside_zone(z, (1000.0, 2000.0, 4999.0))
    assert not inside_zone(z, (1000.0 + 3000.0, 2000.0 + 4000.0, 0.0))  # on the sphere: outside
    assert inside_zone(z, (4000.0, 5999.0, 0.0)) and not inside_zone(z, (4000.0, 2000.0, 4000.0))
    assert exposure_rate_per_s((z, z), (1000.0, 2000.0, 100.0)) == 2e-3
    assert exposure_rate_per_s((z,), (1000.0, 2000.0, 6000.0)) == 0.0
    assert distance_to_zone_edge_m((1000.0, 2000.0), 5000.0, 4000.0, 6000.0) == 0.0
    assert distance_to_zone_edge_m((1000.0, 2000.0), 5000.0, 1000.0, 2000.0) == -5000.0
    assert math.isclose(distance_to_zone_edge_m((0.0, 0.0), 5000.0, 6000.0, 8000.0), 5000.0)


def test_leg_fractions_are_the_arc_tables():
    m = one_leg_mission((-20_000.0, 1000.0), (20_000.0, 1000.0))
    p, q = (np.asarray(nd.pos_m) for nd in m.nodes)
    frac, by_ground, by_frac = leg_zone_fractions(p, q, 40_000.0, m.zones)
    tt = sphere_chord_params(p, q, np.zeros(3), 8000.0)
    assert frac[0] == tt[1] - tt[0] == m.arcs.zone_frac[0, 1, 0]
    assert by_ground == m.arcs.bypass_ground_m[0, 1] and by_frac[0] == 0.0
    inside = one_leg_mission((-1000.0, 0.0), (20_000.0, 0.0))
    p, q = (np.asarray(nd.pos_m) for nd in inside.nodes)
    frac, by_ground, by_frac = leg_zone_fractions(p, q, 21_000.0, inside.zones)
    assert math.isnan(by_ground) and by_frac[0] == frac[0] > 0  # no bypass from inside


def test_profile_fractions_follow_the_climb_first_profile():
    zone = DangerZone("Z", (10000.0, 0.0, 0.0), 3500.0, 1e-3)
    p, q = np.array([0.0, 0.0, 4500.0]), np.array([20000.0, 0.0, 3000.0])
    # the straight 3-D segment passes 250 m above the half-ball: outside
    assert profile_zone_fractions(p, q, 1.0, [zone])[0] == 0.0
    # descending over the first quarter, then level at 3,000 m: inside where |x - 10 km| is
    # below sqrt(3500^2 - 3000^2) (closed form), the descent itself stays outside
    half_chord = math.sqrt(3500.0**2 - 3000.0**2)
    assert profile_zone_fractions(p, q, 0.25, [zone])[0] == pytest.approx(
        2 * half_chord / 20000.0, rel=1e-9)


def test_flown_bypass_prices_the_detour_guidance_flies():
    """The flown bypass's length is guidance's path through the detour's vertices (fly-by
    turns at the mission radius), drawn in geodetic waypoints; that path stays outside the
    zone's cross-section at the leg's altitude, so the variant carries no danger."""
    from guidance.flight_plan import FlightPlan, LegTarget, Waypoint
    from guidance.frames import LocalFrame
    from guidance.path import path_leg_lengths_m
    from planner.flight_path import turn_arc

    base = one_leg_mission((-20_000.0, 1000.0), (20_000.0, 1000.0))
    m = dataclasses.replace(base, turn_bank_rad=math.radians(20.0), turn_tas_mps=60.0,
                            flown_bypass=True)
    detour = path_data(m, PlanState("TOW"), (Leg(1, True),))
    assert detour.exposure_per_s[0] == 0.0
    p, q = (np.asarray(nd.pos_m) for nd in m.nodes)
    pts = [tuple(p[:2]), *detour_vertices(p, q, m.zones), tuple(q[:2])]
    assert len(pts) > 3
    frame = LocalFrame(43.0, 1.0)
    wps = tuple(Waypoint(f"V{i}", *frame.to_geodetic(e, n, 0.0)[:2], 3000.0)
                for i, (e, n) in enumerate(pts))
    plan = FlightPlan(wps, tuple(LegTarget(50.0) for _ in wps[1:]), turn_radius_m=m.turn_radius_m)
    assert detour.ground_m[0] == pytest.approx(sum(path_leg_lengths_m(plan, m.turn_radius_m)),
                                               rel=1e-5)
    # the sharp polygon is longer than the flown path (its corners are cut), and the paper's
    # arc over the sphere is another length again (here longer: it climbs over the dome)
    assert sum(polyline_lengths_m(pts)) > detour.ground_m[0]
    assert detour.ground_m[0] != path_data(base, PlanState("TOW"), (Leg(1, True),)).ground_m[0]
    # every fillet at a vertex keeps out of the cross-section circle (radius at 3,000 m)
    section = math.sqrt(8000.0**2 - 3000.0**2)
    arr = np.array(pts)
    for k in range(1, len(arr) - 1):
        u_in = (arr[k] - arr[k - 1]) / np.linalg.norm(arr[k] - arr[k - 1])
        u_out = (arr[k + 1] - arr[k]) / np.linalg.norm(arr[k + 1] - arr[k])
        f = fillet(u_in, u_out, np.linalg.norm(arr[k] - arr[k - 1]),
                   np.linalg.norm(arr[k + 1] - arr[k]), m.turn_radius_m)
        arc = turn_arc(u_in, f)
        for b in np.linspace(0.0, arc.sweep_rad, 20):
            bearing = arc.start_bearing_rad + arc.direction * b
            pt = arr[k] + np.array(arc.centre_en) + arc.radius_m * np.array(
                [math.sin(bearing), math.cos(bearing)])
            assert np.hypot(*pt) > section


@pytest.mark.parametrize("course_deg", [0.0, 90.0, 200.0])
def test_optimiser_and_evaluator_agree_on_a_bypassed_first_leg_after_a_start_turn(course_deg):
    """A replan that begins with a turn onto a bypassed leg: the optimiser's leg length (start
    turn onto the detour's first side) is the independent evaluator's, so its speeds are
    admissible there."""
    from planner.analytic_performance import AnalyticPerformance
    from planner.evaluate import evaluate
    from planner.plan import Plan
    from planner.speed import optimise_speeds

    base = one_leg_mission((-20_000.0, 1000.0), (20_000.0, 1000.0))
    m = dataclasses.replace(base, turn_bank_rad=math.radians(20.0), turn_tas_mps=60.0,
                            flown_bypass=True)
    state = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0, course_rad=math.radians(course_deg))
    perf = AnalyticPerformance()
    sol = optimise_speeds(m, state, perf, (Leg(1, True),), gap_rel_tol=1e-8)
    plan = Plan(("TOW", "LW"), (True,), tuple(sol.durations_s), sol.g, 0.0)
    ev = evaluate(m, perf, state, plan)
    assert ev.feasible, ev.violations
    data = path_data(m, state, (Leg(1, True),))
    assert ev.leg_tas_mps[0] * plan.durations_s[0] == pytest.approx(data.ground_m[0], rel=1e-9)
    assert abs(ev.g - sol.g) <= 1e-6 * abs(ev.g)
