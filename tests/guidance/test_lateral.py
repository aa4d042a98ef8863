"""The L1 law converges onto a straight leg, is mirror-symmetric, and with the centripetal
feed-forward holds a circle; checked on an independent point-mass model (no JSBSim)."""

import math

import numpy as np
import pytest

from guidance.lateral import L1Settings, l1_command
from planner.flight_path import turn_radius_m

G = 9.80665


def fly_point_mass(settings, start_xtrack_m, *, speed=40.0, seconds=300.0, dt=0.1,
                   bank_lag_s=1.5):
    """Coordinated-turn point mass with a first-order bank response, along the leg (0,0)->
    (1e6, 0) heading east; returns the cross-track history (m)."""
    pos = np.array([0.0, -start_xtrack_m])  # xtrack positive = right of an eastbound leg
    heading = math.pi / 2  # east
    bank = 0.0
    out = []
    for _ in range(int(seconds / dt)):
        vel = speed * np.array([math.sin(heading), math.cos(heading)])
        cmd = l1_command(pos, vel, np.zeros(2), np.array([1e6, 0.0]), settings)
        bank += (cmd.bank_rad - bank) * dt / bank_lag_s
        heading += G * math.tan(bank) / speed * dt
        pos = pos + vel * dt
        out.append(cmd.xtrack_m)
    return np.array(out)


@pytest.mark.parametrize("offset_m", [50.0, 300.0, 1500.0])
def test_converges_from_an_offset(offset_m):
    settings = L1Settings()
    x = fly_point_mass(settings, offset_m)
    assert abs(x[0]) == pytest.approx(offset_m, rel=1e-6)
    assert np.max(np.abs(x[-300:])) < 2.0  # last 30 s: on the line
    overshoot = max(0.0, -float(np.min(np.sign(offset_m) * x)))
    l1 = settings.damping * settings.period_s * 40.0 / math.pi
    if offset_m < 0.5 * l1:
        # linear regime with a 1.5 s bank lag: still well damped
        assert overshoot < 0.15 * offset_m
    else:
        # saturated intercept at up to 90 deg: bounded by the turn radius at the bank limit
        assert overshoot < turn_radius_m(40.0, settings.bank_limit_rad)


def test_linear_response_has_the_designed_damping():
    # without bank lag the small-offset response is the second-order system of damping zeta:
    # overshoot exp(-pi zeta / sqrt(1 - zeta^2)) (2.84 % for zeta = 0.75)
    settings = L1Settings(damping=0.75)
    x = fly_point_mass(settings, 20.0, dt=0.01, bank_lag_s=0.01)
    expected = math.exp(-math.pi * 0.75 / math.sqrt(1 - 0.75**2))
    assert -x.min() / 20.0 == pytest.approx(expected, rel=0.1)


def test_mirror_symmetry():
    s = L1Settings()
    left = l1_command(np.array([0.0, 100.0]), np.array([40.0, 0.0]), np.zeros(2),
                      np.array([5000.0, 0.0]), s)
    right = l1_command(np.array([0.0, -100.0]), np.array([40.0, 0.0]), np.zeros(2),
                       np.array([5000.0, 0.0]), s)
    assert left.xtrack_m == pytest.approx(-right.xtrack_m)
    assert left.bank_rad == pytest.approx(-right.bank_rad)
    assert left.bank_rad > 0  # left of an eastbound path: turn right to rejoin


def test_bank_is_limited():
    s = L1Settings(bank_limit_rad=math.radians(20))
    cmd = l1_command(np.array([0.0, 0.0]), np.array([-40.0, 0.0]), np.zeros(2),
                     np.array([5000.0, 0.0]), s)  # flying the wrong way
    assert abs(cmd.bank_rad) == pytest.approx(math.radians(20))


def fly_circle(feed_forward: bool, *, speed=40.0, radius=800.0, dt=0.05, lag=1.0,
               seconds=400.0):
    """Point mass on a clockwise circle of `radius` round the origin, started 60 m outside
    heading north, guided by the L1 law on the tangent at the closest point (plus v^2 / R to
    the right when `feed_forward`); the radial error history (m, positive outside)."""
    settings = L1Settings()
    pos = np.array([-radius - 60.0, 0.0])
    heading, bank = 0.0, 0.0
    errors = []
    for _ in range(int(seconds / dt)):
        vel = speed * np.array([math.sin(heading), math.cos(heading)])
        bearing = math.atan2(pos[0], pos[1])
        course = bearing + math.pi / 2  # clockwise round the centre
        foot = radius * np.array([math.sin(bearing), math.cos(bearing)])
        ahead = foot + 1000.0 * np.array([math.sin(course), math.cos(course)])
        cmd = l1_command(pos, vel, foot, ahead, settings,
                         right_accel_mps2=speed**2 / radius if feed_forward else 0.0)
        bank += (cmd.bank_rad - bank) * dt / lag
        heading += G * math.tan(bank) / speed * dt
        pos = pos + vel * dt
        errors.append(float(np.hypot(*pos)) - radius)
    return np.array(errors)


def test_feed_forward_holds_a_circle():
    held = fly_circle(True)
    assert np.max(np.abs(held[-2000:])) < 1.0  # the last 100 s: on the circle
    # without it the law needs a standing offset outside the circle to make the turn
    drifting = fly_circle(False)
    assert np.min(drifting[-2000:]) > 10.0


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match="period"):
        L1Settings(period_s=-1)
