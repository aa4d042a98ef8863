"""The shared fly-by geometry against closed forms and a brute-force drawing of the path: the
fillet is tangent to both legs, the leg lengths are the drawn path's between turn middles, and
short legs shrink the radius by the documented rule."""

import math

import numpy as np
import pytest

from planner.flight_path import (
    LEAD_FRACTION_MAX,
    arc_position,
    course_change_rad,
    fillet,
    leg_lengths_m,
    start_turn,
    turn_arc,
    turn_radius_m,
)

G = 9.80665


def unit(course):
    return np.array([math.sin(course), math.cos(course)])


def test_turn_radius_is_the_coordinated_turn():
    assert turn_radius_m(50.0, math.radians(20)) == pytest.approx(
        2500.0 / (G * math.tan(math.radians(20))))


@pytest.mark.parametrize("dchi_deg", [-150.0, -45.0, 10.0, 90.0, 135.0])
def test_fillet_is_tangent_to_both_legs(dchi_deg):
    u_in, u_out = unit(0.4), unit(0.4 + math.radians(dchi_deg))
    assert math.degrees(course_change_rad(u_in, u_out)) == pytest.approx(dchi_deg)
    f = fillet(u_in, u_out, 1e5, 1e5, 900.0)
    half = math.radians(abs(dchi_deg)) / 2
    assert f.radius_m == 900.0
    assert f.lead_m == pytest.approx(900.0 * math.tan(half))
    assert f.arc_m == pytest.approx(900.0 * 2 * half)
    arc = turn_arc(u_in, f)
    c = np.array(arc.centre_en)
    t_in, t_out = -f.lead_m * u_in, f.lead_m * u_out
    for t, u in ((t_in, u_in), (t_out, u_out)):
        assert np.linalg.norm(t - c) == pytest.approx(900.0)  # on the circle
        assert float((t - c) @ u) == pytest.approx(0.0, abs=1e-6)  # tangent there
    # sweeping the start bearing by the sweep, in the turn's direction, ends at t_out
    b = arc.start_bearing_rad + arc.direction * arc.sweep_rad
    assert c + 900.0 * np.array([math.sin(b), math.cos(b)]) == pytest.approx(t_out, abs=1e-6)
    # the middle of the arc is its closest point to the waypoint
    mid = arc.start_bearing_rad + arc.direction * 0.5 * arc.sweep_rad
    p_mid = c + 900.0 * np.array([math.sin(mid), math.cos(mid)])
    assert np.linalg.norm(p_mid) == pytest.approx(900.0 / math.cos(half) - 900.0, abs=1e-6)


def test_straight_through_and_no_radius_are_no_turn():
    u = unit(1.0)
    assert fillet(u, u, 1e4, 1e4, 900.0).arc_m == 0.0
    assert fillet(u, unit(2.0), 1e4, 1e4, 0.0).lead_m == 0.0


def test_short_legs_shrink_the_radius():
    u_in, u_out = unit(0.0), unit(math.radians(120))
    f = fillet(u_in, u_out, 2000.0, 1200.0, 900.0)  # 900 tan 60 = 1559 m does not fit
    assert f.lead_m == pytest.approx(LEAD_FRACTION_MAX * 1200.0)
    assert f.radius_m == pytest.approx(f.lead_m / math.tan(math.radians(60)))


