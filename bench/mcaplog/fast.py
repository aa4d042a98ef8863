"""Encoders of the JSON topics written at a rate (/track, /setpoints, /awareness) straight to
canonical JSON bytes (/state is protobuf: `bench.mcaplog.protobuf`).

Each gives exactly the bytes `encoding.encode_message` gives for the same message (keys sorted,
no whitespace, floats as `repr`), without building a dict and walking it: a %-template of the
sorted fields. A non-finite value is never written: the encoder then falls back to
`encode_message`, which raises `MessageValidationError` naming the field.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

from bench.mcaplog.encoding import NS_PER_S, encode_message, seconds_to_ns
from bench.mcaplog.foxglove_msgs import PositionCovarianceType, location_fix
from bench.mcaplog.schemas import Topic

SETPOINT_FIELDS = ("time_s", "leg_from", "leg_to", "tas_mps", "alt_m", "course_rad",
                   "roll_rad", "xtrack_m")


def _template(fields: tuple[str, ...], strings: tuple[str, ...] = ()) -> tuple[bytes, tuple]:
    """A %-template of `{"field":value,...}` in sorted key order, and the fields in its order;
    string fields take pre-encoded JSON (%s), numbers their repr (%r)."""
    order = tuple(sorted(fields))
    parts = [f'"{k}":{"%s" if k in strings else "%r"}' for k in order]
    return ("{" + ",".join(parts) + "}").encode(), order


_SETPOINT_TEMPLATE, _SETPOINT_ORDER = _template(SETPOINT_FIELDS, strings=("leg_from", "leg_to"))

_TRACK_TEMPLATE = (
    b'{"altitude":%r,"frame_id":"wgs84","heading":%r,"latitude":%r,"longitude":%r,'
    b'"position_covariance":[0.0,0.0,0.0,0.0,0.0,0.0,0.0,0.0,0.0],'
    b'"position_covariance_type":' + str(int(PositionCovarianceType.UNKNOWN)).encode()
    + b',"timestamp":{"nsec":%d,"sec":%d}}')


def encode_track(t_s: float, lat_deg: float, lon_deg: float, alt_m: float,
                 heading_rad: float) -> bytes:
    """The /track message: `location_fix(t_s, lat, lon, alt, heading_rad=...)`, unknown
    covariance, frame wgs84."""
    if not math.isfinite(lat_deg + lon_deg + alt_m + heading_rad):
        return encode_message(Topic.TRACK, location_fix(t_s, lat_deg, lon_deg, alt_m,
                                                        heading_rad=heading_rad))
    sec, nsec = divmod(seconds_to_ns(t_s), NS_PER_S)
    return _TRACK_TEMPLATE % (float(alt_m), float(heading_rad), float(lat_deg), float(lon_deg),
                              nsec, sec)


class SetpointsEncoder:
    """/setpoints messages; the JSON of each leg name is kept, as names repeat for a whole leg."""

    def __init__(self) -> None:
        self._names: dict[str, bytes] = {}

    def _name(self, name: str) -> bytes:
        text = self._names.get(name)
        if text is None:
            text = self._names[name] = json.dumps(name, ensure_ascii=False).encode()
        return text

    def encode(self, t_s: float, leg_from: str, leg_to: str, tas_mps: float, alt_m: float,
               course_rad: float, roll_rad: float, xtrack_m: float) -> bytes:
        """The /setpoints message (bench.Setpoints) of these values."""
        if not math.isfinite(t_s + tas_mps + alt_m + course_rad + roll_rad + xtrack_m):
            return encode_message(Topic.SETPOINTS, {
                "time_s": t_s, "leg_from": leg_from, "leg_to": leg_to, "tas_mps": tas_mps,
                "alt_m": alt_m, "course_rad": course_rad, "roll_rad": roll_rad,
                "xtrack_m": xtrack_m})
        return _SETPOINT_TEMPLATE % (  # the fields' sorted order (_SETPOINT_ORDER; tested)
            float(alt_m), float(course_rad), self._name(leg_from), self._name(leg_to),
            float(roll_rad), float(tas_mps), float(t_s), float(xtrack_m))


#: the numbers of an /awareness message (bench.Awareness), besides its `alarms` list
AWARENESS_NUMBERS = ("time_s", "fuel_est_kg", "fuel_std_kg", "leak_est_kg_s", "leak_std_kg_s",
                     "thrust_deficit_frac", "max_tas_est_mps")
_AWARENESS_KEYS = frozenset((*AWARENESS_NUMBERS, "alarms"))
_AWARENESS_TEMPLATE, _AWARENESS_ORDER = _template((*AWARENESS_NUMBERS, "alarms"),
                                                  strings=("alarms",))


class AwarenessEncoder:
    """/awareness messages (1 Hz); the JSON of each alarm list is kept (the alarms are latched:
    a flight has a few lists). A message that is not the plain one (other keys, a number
    that is not a float, an alarm that is not a string) takes `encode_message`, as does a
    non-finite value, which it refuses naming the field."""

    def __init__(self) -> None:
        self._alarms: dict[tuple, bytes] = {}

    def encode(self, message: Mapping[str, Any]) -> bytes:
        """The canonical JSON of the /awareness `message`."""
        if message.keys() != _AWARENESS_KEYS:
            return encode_message(Topic.AWARENESS, message)
        listed = message["alarms"]
        numbers = [message[k] for k in AWARENESS_NUMBERS]
        if (listed.__class__ not in (list, tuple)
                or any(v.__class__ is not float for v in numbers)
                or not math.isfinite(sum(numbers))):
            return encode_message(Topic.AWARENESS, message)
        alarms = tuple(listed)
        try:
            text = self._alarms.get(alarms)
        except TypeError:  # an unhashable alarm (a list, a dict): not a string
            return encode_message(Topic.AWARENESS, message)
        if text is None:
            if any(a.__class__ is not str for a in alarms):
                return encode_message(Topic.AWARENESS, message)
            text = self._alarms[alarms] = json.dumps(list(alarms), ensure_ascii=False,
                                                     separators=(",", ":")).encode()
        (time_s, fuel, fuel_std, leak, leak_std, deficit, max_tas) = numbers
        return _AWARENESS_TEMPLATE % (  # the sorted order (_AWARENESS_ORDER; tested)
            text, fuel, fuel_std, leak, leak_std, max_tas, deficit, time_s)
