"""Local tangent-plane (ENU) frames for guidance, through pymap3d on the WGS84 ellipsoid.

Each leg is tracked in the East-North-Up frame centred at its start waypoint: over legs of up
to a few hundred km the horizontal ENU coordinates stay within metres of the geodesic, the
straight ENU segment is the path the aircraft flies, and the laws stay planar and cheap.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pymap3d


@dataclass(frozen=True)
class LocalFrame:
    """ENU frame at a geodetic origin (degrees, metres above the ellipsoid)."""

    lat0_deg: float
    lon0_deg: float
    h0_m: float = 0.0

    def to_enu(self, lat_deg: float, lon_deg: float, h_m: float) -> np.ndarray:
        """Geodetic point -> (east, north, up) in metres."""
        e, n, u = pymap3d.geodetic2enu(lat_deg, lon_deg, h_m, self.lat0_deg, self.lon0_deg,
                                       self.h0_m, deg=True)
        return np.array([e, n, u], dtype=float)

    def to_geodetic(self, east_m: float, north_m: float, up_m: float) -> tuple[float, float, float]:
        """(east, north, up) -> (lat_deg, lon_deg, h_m)."""
        lat, lon, h = pymap3d.enu2geodetic(east_m, north_m, up_m, self.lat0_deg, self.lon0_deg,
                                           self.h0_m, deg=True)
        return float(lat), float(lon), float(h)

    def vector_to_enu(self, east: float, north: float, up: float, *, at_lat_deg: float,
                      at_lon_deg: float) -> np.ndarray:
        """A vector given in the local ENU axes of another point -> this frame's axes.

        The axes of two tangent planes differ by the meridian convergence (about 0.9 deg
        100 km east of the origin at 45 deg latitude), so velocities must be rotated."""
        u, v, w = pymap3d.enu2uvw(east, north, up, at_lat_deg, at_lon_deg, deg=True)
        e, n, up_out = pymap3d.uvw2enu(u, v, w, self.lat0_deg, self.lon0_deg, deg=True)
        return np.array([e, n, up_out], dtype=float)
