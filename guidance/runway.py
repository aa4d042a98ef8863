"""A runway as the take-off and the landing see it: a threshold, a heading, a length and a width.

Positions on the runway are (along, xtrack) in metres: `along` from the threshold in the
direction of `heading_rad` (the direction of take-off and of landing: the aircraft lands over
the threshold and rolls towards the far end at `along = length_m`), `xtrack` positive to the
right of the centreline looking along the heading. They are taken in the East-North-Up frame
of the threshold (`guidance.frames.LocalFrame`), flat over a runway's few kilometres.

The touchdown zone is the FAA's (Pilot/Controller Glossary, "touchdown zone": the first
3,000 ft = 914 m of the runway from the threshold), cut to the first third of a shorter
runway, the usual operator rule when 3,000 ft would leave too little to stop in; it starts at
`TDZ_START_M` = 150 m (500 ft), where the first touchdown-zone marking is painted
(FAA AC 150/5340-1, runway markings): a touchdown before it is short.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

from guidance.frames import LocalFrame

#: Start of the touchdown zone from the threshold (m): the first TDZ marking, 500 ft.
TDZ_START_M = 150.0
#: Longest touchdown zone (m): the FAA's first 3,000 ft of the runway.
TDZ_LENGTH_MAX_M = 914.4
#: Runway width when none is given (m): ICAO Annex 14's minimum width for a code number 3
#: runway (field length 1,200-1,800 m) and code letter A-B (span up to 24 m; ours 16.8 m).
DEFAULT_WIDTH_M = 30.0


@dataclass(frozen=True)
class Runway:
    """A runway: landing threshold (geodetic degrees, elevation m), true heading of take-off
    and landing (rad from north, clockwise), length from the threshold (m) and width (m)."""

    threshold_lat_deg: float
    threshold_lon_deg: float
    elevation_m: float
    heading_rad: float
    length_m: float
    width_m: float = DEFAULT_WIDTH_M

    def __post_init__(self) -> None:
        values = (self.threshold_lat_deg, self.threshold_lon_deg, self.elevation_m,
                  self.heading_rad, self.length_m, self.width_m)
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"runway: every field must be finite, got {values}")
        if not (-90.0 <= self.threshold_lat_deg <= 90.0):
            raise ValueError(f"runway: threshold_lat_deg {self.threshold_lat_deg} outside "
                             "-90..90")
        if self.length_m <= 0.0 or self.width_m <= 0.0:
            raise ValueError(f"runway: length_m {self.length_m} and width_m {self.width_m} "
                             "must be positive")

    @cached_property
    def frame(self) -> LocalFrame:
        """The ENU frame at the threshold (origin at the runway's elevation), made once."""
        return LocalFrame(self.threshold_lat_deg, self.threshold_lon_deg, self.elevation_m)

    @property
    def unit_en(self) -> tuple[float, float]:
        """Unit vector (east, north) along the heading."""
        return math.sin(self.heading_rad), math.cos(self.heading_rad)

    def along_xtrack_m(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        """(along, xtrack) of a point, metres: along from the threshold in the heading's
        direction, xtrack positive right of the centreline."""
        e, n, _ = self.frame.to_enu(lat_deg, lon_deg, self.elevation_m)
        return self.along_xtrack_of_en(float(e), float(n))

    def along_xtrack_of_en(self, east_m: float, north_m: float) -> tuple[float, float]:
        """(along, xtrack) of a point given in the threshold's ENU frame (m)."""
        s, c = self.unit_en
        return east_m * s + north_m * c, east_m * c - north_m * s

    def en_of(self, along_m: float, xtrack_m: float) -> tuple[float, float]:
        """(east, north) in the threshold's ENU frame of a runway position (m)."""
        s, c = self.unit_en
        return along_m * s + xtrack_m * c, along_m * c - xtrack_m * s

    def geodetic_of(self, along_m: float, xtrack_m: float = 0.0,
                    height_m: float = 0.0) -> tuple[float, float, float]:
        """(lat_deg, lon_deg, alt_m MSL) of a runway position at `height_m` above the runway."""
        e, n = self.en_of(along_m, xtrack_m)
        lat, lon, _ = self.frame.to_geodetic(e, n, 0.0)
        return lat, lon, self.elevation_m + height_m

    def touchdown_zone_m(self) -> tuple[float, float]:
        """(first, last) distance from the threshold of the touchdown zone (m): from
        `TDZ_START_M` to the first 3,000 ft or the first third of the runway, the shorter."""
        return TDZ_START_M, max(TDZ_START_M, min(TDZ_LENGTH_MAX_M, self.length_m / 3.0))

    def on_runway(self, along_m: float, xtrack_m: float) -> bool:
        """Whether a point is on the paved surface (between threshold and end, within half
        the width of the centreline)."""
        return 0.0 <= along_m <= self.length_m and abs(xtrack_m) <= 0.5 * self.width_m
