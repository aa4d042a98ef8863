"""Guidance constants that are not the L1 or time-keeping tunings (those are `L1Settings` and
`RtaSettings`, beside their laws): each named with its unit and why it has that value."""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Sharper course changes than this use the fillet formula at this angle: near a reversal the
#: tangent construction degenerates (its lead R tan(dchi / 2) goes to infinity).
MAX_FILLET_RAD = math.radians(150.0)
#: A course change below this is flown straight through (no turn), rad.
STRAIGHT_THROUGH_RAD = 1e-6
#: Legs shorter than this have no direction to track, m.
MIN_LEG_M = 1.0
#: A wind fitted from the plan's times is trusted only below this fraction of the slowest TAS
#: (above it the times were not made from one steady wind, or the fit is ill-conditioned).
MAX_IMPLIED_WIND_TAS_FRAC = 0.8


@dataclass(frozen=True, kw_only=True)
class TurnSettings:
    """Fly-by turns. They are flown at `bank_fraction` of the L1 bank limit (the rest is left
    to correct gusts and wind error in the turn; the lead is computed for this bank) until the
    ground track is within `end_within_deg` of the leg, or at the latest `timeout_factor` times
    the turn's planned duration plus `timeout_margin_s` after the leg switch. The aircraft
    counts as "in turn" (left out of cross-track statistics) until `in_turn_lead_factor` times
    the inbound turn's lead along the new leg (the L1 capture after the arc)."""

    bank_fraction: float = 0.8  # of L1Settings.bank_limit_rad
    end_within_deg: float = 5.0
    timeout_factor: float = 1.5
    timeout_margin_s: float = 10.0
    in_turn_lead_factor: float = 2.0


@dataclass(frozen=True, kw_only=True)
class NoEnvelopeBand:
    """Without an aircraft envelope (tests, plans flown without a table), the time-keeping TAS
    command stays within these fractions of the leg's planned TAS: a bounded correction."""

    low_frac: float = 0.8
    high_frac: float = 1.2


@dataclass(frozen=True, kw_only=True)
class FlyabilitySettings:
    """`check_flyable`: a leg's climb or descent must take at most `climb_leg_fraction_max` of
    the leg's duration (the altitude is reached before the next waypoint, with a margin for the
    capture and for ground-speed error)."""

    climb_leg_fraction_max: float = 0.9
