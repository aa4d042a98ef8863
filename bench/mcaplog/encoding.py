"""Canonical JSON encoding of messages and conversions of simulated time.

Canonical means: keys sorted, no whitespace, floats in Python's shortest round-trip form
(`repr`), NaN and infinities refused. The same message therefore always gives the same bytes,
which is what makes two runs with one seed produce byte-identical logs.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

from bench.mcaplog.errors import MessageValidationError

NS_PER_S = 1_000_000_000


def seconds_to_ns(t_s: float) -> int:
    """Simulated time in seconds -> integer nanoseconds (rounded to the nearest ns)."""
    if isinstance(t_s, bool) or not isinstance(t_s, int | float) or not math.isfinite(t_s):
        raise ValueError(f"simulated time must be a finite number of seconds, got {t_s!r}")
    if t_s < 0:
        raise ValueError(f"simulated time must be >= 0 s, got {t_s!r} s")
    return int(t_s) * NS_PER_S + round((t_s - int(t_s)) * NS_PER_S)


def ns_to_seconds(t_ns: int) -> float:
    """Integer nanoseconds -> seconds (float)."""
    return t_ns / NS_PER_S


def ns_to_timestamp(t_ns: int) -> dict[str, int]:
    """Integer nanoseconds -> Foxglove `time` object `{sec, nsec}`."""
    sec, nsec = divmod(int(t_ns), NS_PER_S)
    return {"sec": sec, "nsec": nsec}


def _plain(value: Any) -> Any:
    """`json.dumps` hook: numpy scalars and arrays (anything with `tolist`) become plain Python."""
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        return tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def _find_bad(value: Any, path: str) -> tuple[str, str] | None:
    """Locate the first value that canonical JSON refuses: (field path, reason)."""
    if isinstance(value, float) and not math.isfinite(value):
        return path, f"non-finite number {value!r} (JSON has no NaN or infinity)"
    if isinstance(value, Mapping):
        for key, item in value.items():
            if not isinstance(key, str):
                return path, f"key {key!r} is not a string"
            found = _find_bad(item, f"{path}/{key}" if path else key)
            if found:
                return found
        return None
    if isinstance(value, list | tuple):
        for i, item in enumerate(value):
            found = _find_bad(item, f"{path}/{i}" if path else str(i))
            if found:
                return found
        return None
    if value is None or isinstance(value, str | int | float):
        return None
    try:
        return _find_bad(_plain(value), path)
    except TypeError as exc:
        return path, str(exc)


def encode_message(topic: str, message: Mapping[str, Any]) -> bytes:
    """Canonical UTF-8 JSON bytes of `message`; raises MessageValidationError naming the field."""
    try:
        text = json.dumps(
            message,
            sort_keys=True,
            separators=(",", ":"),
            ensure_ascii=False,
            allow_nan=False,
            default=_plain,
        )
    except (TypeError, ValueError) as exc:
        field, reason = _find_bad(message, "") or ("", str(exc))
        raise MessageValidationError(topic, field, reason) from None
    return text.encode("utf-8")


def decode_message(data: bytes) -> Any:
    """Bytes of one JSON message -> Python object."""
    return json.loads(data)


def canonical_json(value: Any) -> str:
    """Canonical JSON text of any value (used for GeoJSON strings embedded in messages)."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False,
                      allow_nan=False, default=_plain)
