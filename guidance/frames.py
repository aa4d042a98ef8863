"""Local tangent-plane (ENU) frames for guidance, through pymap3d on the WGS84 ellipsoid.

Each leg is tracked in the East-North-Up frame centred at its start waypoint: over legs of up
to a few hundred km the horizontal ENU coordinates stay within metres of the geodesic, the
straight ENU segment is the path the aircraft flies, and the laws stay planar and cheap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pymap3d
from pymap3d.ellipsoid import Ellipsoid

WGS84 = Ellipsoid.from_name("wgs84")  # built once: pymap3d would rebuild it on every call


@dataclass(frozen=True)
class LocalFrame:
    """ENU frame at a geodetic origin (degrees, metres above the ellipsoid)."""

    lat0_deg: float
    lon0_deg: float
    h0_m: float = 0.0
    _origin_ecef: tuple[float, float, float] = field(init=False, repr=False, compare=False)
    _rows: tuple[tuple[float, float, float], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # The ECEF origin and the ECEF->ENU rotation are fixed per frame: computed once, so that
        # a per-tick conversion is one pymap3d geodetic->ECEF call and a 3x3 product.
        x0, y0, z0 = pymap3d.geodetic2ecef(self.lat0_deg, self.lon0_deg, self.h0_m, WGS84,
                                           deg=True)
        phi, lam = math.radians(self.lat0_deg), math.radians(self.lon0_deg)
        sp, cp, sl, cl = math.sin(phi), math.cos(phi), math.sin(lam), math.cos(lam)
        rows = ((-sl, cl, 0.0), (-sp * cl, -sp * sl, cp), (cp * cl, cp * sl, sp))
        object.__setattr__(self, "_origin_ecef", (float(x0), float(y0), float(z0)))
        object.__setattr__(self, "_rows", rows)

    def to_enu(self, lat_deg: float, lon_deg: float, h_m: float) -> np.ndarray:
        """Geodetic point -> (east, north, up) in metres (same as pymap3d.geodetic2enu)."""
        x, y, z = pymap3d.geodetic2ecef(lat_deg, lon_deg, h_m, WGS84, deg=True)
        x0, y0, z0 = self._origin_ecef
        dx, dy, dz = float(x) - x0, float(y) - y0, float(z) - z0
        return np.array([r[0] * dx + r[1] * dy + r[2] * dz for r in self._rows])

    def to_geodetic(self, east_m: float, north_m: float, up_m: float) -> tuple[float, float, float]:
        """(east, north, up) -> (lat_deg, lon_deg, h_m)."""
        lat, lon, h = pymap3d.enu2geodetic(east_m, north_m, up_m, self.lat0_deg, self.lon0_deg,
                                           self.h0_m, WGS84, deg=True)
        return float(lat), float(lon), float(h)

    def vector_to_enu(self, east: float, north: float, up: float, *, at_lat_deg: float,
                      at_lon_deg: float) -> np.ndarray:
        """A vector given in the local ENU axes of another point -> this frame's axes.

        The axes of two tangent planes differ by the meridian convergence (about 0.9 deg
        100 km east of the origin at 45 deg latitude), so velocities must be rotated."""
        u, v, w = pymap3d.enu2uvw(east, north, up, at_lat_deg, at_lon_deg, deg=True)
        return np.array([r[0] * u + r[1] * v + r[2] * w for r in self._rows])