def drawn_path(points, radius, step=0.5):
    """The fly-by path drawn as a dense polyline (independent of leg_lengths_m's algebra)
    with the index where each waypoint's turn middle falls."""
    p = np.asarray(points, float)
    out, marks = [p[0]], [0]
    for k in range(1, len(p) - 1):
        u_in = (p[k] - p[k - 1]) / np.linalg.norm(p[k] - p[k - 1])
        u_out = (p[k + 1] - p[k]) / np.linalg.norm(p[k + 1] - p[k])
        f = fillet(u_in, u_out, np.linalg.norm(p[k] - p[k - 1]),
                   np.linalg.norm(p[k + 1] - p[k]), radius)
        arc = turn_arc(u_in, f)
        c = np.array(arc.centre_en) + p[k]
        n = 2 * max(1, int(arc.length_m / (2 * step)))  # even: a point at the middle
        for i in range(n + 1):
            b = arc.start_bearing_rad + arc.direction * arc.sweep_rad * i / n
            out.append(c + f.radius_m * np.array([math.sin(b), math.cos(b)]))
            if i == n // 2:
                marks.append(len(out) - 1)
    out.append(p[-1])
    marks.append(len(out) - 1)
    seg = np.linalg.norm(np.diff(np.array(out), axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    return s[marks]


def test_leg_lengths_are_the_drawn_path_between_turn_middles():
    pts = [(0, 0), (20000, 0), (34000, 14000), (34000, 34000), (20000, 28000), (20500, 27000)]
    radius = 1000.0
    drawn = np.diff(drawn_path(pts, radius, step=0.25))
    assert leg_lengths_m(np.array(pts, float), radius) == pytest.approx(drawn, abs=0.05)
    straight = np.linalg.norm(np.diff(np.array(pts, float), axis=0), axis=1)
    assert leg_lengths_m(np.array(pts, float), 0.0) == pytest.approx(straight)


def test_arc_position_along_and_cross_track():
    u_in, u_out = unit(0.0), unit(math.radians(90))  # north, then a right turn to east
    f = fillet(u_in, u_out, 1e4, 1e4, 1000.0)
    arc = turn_arc(u_in, f)
    assert arc.centre_en == pytest.approx((1000.0, -1000.0))
    start = arc_position(arc, 0.0, -1000.0)
    assert start.along_m == pytest.approx(0.0, abs=1e-9)
    assert math.cos(start.course_rad) == pytest.approx(1.0)  # heading north
    outside = arc_position(arc, 1000.0 - 1050.0 * math.cos(math.pi / 4),
                           -1000.0 + 1050.0 * math.sin(math.pi / 4))
    assert outside.along_m == pytest.approx(1000.0 * math.pi / 4)
    assert outside.xtrack_m == pytest.approx(-50.0)  # outside a right turn is left
    before = arc_position(arc, -5.0, -1200.0)  # not yet on the arc: negative along
    assert before.along_m < 0.0


@pytest.mark.parametrize(("course_deg", "target"), [
    (0.0, (5000.0, 0.0)), (0.0, (-3000.0, 4000.0)), (90.0, (-6000.0, -100.0)),
    (200.0, (2000.0, 9000.0)), (45.0, (100.0, 150.0))])
def test_start_turn_is_tangent_to_the_course_and_points_at_the_target(course_deg, target):
    course = math.radians(course_deg)
    st = start_turn(course, target, 1000.0)
    arc = st.arc
    c = np.array(arc.centre_en)
    assert np.linalg.norm(c) == pytest.approx(arc.radius_m)  # the start is on the circle
    assert float(c @ unit(course)) == pytest.approx(0.0, abs=1e-6)  # tangent to the course
    exit_pt = np.array(st.exit_en)
    b = arc.start_bearing_rad + arc.direction * arc.sweep_rad
    assert c + arc.radius_m * np.array([math.sin(b), math.cos(b)]) == pytest.approx(exit_pt)
    to_target = np.array(target) - exit_pt
    assert np.linalg.norm(to_target) == pytest.approx(st.straight_m)
    # leaving the circle tangentially, along the turn's direction of travel, at the target
    assert float((exit_pt - c) @ to_target) == pytest.approx(0.0, abs=1e-6)
    assert math.sin(st.course_out_rad - math.atan2(*to_target)) == pytest.approx(0.0, abs=1e-9)
    assert st.length_m == pytest.approx(arc.radius_m * arc.sweep_rad + st.straight_m)
    # turning to the side the target is on
    assert math.copysign(1.0, course_change_rad(unit(course), np.array(target))) == arc.direction


def test_start_turn_on_course_is_straight():
    st = start_turn(math.radians(30.0), 4000.0 * unit(math.radians(30.0)), 1000.0)
    assert st.arc is None and st.length_m == pytest.approx(4000.0)
