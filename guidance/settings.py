"""Guidance constants that are not the L1 or time-keeping tunings (those are `L1Settings` and
`RtaSettings`, beside their laws): each named with its unit and why it has that value."""

from __future__ import annotations

from dataclasses import dataclass

#: Legs shorter than this have no direction to track, m.
MIN_LEG_M = 1.0
#: A wind fitted from the plan's times is trusted only below this fraction of the slowest TAS
#: (above it the times were not made from one steady wind, or the fit is ill-conditioned).
MAX_IMPLIED_WIND_TAS_FRAC = 0.8


@dataclass(frozen=True, kw_only=True)
class TurnSettings:
    """Fly-by turns: a plan that gives no turn radius is flown with the radius of the plan's
    fastest TAS (plus the wind it implies) at `bank_fraction` of the L1 bank limit; the rest of
    the bank is left to correct gusts and wind error in the turn."""

    bank_fraction: float = 0.8  # of L1Settings.bank_limit_rad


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
