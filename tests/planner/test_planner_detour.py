"""The flown bypass: fly-by vertices that keep every side of the detour outside the zone's
cross-section at the leg's altitude, on the side where the leg passes; its length against the
closed-form taut string (two tangents and the arc between them)."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.geometry import detour_vertices, polyline_lengths_m, sphere_chord_params
from planner.mission import DangerZone


def _segment_distance(a, b, c) -> float:
    a, b, c = (np.asarray(x, dtype=float) for x in (a, b, c))
    t = np.clip(np.dot(c - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.linalg.norm(a + t * (b - a) - c))


def test_a_leg_clear_of_the_zone_has_no_detour():
    zone = DangerZone("Z", (0.0, 20000.0, 0.0), 10000.0, 1e-3)
    p, q = np.array([-30000.0, 0.0, 3000.0]), np.array([30000.0, 0.0, 3000.0])
    assert detour_vertices(p, q, (zone,)) == []


def test_the_detour_goes_round_the_side_the_leg_passes():
    zone = DangerZone("Z", (0.0, 3000.0, 0.0), 10000.0, 1e-3)  # centre north of the leg
    p, q = np.array([-30000.0, 0.0, 3000.0]), np.array([30000.0, 0.0, 3000.0])
    vertices = detour_vertices(p, q, (zone,))
    assert vertices and all(n < 0 for _, n in vertices)  # round the south


@settings(max_examples=200, deadline=None)
@given(offset=st.floats(-0.9, 0.9), radius_km=st.floats(3.0, 20.0), alt_frac=st.floats(0.0, 0.6),
       half_km=st.floats(1.5, 6.0))
def test_every_side_stays_outside_the_cross_section(offset, radius_km, alt_frac, half_km):
    r = 1e3 * radius_km
    h = alt_frac * r
    zone = DangerZone("Z", (0.0, offset * r, 0.0), r, 1e-3)
    p = np.array([-half_km * r, 0.0, h])
    q = np.array([half_km * r, 0.0, h])
    tt = sphere_chord_params(p, q, np.asarray(zone.centre_m), r)
    if tt is None:
        return
    vertices = detour_vertices(p, q, (zone,), margin_rel=0.0, margin_m=0.0)
    cross_section = math.sqrt(r * r - h * h)
    points = [tuple(p[:2]), *vertices, tuple(q[:2])]
    for a, b in itertools.pairwise(points):
        assert _segment_distance(a, b, zone.centre_m[:2]) >= cross_section * (1 - 1e-9)


def test_two_zones_are_bypassed_in_the_order_met():
    z1 = DangerZone("A", (-15000.0, 1000.0, 0.0), 5000.0, 1e-3)
    z2 = DangerZone("B", (15000.0, -1000.0, 0.0), 5000.0, 1e-3)
    p, q = np.array([-40000.0, 0.0, 1000.0]), np.array([40000.0, 0.0, 1000.0])
    vertices = detour_vertices(p, q, (z2, z1))
    east = [e for e, _ in vertices]
    assert east == sorted(east) and min(east) < 0 < max(east)
    points = [tuple(p[:2]), *vertices, tuple(q[:2])]
    for z in (z1, z2):
        r = math.sqrt(z.radius_m ** 2 - 1000.0 ** 2)
        assert min(_segment_distance(a, b, z.centre_m[:2])
                   for a, b in itertools.pairwise(points)) >= r


@pytest.mark.parametrize("step_deg", [5.0, 15.0, 30.0])
def test_finer_steps_approach_the_taut_string(step_deg):
    zone = DangerZone("Z", (0.0, 0.0, 0.0), 10000.0, 1e-3)
    p, q = np.array([-40000.0, -1.0, 0.0]), np.array([40000.0, -1.0, 0.0])
    v = detour_vertices(p, q, (zone,), margin_rel=0.0, margin_m=0.0,
                        max_step_rad=math.radians(step_deg))
    length = sum(polyline_lengths_m([tuple(p[:2]), *v, tuple(q[:2])]))
    d, r = 40000.0, 10000.0  # closed form: two tangents and the arc between them
    taut = 2 * math.sqrt(d * d - r * r) + r * (math.pi - 2 * math.acos(r / d))
    assert taut <= length <= taut * (1 + 0.5 * math.radians(step_deg) ** 2)
