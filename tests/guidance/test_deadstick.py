"""The engine-out pattern's laws on a stub state: the downwind line's side, the base decision
against the glide path where the turn will end (independent arithmetic), the base turn's
direction and bank on its semicircle and its end on the runway's heading."""

from __future__ import annotations

import math

import pytest

from guidance.deadstick import DeadstickPattern, PatternPhase, PatternSettings
from guidance.glide import GlideCommand, GlidePhase
from guidance.guide import GuidanceInput
from guidance.runway import Runway

G = 9.80665
NORTH = Runway(0.3, 0.4, 100.0, 0.0, 1500.0)  # heading 000, threshold at 100 m
TAS = 36.0
GLIDE = GlideCommand(GlidePhase.DONE, 0.3, -2.0, TAS, 3.5, 9.0, 0.0, 0.0, True)


def _at(t: float, along: float, xtrack: float, height: float, ve: float, vn: float
        ) -> GuidanceInput:
    lat, lon, alt = NORTH.geodetic_of(along, xtrack, height)
    return GuidanceInput(t, lat, lon, alt, vn, ve, TAS, 800.0)


def test_downwind_then_base_when_the_height_left_meets_the_path():
    p = DeadstickPattern(NORTH, (0.0, 0.0), TAS)
    r = TAS**2 / (G * math.tan(math.radians(20.0)))
    assert p.radius_m == pytest.approx(r)
    st = PatternSettings()
    sink = 2.0
    t_turn = math.pi * TAS / (G * math.tan(st.bank_rad))
    loss = t_turn * sink / math.cos(st.bank_rad) ** 1.5
    # on the left-hand downwind line (xtrack -2R), southbound, sinking 2 m/s; the base is
    # due where h - loss = (200 m - along) tan(5 deg)
    def height(along: float) -> float:  # the height flown: 2 m/s at 36 m/s southbound
        return 400.0 + (along - 500.0) * sink / TAS

    due = None
    for k in range(200):
        along = 500.0 - TAS * 0.5 * k
        c = p.update(_at(0.5 * k, along, -2.0 * r, height(along), 0.0, -TAS), GLIDE)
        if p.phase is PatternPhase.BASE:
            due = along
            break
        assert abs(c.bank_rad) < 0.05 and not c.finished
    # independent: the along where 400 + (a - 500) sink/V - loss = (200 - a) tan(5 deg)
    tan5 = math.tan(math.radians(5.0))
    expected = (200.0 * tan5 + loss - 400.0 + 500.0 * sink / TAS) / (sink / TAS + tan5)
    assert due is not None and due == pytest.approx(expected, abs=TAS * 0.5 + 1.0)
    # the base turns left (towards the runway from its left) on the semicircle of radius R
    # through the centreline: on it, the bank is the circle's, atan(V^2 / (g R)) = 20 deg
    c = p.update(_at(100.0, due, -2.0 * r, 150.0, 0.0, -TAS), GLIDE)
    assert c.bank_rad == pytest.approx(-st.bank_rad, abs=math.radians(1.0)) and not c.finished
    c = p.update(_at(130.0, due, -r, 140.0, TAS, 0.0), GLIDE)  # eastbound, half-way
    assert p.phase is PatternPhase.BASE
    c = p.update(_at(160.0, due, 0.0, 130.0, 0.0, TAS), GLIDE)  # northbound: on final
    assert p.phase is PatternPhase.FINAL and c.finished and c.bank_rad == 0.0


def test_no_base_before_abeam_the_threshold_nor_off_the_line():
    p = DeadstickPattern(NORTH, (0.0, 0.0), TAS)
    r = p.radius_m
    for k in range(30):  # very low but still before abeam the threshold: downwind goes on
        p.update(_at(0.5 * k, 2000.0 - 18.0 * k, -2.0 * r, 20.0 - 0.5 * k, 0.0, -TAS), GLIDE)
    assert p.phase is PatternPhase.DOWNWIND
    q = DeadstickPattern(NORTH, (0.0, 0.0), TAS)
    for k in range(30):  # past abeam and low, but 1 km off the line: join it first
        c = q.update(_at(0.5 * k, -500.0 - 18.0 * k, -2.0 * r - 1000.0, 20.0, 0.0, -TAS),
                     GLIDE)
    # southbound 1 km west of the line: it lies to the left; turning left towards it
    assert q.phase is PatternPhase.DOWNWIND and c.bank_rad < 0.0
