"""Builders of the Foxglove messages we log: LocationFix (track), GeoJSON (map), Log (events).

Field names and enums are those of Foxglove's published schemas (`schemas/foxglove.*.json`).
GeoJSON positions are [longitude, latitude] in degrees (RFC 7946, section 3.1.1).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from enum import IntEnum
from typing import Any

from bench.mcaplog.encoding import canonical_json, ns_to_timestamp, seconds_to_ns

WGS84_MEAN_RADIUS_M = 6_371_008.8  # mean Earth radius R1 of WGS84 (IUGG), m


class LogLevel(IntEnum):
    """foxglove.LogLevel."""

    UNKNOWN = 0
    DEBUG = 1
    INFO = 2
    WARNING = 3
    ERROR = 4
    FATAL = 5


class PositionCovarianceType(IntEnum):
    """foxglove.PositionCovarianceType."""

    UNKNOWN = 0
    APPROXIMATED = 1
    DIAGONAL_KNOWN = 2
    KNOWN = 3


def location_fix(
    t_s: float,
    lat_deg: float,
    lon_deg: float,
    alt_m: float,
    *,
    frame_id: str = "wgs84",
    covariance_m2: Sequence[float] | None = None,
    covariance_type: PositionCovarianceType = PositionCovarianceType.UNKNOWN,
    heading_rad: float | None = None,
) -> dict[str, Any]:
    """A foxglove.LocationFix; covariance is ENU row-major (9 numbers), zeros when unknown."""
    covariance = [0.0] * 9 if covariance_m2 is None else [float(c) for c in covariance_m2]
    if len(covariance) != 9:
        raise ValueError(f"position covariance needs 9 numbers (3x3 ENU), got {len(covariance)}")
    fix: dict[str, Any] = {
        "timestamp": ns_to_timestamp(seconds_to_ns(t_s)),
        "frame_id": frame_id,
        "latitude": float(lat_deg),
        "longitude": float(lon_deg),
        "altitude": float(alt_m),
        "position_covariance": covariance,
        "position_covariance_type": int(covariance_type),
    }
    if heading_rad is not None:
        fix["heading"] = float(heading_rad)
    return fix


def log_message(
    t_s: float,
    level: LogLevel,
    message: str,
    *,
    name: str = "bench",
    file: str = "",
    line: int = 0,
) -> dict[str, Any]:
    """A foxglove.Log: an event or alarm at simulated time `t_s`."""
    return {
        "timestamp": ns_to_timestamp(seconds_to_ns(t_s)),
        "level": int(LogLevel(level)),
        "message": message,
        "name": name,
        "file": file,
        "line": int(line),
    }


def geojson_message(feature_collection: Mapping[str, Any]) -> dict[str, Any]:
    """A foxglove.GeoJSON carrying `feature_collection` as canonical JSON text."""
    return {"geojson": canonical_json(feature_collection)}


def path_features(
    waypoints: Sequence[tuple[str, float, float]],
    *,
    name: str = "plan",
) -> dict[str, Any]:
    """FeatureCollection of a path: one LineString through the waypoints and one Point each.

    `waypoints` are (id, lat_deg, lon_deg) in flying order.
    """
    line = [[float(lon), float(lat)] for _, lat, lon in waypoints]
    features: list[dict[str, Any]] = [{
        "type": "Feature",
        "geometry": {"type": "LineString", "coordinates": line},
        "properties": {"name": name},
    }]
    features += [{
        "type": "Feature",
        "geometry": {"type": "Point", "coordinates": [float(lon), float(lat)]},
        "properties": {"name": wp_id},
    } for wp_id, lat, lon in waypoints]
    return {"type": "FeatureCollection", "features": features}


def circle_ring(
    lat_deg: float, lon_deg: float, radius_m: float, *, vertices: int = 72
) -> list[list[float]]:
    """Closed [lon, lat] ring approximating a circle of `radius_m` on a spherical Earth.

    Each vertex is the destination point at distance `radius_m` along bearing -360°·k/vertices
    (great-circle direct problem on a sphere of the WGS84 mean radius), so that the ring runs
    counter-clockwise as RFC 7946 (section 3.1.6) asks of an exterior ring.
    """
    if radius_m <= 0:
        raise ValueError(f"danger-zone radius must be > 0 m, got {radius_m} m")
    lat1, lon1 = math.radians(lat_deg), math.radians(lon_deg)
    delta = radius_m / WGS84_MEAN_RADIUS_M
    ring = []
    for k in range(vertices):
        bearing = -2.0 * math.pi * k / vertices
        lat2 = math.asin(math.sin(lat1) * math.cos(delta)
                         + math.cos(lat1) * math.sin(delta) * math.cos(bearing))
        lon2 = lon1 + math.atan2(math.sin(bearing) * math.sin(delta) * math.cos(lat1),
                                 math.cos(delta) - math.sin(lat1) * math.sin(lat2))
        lon2_deg = (math.degrees(lon2) + 540.0) % 360.0 - 180.0
        ring.append([lon2_deg, math.degrees(lat2)])
    ring.append(list(ring[0]))  # a GeoJSON linear ring is closed (RFC 7946, 3.1.6)
    return ring


def danger_zone_features(
    zones: Iterable[tuple[str, float, float, float]], *, vertices: int = 72
) -> dict[str, Any]:
    """FeatureCollection of danger zones given as (id, lat_deg, lon_deg, radius_m).

    Each zone is a Polygon (its ground footprint) with `name` and `radius_m` properties.
    """
    features = [{
        "type": "Feature",
        "geometry": {"type": "Polygon",
                     "coordinates": [circle_ring(lat, lon, radius, vertices=vertices)]},
        "properties": {"name": zone_id, "radius_m": float(radius)},
    } for zone_id, lat, lon, radius in zones]
    return {"type": "FeatureCollection", "features": features}
