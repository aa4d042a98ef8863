"""Engine-out pattern from the end of the glide's orbit to the final: join a downwind leg
parallel to the runway, turn base when the height left, less the turn's, meets the glide path
where the turn will end, and hand over to the landing (`guidance.landing`, engine out) on the
centreline.

Lateral only, with the glide's speed law: `DeadstickPattern.update` takes the glide
controller's command (its speed-by-pitch vertical speed and TAS, orbit schedule) and replaces
its bank. Geometry in the runway's (along, xtrack) frame (m): the downwind line at xtrack
`side` x 2R (R = V^2 / (g tan(bank)) at the base's speed), flown opposite to the landing
direction, moved by the crosswind's drift during the turn (t_turn times the wind across); the
base a ground semicircle from where it began to the centreline, flown by the L1 law on its
tangent with the centripetal acceleration fed forward (a constant-bank turn ended 70 m short of
the centreline in calm air: measured on smoke_glide, -71 m against -3 m on the semicircle).
The base decision: past abeam the threshold (along < 0) and
h - t_turn * sink * n^1.5 <= (aim - along_exit) tan(path), with the sink measured on the
downwind leg, t_turn = pi V / (g tan(bank)) and along_exit = along + the wind along the runway
times t_turn. Heights above the runway (m), SI throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

from guidance.glide import GlideCommand
from guidance.guide import GuidanceInput
from guidance.lateral import L1Gains, L1Settings, l1_track
from guidance.runway import Runway
from planner.flight_path import G0_MPS2


class PatternPhase(Enum):
    DOWNWIND = "downwind"
    BASE = "base"
    FINAL = "final"  # on the centreline: hand over to the landing


@dataclass(frozen=True, kw_only=True)
class PatternSettings:
    """Bank, side and the path the final is flown on (rad, -1 left-hand / +1 right-hand)."""

    bank_rad: float = math.radians(20.0)
    side: int = -1  # the downwind leg to the left of the runway (a left-hand pattern)
    glide_path_rad: float = math.radians(5.0)
    aim_point_m: float = 200.0
    rollout_rad: float = math.radians(8.0)  # the base turn ends this far before the heading
    sink_window_s: float = 10.0  # the downwind sink is measured over this
    l1: L1Settings = field(default_factory=L1Settings)


class DeadstickPattern:
    """Downwind and base to the centreline, engine out (see the module's docstring)."""

    def __init__(self, runway: Runway, wind_en_mps: tuple[float, float], tas_mps: float,
                 settings: PatternSettings | None = None):
        self.runway, self.settings = runway, settings or PatternSettings()
        st = self.settings
        self.radius_m = tas_mps**2 / (G0_MPS2 * math.tan(st.bank_rad))
        self._tas = tas_mps
        ue, un = runway.unit_en
        self._wind_along = wind_en_mps[0] * ue + wind_en_mps[1] * un
        self._wind_cross = wind_en_mps[0] * un - wind_en_mps[1] * ue  # towards +xtrack
        self.turn_s = math.pi * tas_mps / (G0_MPS2 * math.tan(st.bank_rad))
        #: the downwind line's xtrack: two radii out, less the drift across in the base turn
        self.downwind_xtrack_m = st.side * 2.0 * self.radius_m - self._wind_cross * self.turn_s
        self._gains = L1Gains.of(st.l1)
        self.phase = PatternPhase.DOWNWIND
        self._alts: list[tuple[float, float]] = []
        #: (time s, along m, height m) where the base turn began
        self.base_start: tuple[float, float, float] | None = None

    def _base_bank(self, x: GuidanceInput) -> float:
        rw, st = self.runway, self.settings
        assert self.base_start is not None
        radius = abs(self.downwind_xtrack_m) / 2.0
        ce, cn = rw.en_of(self.base_start[1], self.downwind_xtrack_m / 2.0)
        e, n, _ = rw.frame.to_enu(x.lat_deg, x.lon_deg, rw.elevation_m)
        de, dn = float(e) - ce, float(n) - cn
        dist = math.hypot(de, dn)
        ue, un = (de / dist, dn / dist) if dist > 1e-6 else (1.0, 0.0)
        d = st.side  # +1 clockwise (right turns): a left-hand pattern turns anticlockwise
        te, tn = (un, -ue) if d > 0 else (-un, ue)
        pe, pn = ce + radius * ue, cn + radius * un
        ve, vn = x.v_east_mps, x.v_north_mps
        bank, _, _ = l1_track(float(e), float(n), ve, vn, pe, pn, te, tn, self._gains,
                              d * (ve * ve + vn * vn) / radius)
        return bank

    def height_m(self, alt_m: float) -> float:
        return alt_m - self.runway.elevation_m

    def path_height_m(self, along_m: float) -> float:
        st = self.settings
        return (st.aim_point_m - along_m) * math.tan(st.glide_path_rad)

    def update(self, x: GuidanceInput, glide: GlideCommand) -> GlideCommand:
        """The glide's command with the pattern's bank (and the phase in `phase`)."""
        rw, st = self.runway, self.settings
        along, xtrack = rw.along_xtrack_m(x.lat_deg, x.lon_deg)
        ue, un = rw.unit_en
        h = self.height_m(x.alt_m)
        if self.phase is PatternPhase.DOWNWIND:
            offset = self.downwind_xtrack_m
            # the line at xtrack = offset, flown towards -along: in ENU through en_of(0, offset)
            pe, pn = rw.en_of(0.0, offset)
            e, n, _ = rw.frame.to_enu(x.lat_deg, x.lon_deg, rw.elevation_m)
            ve, vn = x.v_east_mps, x.v_north_mps
            bank, _, _ = l1_track(e, n, ve, vn, pe, pn, -ue, -un, self._gains)
            self._alts.append((x.time_s, x.alt_m))
            while self._alts and x.time_s - self._alts[0][0] > st.sink_window_s:
                self._alts.pop(0)
            on_line = abs(xtrack - offset) < 0.25 * self.radius_m
            course_ok = (ve * -ue + vn * -un) > 0.9 * math.hypot(ve, vn)
            if on_line and course_ok and along < 0.0 and len(self._alts) > 5:
                (t0, a0), (t1, a1) = self._alts[0], self._alts[-1]
                sink = max(0.0, (a0 - a1) / max(t1 - t0, 1e-6))
                t_turn = self.turn_s
                loss = t_turn * sink / math.cos(st.bank_rad) ** 1.5
                exit_along = along + self._wind_along * t_turn
                if h - loss <= self.path_height_m(exit_along):
                    self.phase = PatternPhase.BASE
                    self.base_start = (x.time_s, along, h)
            if self.phase is PatternPhase.DOWNWIND:
                return glide._replace(bank_rad=bank, xtrack_m=xtrack - offset, finished=False)
        if self.phase is PatternPhase.BASE:
            # a ground semicircle from where the base began to the centreline, flown by L1 on
            # its tangent at the closest point with the centripetal acceleration fed forward
            # (as guidance flies fly-by turns): the runway lies towards -side in xtrack from
            # the downwind leg, so a left-hand pattern (side -1) turns left (anticlockwise)
            course = math.atan2(x.v_east_mps, x.v_north_mps)
            to_go = math.remainder(rw.heading_rad - course, 2.0 * math.pi)
            if abs(to_go) <= st.rollout_rad:
                self.phase = PatternPhase.FINAL
            else:
                return glide._replace(bank_rad=self._base_bank(x), finished=False)
        return glide._replace(bank_rad=0.0, finished=True)

