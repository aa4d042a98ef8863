"""Typed access to one parsed TOML table: every read names the file and key path of a defect,
and `done()` rejects the keys nobody read."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from bench.errors import ScenarioError
from bench.scenario.limits import MAX_TIME_S

Rule = tuple[Callable[[Any], bool], str]
"""A value check and the reason given when it fails."""

POSITIVE: Rule = (lambda v: v > 0, "must be positive")
NON_NEGATIVE: Rule = (lambda v: v >= 0, "must be >= 0")
LATITUDE: Rule = (lambda v: -90 <= v <= 90, "latitude outside -90..90 deg")
LONGITUDE: Rule = (lambda v: -180 <= v <= 360, "longitude outside -180..360 deg")


class Table:
    """Typed access to one TOML table, recording which keys were used."""

    def __init__(self, path: str, where: str, data: Any):
        if not isinstance(data, dict):
            raise ScenarioError(path, where or "(top level)", "expected a table")
        self.path, self.where, self.data, self.used = path, where, data, set()

    def _key(self, key: str) -> str:
        return f"{self.where}.{key}" if self.where else key

    def get(self, key: str, kind: type | tuple, *, default: Any = ..., check=None,
            why: str = "") -> Any:
        """The value of `key` of type `kind` (an int is accepted as a float), else `default`;
        `check(value)` false raises with `why`."""
        self.used.add(key)
        if key not in self.data:
            if default is ...:
                raise ScenarioError(self.path, self._key(key), "missing")
            return default
        value = self.data[key]
        kinds = kind if isinstance(kind, tuple) else (kind,)
        if float in kinds and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if isinstance(value, bool) and bool not in kinds:
            raise ScenarioError(self.path, self._key(key),
                                f"expected {_names(kinds)}, got a boolean")
        if not isinstance(value, kinds):
            raise ScenarioError(self.path, self._key(key),
                                f"expected {_names(kinds)}, got {type(value).__name__}")
        if isinstance(value, float) and not math.isfinite(value):
            raise ScenarioError(self.path, self._key(key), "must be finite")
        if check is not None and not check(value):
            raise ScenarioError(self.path, self._key(key), f"{value!r}: {why}")
        return value

    def window(self, key: str) -> tuple[float, float]:
        """An optional `[open_s, close_s]` window, s; (-inf, inf) when absent."""
        value = self.get(key, list, default=None)
        if value is None:
            return (-math.inf, math.inf)
        if len(value) != 2 or not all(isinstance(v, int | float) and not isinstance(v, bool)
                                      for v in value):
            raise ScenarioError(self.path, self._key(key), "expected [open_s, close_s]")
        lo, hi = float(value[0]), float(value[1])
        for i, v in enumerate((lo, hi)):
            if not math.isfinite(v):
                raise ScenarioError(self.path, f"{self._key(key)}[{i}]", "must be finite")
            if not 0.0 <= v <= MAX_TIME_S:
                raise ScenarioError(self.path, f"{self._key(key)}[{i}]",
                                    f"{v!r}: outside 0..{MAX_TIME_S:.0f} s (two days, beyond "
                                    "any flight of the aircraft)")
        if hi <= lo:
            raise ScenarioError(self.path, self._key(key),
                                f"window closes ({hi} s) before it opens ({lo} s)")
        return lo, hi

    def strings(self, key: str) -> tuple[str, ...]:
        """A required list of strings."""
        value = self.get(key, list)
        if not all(isinstance(v, str) for v in value):
            raise ScenarioError(self.path, self._key(key), "expected a list of strings")
        return tuple(value)

    def done(self) -> None:
        """Raise on the first (sorted) key that no `get` asked for."""
        unknown = sorted(set(self.data) - self.used)
        if unknown:
            raise ScenarioError(self.path, self._key(unknown[0]), "unknown key")


def _names(kinds: tuple) -> str:
    return " or ".join({float: "a number", int: "an integer", str: "a string", bool: "a boolean",
                        list: "a list", dict: "a table"}.get(k, k.__name__) for k in kinds)


def array(path: str, top: Table, key: str) -> list[Table]:
    """The tables of the optional array of tables `key` of `top`."""
    items = top.get(key, list, default=[])
    return [Table(path, f"{key}[{i}]", item) for i, item in enumerate(items)]
