"""The on-board glide decision after an engine stop: which landing waypoints of the mission a
feathered glide reaches from the estimated state, with the known wind and the turn
(`planner.glide.glide_reach`), the field to glide to, and the one-line verdict the run logs.

Fields: an LW's runway threshold and elevation when the scenario has a runway for it, else the
LW's position at the scenario's default field elevation (`[flight] field_elevation_m`); the
height needed on arrival over the field is the circuit height (`[flight] pattern_agl_m`), from
which the engine-out approach is flown. ENU m in the mission frame, m MSL, m/s, kg, rad.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from planner.glide import (
    GlideModel,
    GlideOption,
    GlideReach,
    GlideSettings,
    GlideStart,
    GlideStatus,
    LandingField,
    glide_reach,
)


@dataclass(frozen=True)
class FieldSource:
    """Where an LW's field is: the runway's threshold (ENU m, m MSL) when it has one, else
    None (the LW's own position at the default elevation)."""

    lw_id: str
    runway_en_m: tuple[float, float] | None = None
    runway_elevation_m: float | None = None


def landing_fields(lws: Iterable[tuple[str, float, float]], runways: dict[str, FieldSource],
                   *, field_elevation_m: float, approach_height_m: float
                   ) -> tuple[LandingField, ...]:
    """One `LandingField` per LW (id, east m, north m of the mission frame): its runway's
    threshold and elevation when `runways` has one for it, else the LW's position at
    `field_elevation_m`; `approach_height_m` above the field on arrival."""
    out = []
    for lw_id, e_m, n_m in lws:
        src = runways.get(lw_id)
        if src is not None and src.runway_en_m is not None and src.runway_elevation_m is not None:
            out.append(LandingField(lw_id, src.runway_en_m[0], src.runway_en_m[1],
                                    src.runway_elevation_m, approach_height_m))
        else:
            out.append(LandingField(lw_id, e_m, n_m, field_elevation_m, approach_height_m))
    if not out:
        raise ValueError("glide decision: the mission has no landing waypoint")
    return tuple(out)


@dataclass(frozen=True)
class GlideDecision:
    """What the on-board system decided at mission time `time_s`: the reach of every field,
    the field it glides to and the verdict's text."""

    time_s: float
    start: GlideStart
    reach: GlideReach
    fields: tuple[LandingField, ...]

    @property
    def option(self) -> GlideOption:
        """The field glided to: the reachable one with most margin, else the least short."""
        return self.reach.best

    @property
    def reachable(self) -> bool:
        return self.option.status is GlideStatus.REACHABLE

    @property
    def field(self) -> LandingField:
        return next(f for f in self.fields if f.id == self.option.field_id)

    @property
    def predicted_height_m(self) -> float:
        """Predicted height over the field on arrival (m above its elevation)."""
        return self.option.arrival_alt_m - self.field.elevation_m

    @property
    def short_m(self) -> float:
        """How far short of the field the glide reaches the approach height (m; 0 reachable)."""
        return max(0.0, self.option.distance_m - self.option.reach_m)

    @property
    def message(self) -> str:
        o = self.option
        if self.reachable:
            return (f"{o.field_id} within glide reach: over its field at "
                    f"{self.predicted_height_m:.0f} m, margin {o.margin_m:.0f} m")
        return (f"no LW within glide reach: {o.field_id} the nearest in height, "
                f"{self.short_m / 1000.0:.1f} km short; gliding towards it")


def decide_glide(time_s: float, start: GlideStart, wind_en_mps: tuple[float, float],
                 fields: tuple[LandingField, ...], model: GlideModel,
                 settings: GlideSettings | None = None) -> GlideDecision:
    """The glide reach of every field from `start` in the known wind, and the field chosen."""
    return GlideDecision(time_s, start, glide_reach(start, wind_en_mps, fields, model,
                                                    settings), fields)
