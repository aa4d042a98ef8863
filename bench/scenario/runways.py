"""Runways (`[[runways]]`), the `runway` of a TOW or an LW, and the `[flight]` table that says
whether the take-off and the landing are flown (issue #15).

A runway is a threshold (a position as a waypoint's), an elevation (m MSL), a true heading (the
direction of take-off and landing from the threshold, deg) and a length and width (m). A TOW or
an LW may name one (`runway = "ID"`, within MAX_RUNWAY_OFFSET_KM of it); with `[flight]
takeoff` (`landing`) on, a TOW (LW) that names none gets a derived runway: threshold at the
waypoint, elevation `field_elevation_m`, DERIVED_RUNWAY_LENGTH_M long, heading along the
mission's likely first (last) leg, known before planning:
- at a TOW, the bearing from the TOW to the centroid of the waypoints of the subsets that may
  follow the TOW's subset (its `successors`);
- at an LW, the direction of travel at the LW when coming from the centroid of the waypoints of
  the subsets that have the LW's subset among their successors (the geodesic azimuth from the
  LW to that centroid, plus 180°).
The centroid is the mean east / north of those waypoints in the mission's ENU frame, put back
on the ellipsoid (`bench.scenario.positions`); bearings are geodesic azimuths on WGS84 at the
threshold (pymap3d's Vincenty). The numbers of these tables are fixed: a range `[min, max]` is
refused (nothing here is drawn per seed)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from pymap3d import vincenty

from aircraft.units import MPS_PER_KT
from bench.errors import ScenarioError
from bench.scenario.limits import (
    DEFAULT_RUNWAY_WIDTH_M,
    DERIVED_RUNWAY_LENGTH_M,
    FLIGHT_CLIMB_OUT_AGL_M,
    FLIGHT_CROSSWIND_LIMIT_KT,
    FLIGHT_GLIDE_PATH_DEG,
    FLIGHT_PATTERN_AGL_M,
    MAX_RUNWAY_OFFSET_KM,
    MIN_CENTROID_DISTANCE_M,
    RUNWAY_ELEVATION_M,
    RUNWAY_LENGTH_M,
    RUNWAY_WIDTH_M,
    great_circle_m,
)
from bench.scenario.positions import Position, enu_to_lat_lon
from bench.scenario.spec import FlightSpec, RunwaySpec, SubsetSpec, WaypointSpec
from bench.scenario.toml_table import Table, unknown_key
from guidance.frames import LocalFrame
from guidance.takeoff import Runway

RUNWAY_KEYS = ("id", "elevation_m", "heading_deg", "length_m", "width_m")
"""The keys of a `[[runways]]` entry besides its position (all required but `width_m`)."""
FLIGHT_KEYS = ("takeoff", "landing", "field_elevation_m", "climb_out_agl_m", "pattern_agl_m",
               "glide_path_deg", "crosswind_limit_kt")
"""The keys of `[flight]`, all optional."""
RUNWAY_TYPES = ("TOW", "LW")
"""The waypoint types that may name a runway."""
DERIVED_PREFIX = "derived:"
"""A derived runway's id is this and its waypoint's id (an explicit runway may not take it)."""


def _fixed(t: Table, key: str, bounds: tuple[float, float], unit: str, *,
           default: Any = ..., upper_open: bool = False) -> float:
    """A number of `t` within `bounds` (the upper one excluded with `upper_open`); a range
    `[min, max]` is refused."""
    if isinstance(t.data.get(key), list):
        raise ScenarioError(t.path, t._key(key), "a range [min, max] is not allowed here: "
                            "runways and [flight] are fixed, not drawn per seed")
    lo, hi = bounds
    if upper_open:
        return t.get(key, float, default=default, check=lambda v: lo <= v < hi,
                     why=f"outside [{lo:g}, {hi:g}) {unit}")
    return t.get(key, float, default=default, check=lambda v: lo <= v <= hi,
                 why=f"outside {lo:g}..{hi:g} {unit}")


def guidance_runway(r: RunwaySpec) -> Runway:
    """The runway as guidance's take-off takes it (`guidance.takeoff.Runway`: threshold deg,
    elevation m, true heading rad, length m)."""
    return Runway(r.lat_deg, r.lon_deg, r.elevation_m, r.heading_rad, r.length_m)


def parse_flight(p: str, top: Table) -> FlightSpec:
    """`[flight]` (absent: FlightSpec(), today's airborne start and end)."""
    t = Table(p, "flight", top.get("flight", dict, default={}))
    t.expect(FLIGHT_KEYS)
    d = FlightSpec()
    out = FlightSpec(
        takeoff=t.get("takeoff", bool, default=d.takeoff),
        landing=t.get("landing", bool, default=d.landing),
        field_elevation_m=_fixed(t, "field_elevation_m", RUNWAY_ELEVATION_M, "m MSL",
                                 default=d.field_elevation_m),
        climb_out_agl_m=_fixed(t, "climb_out_agl_m", FLIGHT_CLIMB_OUT_AGL_M, "m",
                               default=d.climb_out_agl_m),
        pattern_agl_m=_fixed(t, "pattern_agl_m", FLIGHT_PATTERN_AGL_M, "m",
                             default=d.pattern_agl_m),
        glide_path_deg=_fixed(t, "glide_path_deg", FLIGHT_GLIDE_PATH_DEG, "deg",
                              default=d.glide_path_deg),
        crosswind_limit_mps=MPS_PER_KT * _fixed(
            t, "crosswind_limit_kt", FLIGHT_CROSSWIND_LIMIT_KT, "kt",
            default=d.crosswind_limit_mps / MPS_PER_KT))
    t.done()
    return out


def make_runway(rid: str, lat_deg: float, lon_deg: float, elevation_m: float,
                heading_deg: float, length_m: float, width_m: float, frame: LocalFrame, *,
                derived: bool = False) -> RunwaySpec:
    """A runway with its threshold and far end in deg and in the mission frame (m)."""
    end_lat, end_lon = (float(v) for v in vincenty.vreckon(lat_deg, lon_deg, length_m,
                                                           heading_deg))
    e, n, _ = frame.to_enu(lat_deg, lon_deg, 0.0)
    end_e, end_n, _ = frame.to_enu(end_lat, end_lon, 0.0)
    return RunwaySpec(id=rid, lat_deg=lat_deg, lon_deg=lon_deg, east_m=float(e),
                      north_m=float(n), elevation_m=elevation_m, heading_deg=heading_deg,
                      length_m=length_m, width_m=width_m, end_lat_deg=end_lat,
                      end_lon_deg=end_lon, end_east_m=float(end_e), end_north_m=float(end_n),
                      derived=derived)


def parse_runways(p: str, tables: Sequence[Table], position: Position,
                  frame: LocalFrame) -> list[RunwaySpec]:
    """The `[[runways]]` tables (ids unique and not a derived runway's)."""
    out = []
    seen: set[str] = set()
    for t in tables:
        t.expect(RUNWAY_KEYS, required=RUNWAY_KEYS[:-1], position=True)
        rid = t.get("id", str)
        if rid in seen:
            raise ScenarioError(p, f"{t.where}.id", f"duplicate id {rid!r}")
        if rid.startswith(DERIVED_PREFIX):
            raise ScenarioError(p, f"{t.where}.id", f"{rid!r}: ids starting with "
                                f"{DERIVED_PREFIX!r} are those of derived runways")
        seen.add(rid)
        lat, lon = position(t)
        elevation = _fixed(t, "elevation_m", RUNWAY_ELEVATION_M, "m MSL")
        heading = _fixed(t, "heading_deg", (0.0, 360.0), "deg (true)", upper_open=True)
        length = _fixed(t, "length_m", RUNWAY_LENGTH_M, "m")
        width = _fixed(t, "width_m", RUNWAY_WIDTH_M, "m", default=DEFAULT_RUNWAY_WIDTH_M)
        t.done()
        out.append(make_runway(rid, lat, lon, elevation, heading, length, width, frame))
    return out


def read_runway_ref(t: Table, wtype: str) -> str | None:
    """A waypoint table's `runway` (None if absent); only a TOW or an LW has one."""
    ref = t.get("runway", str, default=None)
    if ref is not None and wtype not in RUNWAY_TYPES:
        raise ScenarioError(t.path, t._key("runway"), f"{wtype} waypoints have no runway "
                            "(only a TOW or an LW names one)")
    return ref


def _bearing_deg(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    """Geodesic azimuth at point 1 towards point 2, deg in [0, 360)."""
    az = float(vincenty.vdist(lat1, lon1, lat2, lon2)[1]) % 360.0
    return 0.0 if az >= 360.0 else az


def derived_heading_deg(p: str, where: str, w: WaypointSpec, others: Sequence[WaypointSpec],
                        frame: LocalFrame, *, towards: bool, what: str) -> float:
    """The heading of the runway derived at `w`: towards the centroid of `others` (a TOW's)
    or coming from it (an LW's); `what` names `others` in errors."""
    if not others:
        raise ScenarioError(p, where, f"no runway, and none can be derived: {what} hold no "
                            "waypoint (give `runway`)")
    en = [frame.to_enu(o.lat_deg, o.lon_deg, 0.0) for o in others]
    c_lat, c_lon = enu_to_lat_lon(frame, sum(float(v[0]) for v in en) / len(en),
                                  sum(float(v[1]) for v in en) / len(en))
    if great_circle_m(w.lat_deg, w.lon_deg, c_lat, c_lon) < MIN_CENTROID_DISTANCE_M:
        raise ScenarioError(p, where, f"no runway, and none can be derived: the centroid of "
                            f"{what} is at {w.id} itself (give `runway`)")
    to_centroid = _bearing_deg(w.lat_deg, w.lon_deg, c_lat, c_lon)
    heading = to_centroid if towards else (to_centroid + 180.0) % 360.0
    return 0.0 if heading >= 360.0 else heading


def _neighbours(w: WaypointSpec, subsets: Sequence[SubsetSpec],
                by_id: dict[str, WaypointSpec], *, following: bool) -> tuple[list, str]:
    """The waypoints of the subsets that may follow `w`'s subset (`following`) or that it may
    follow, without `w`; and a phrase naming those subsets."""
    own = next(s for s in subsets if w.id in s.nodes)
    if following:
        chosen = [s for s in subsets if s.id in own.successors]
        what = f"the successors of subset {own.id!r}"
    else:
        chosen = [s for s in subsets if own.id in s.successors]
        what = f"the subsets that {own.id!r} succeeds"
    return [by_id[n] for s in chosen for n in s.nodes if n != w.id], what


def resolve_runways(p: str, waypoints: Sequence[WaypointSpec], refs: dict[str, str],
                    subsets: Sequence[SubsetSpec], runways: Sequence[RunwaySpec],
                    flight: FlightSpec, frame: LocalFrame
                    ) -> tuple[tuple[RunwaySpec, ...], tuple[tuple[str, str], ...]]:
    """Every runway (the file's, then the derived ones) and (waypoint id, runway id) of each
    TOW / LW with one. `refs`: waypoint id -> the runway it names. A named runway must exist
    and lie within MAX_RUNWAY_OFFSET_KM of its waypoint."""
    by_rid = {r.id: r for r in runways}
    by_wid = {w.id: w for w in waypoints}
    out = list(runways)
    pairs = []
    for i, w in enumerate(waypoints):
        if w.type not in RUNWAY_TYPES:
            continue
        where = f"waypoints[{i}]"
        ref = refs.get(w.id)
        if ref is not None:
            if ref not in by_rid:
                near = unknown_key(ref, by_rid).removeprefix("unknown key")
                raise ScenarioError(p, f"{where}.runway", f"{ref!r} names no runway{near}")
            r = by_rid[ref]
            d_km = great_circle_m(w.lat_deg, w.lon_deg, r.lat_deg, r.lon_deg) / 1e3
            if d_km > MAX_RUNWAY_OFFSET_KM:
                raise ScenarioError(p, f"{where}.runway", f"runway {ref!r} is {d_km:.1f} km "
                                    f"from {w.id}, beyond {MAX_RUNWAY_OFFSET_KM:g} km")
            pairs.append((w.id, ref))
            continue
        is_tow = w.type == "TOW"
        if not (flight.takeoff if is_tow else flight.landing):
            continue
        others, what = _neighbours(w, subsets, by_wid, following=is_tow)
        heading = derived_heading_deg(p, where, w, others, frame, towards=is_tow, what=what)
        r = make_runway(f"{DERIVED_PREFIX}{w.id}", w.lat_deg, w.lon_deg,
                        flight.field_elevation_m, heading, DERIVED_RUNWAY_LENGTH_M,
                        DEFAULT_RUNWAY_WIDTH_M, frame, derived=True)
        out.append(r)
        pairs.append((w.id, r.id))
    return tuple(out), tuple(pairs)


def check_heights(p: str, waypoints: Sequence[WaypointSpec], added: Sequence[tuple[str, Any]],
                  runways: Sequence[RunwaySpec], pairs: Sequence[tuple[str, str]],
                  flight: FlightSpec) -> None:
    """With take-off or landing flown: every waypoint (those of the file, `waypoints[i]`, and
    `added` = (key path, waypoint) of those events add) at least `climb_out_agl_m` above the
    highest runway in use (the TOW's with take-off, the LWs' with landing), and, with landing,
    each LW at least `pattern_agl_m` above its own runway (the approach descends from it)."""
    if not (flight.takeoff or flight.landing):
        return
    by_rid = {r.id: r for r in runways}
    types = {w.id: w.type for w in waypoints}
    used = [(wid, by_rid[rid]) for wid, rid in pairs
            if (types[wid] == "TOW" and flight.takeoff) or (types[wid] == "LW" and flight.landing)]
    if not used:
        return
    top_wid, top = max(used, key=lambda u: u[1].elevation_m)
    floor_m = top.elevation_m + flight.climb_out_agl_m
    every: list[tuple[str, Any]] = [(f"waypoints[{i}]", w) for i, w in enumerate(waypoints)]
    for where, w in (*every, *added):
        if w.alt_m < floor_m:
            raise ScenarioError(p, f"{where}.alt_m", f"{w.alt_m:g} m is below {floor_m:g} m: "
                                f"[flight] climb_out_agl_m {flight.climb_out_agl_m:g} m above "
                                f"the highest runway in use, {top.id!r} of {top_wid} "
                                f"({top.elevation_m:g} m)")
    if not flight.landing:
        return
    runway_of = dict(pairs)
    for where, w in every:
        if w.type != "LW":
            continue
        r = by_rid[runway_of[w.id]]
        need = r.elevation_m + flight.pattern_agl_m
        if w.alt_m < need:
            raise ScenarioError(p, f"{where}.alt_m", f"{w.alt_m:g} m is below {need:g} m: "
                                f"[flight] pattern_agl_m {flight.pattern_agl_m:g} m above its "
                                f"runway {r.id!r} ({r.elevation_m:g} m), where the approach "
                                "starts")


def added_waypoints(events: Sequence[Any]) -> list[tuple[str, Any]]:
    """(key path, waypoint) of the waypoints the events add (a new objective's entry and exit
    points), for `check_heights`."""
    out = []
    for j, e in enumerate(events):
        for side in ("entry", "exit"):
            for k, w in enumerate(getattr(e, side, ())):
                out.append((f"events[{j}].{side}[{k}]", w))
    return out

