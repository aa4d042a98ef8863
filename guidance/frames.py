"""Local tangent-plane (ENU) frames for guidance on the WGS84 ellipsoid, with pymap3d's formulas.

Each leg is tracked in the East-North-Up frame centred at its start waypoint: over legs of up
to a few hundred km the horizontal ENU coordinates stay within metres of the geodesic, the
straight ENU segment is the path the aircraft flies, and the laws stay planar and cheap.

A frame's ECEF origin and rotation are fixed, computed once; a conversion per guidance step is
then pymap3d's geodetic->ECEF formula in scalar `math` (the same IEEE operations in the same
order as pymap3d's numpy scalars, so the same bits, at a tenth of the cost) and a 3x3 product.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pymap3d
from pymap3d.ellipsoid import Ellipsoid

WGS84 = Ellipsoid.from_name("wgs84")  # built once: pymap3d would rebuild it on every call
_A_M = WGS84.semimajor_axis
_B_M = WGS84.semiminor_axis
_A2_M2 = _A_M**2  # as pymap3d.geodetic2ecef writes it
_B_OVER_A_SQ = (_B_M / _A_M) ** 2


def _prime_vertical_radius_m(cos_lat: float, sin_lat: float) -> float:
    """Radius of curvature in the prime vertical, a^2 / hypot(a cos(lat), b sin(lat)) (m).
    `abs(complex(x, y))` is C's hypot, the one numpy's (and so pymap3d's) uses; `math.hypot`
    can round the last bit differently."""
    return _A2_M2 / abs(complex(_A_M * cos_lat, _B_M * sin_lat))


def geodetic_to_ecef(lat_deg: float, lon_deg: float, h_m: float) -> tuple[float, float, float]:
    """Geodetic (deg, deg, m above the ellipsoid) -> ECEF (m), as pymap3d.geodetic2ecef."""
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    cp, sp, cl, sl = math.cos(lat), math.sin(lat), math.cos(lon), math.sin(lon)
    n = _prime_vertical_radius_m(cp, sp)
    return (n + h_m) * cp * cl, (n + h_m) * cp * sl, (n * _B_OVER_A_SQ + h_m) * sp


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
        # a per-tick conversion is one geodetic->ECEF formula and a 3x3 product.
        x0, y0, z0 = pymap3d.geodetic2ecef(self.lat0_deg, self.lon0_deg, self.h0_m, WGS84,
                                           deg=True)
        phi, lam = math.radians(self.lat0_deg), math.radians(self.lon0_deg)
        sp, cp, sl, cl = math.sin(phi), math.cos(phi), math.sin(lam), math.cos(lam)
        rows = ((-sl, cl, 0.0), (-sp * cl, -sp * sl, cp), (cp * cl, cp * sl, sp))
        object.__setattr__(self, "_origin_ecef", (float(x0), float(y0), float(z0)))
        object.__setattr__(self, "_rows", rows)

    def to_enu(self, lat_deg: float, lon_deg: float, h_m: float) -> np.ndarray:
        """Geodetic point -> (east, north, up) in metres (same as pymap3d.geodetic2enu)."""
        x, y, z = geodetic_to_ecef(lat_deg, lon_deg, h_m)
        x0, y0, z0 = self._origin_ecef
        dx, dy, dz = x - x0, y - y0, z - z0
        return np.array([r[0] * dx + r[1] * dy + r[2] * dz for r in self._rows])

    def to_en_m(self, lat_deg: float, lon_deg: float, h_m: float) -> tuple[float, float]:
        """(east, north) of `to_enu` as two Python floats (m): the same operations, without
        the array (the flight's per-tick truth)."""
        x, y, z = geodetic_to_ecef(lat_deg, lon_deg, h_m)
        x0, y0, z0 = self._origin_ecef
        dx, dy, dz = x - x0, y - y0, z - z0
        r0, r1, _ = self._rows
        return r0[0] * dx + r0[1] * dy + r0[2] * dz, r1[0] * dx + r1[1] * dy + r1[2] * dz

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
        lat, lon = math.radians(at_lat_deg), math.radians(at_lon_deg)
        u, v, w = _enu_to_ecef_axes(east, north, up, math.cos(lat), math.sin(lat),
                                    math.cos(lon), math.sin(lon))
        return np.array([r[0] * u + r[1] * v + r[2] * w for r in self._rows])

    def horizontal_state(self, lat_deg: float, lon_deg: float, v_east_mps: float,
                         v_north_mps: float) -> tuple[float, float, float, float]:
        """Guidance's per-step conversion: a point on the ellipsoid (h = 0) and a horizontal
        velocity in its local axes -> (east_m, north_m, v_east_mps, v_north_mps) in this frame.
        The same numbers as `to_enu(lat, lon, 0)` and `vector_to_enu(ve, vn, 0, ...)`, sharing
        their sines and cosines."""
        lat, lon = math.radians(lat_deg), math.radians(lon_deg)
        cp, sp, cl, sl = math.cos(lat), math.sin(lat), math.cos(lon), math.sin(lon)
        n = _prime_vertical_radius_m(cp, sp)
        (r0, r1, _), x0 = self._rows, self._origin_ecef
        dx = n * cp * cl - x0[0]  # pymap3d's (n + h) cos(lat) cos(lon) at h = 0, and so on
        dy = n * cp * sl - x0[1]
        dz = n * _B_OVER_A_SQ * sp - x0[2]
        u, v, w = _enu_to_ecef_axes(v_east_mps, v_north_mps, 0.0, cp, sp, cl, sl)
        return (r0[0] * dx + r0[1] * dy + r0[2] * dz, r1[0] * dx + r1[1] * dy + r1[2] * dz,
                r0[0] * u + r0[1] * v + r0[2] * w, r1[0] * u + r1[1] * v + r1[2] * w)


def _enu_to_ecef_axes(east: float, north: float, up: float, cos_lat: float, sin_lat: float,
                      cos_lon: float, sin_lon: float) -> tuple[float, float, float]:
    """A vector in the ENU axes at (lat, lon) -> ECEF axes (pymap3d.enu2uvw's formula)."""
    t = cos_lat * up - sin_lat * north
    w = sin_lat * up + cos_lat * north
    return cos_lon * t - sin_lon * east, sin_lon * t + cos_lon * east, w
