"""Reader for the standard OPTW benchmark text format (Solomon/Cordeau-based instance sets).

Line 1: `k v N t` (N customers); line 2: `D Q` (unused, D often missing); then one line per
vertex, depot 0 first: `i x y d S O C` (Solomon-based sets) or `i x y d S f a list… O C`
(Cordeau-based sets: `a` integers follow `a`), with d the service duration, S the profit and
O, C the window for the start of service (the depot's C is the route's time budget).
The reader is strict: every field is checked and an error names file, line, column and field.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: Travel-time truncation of the literature (decimals): Righini & Salani / Montemanni truncate
#: the Solomon-based sets (c1, c2, r1, r2, rc1, rc2) to 1 decimal, the Cordeau-based `pr` sets
#: (pr01–pr20) to 2; their proven optima assume it.
SOLOMON_DECIMALS = 1
CORDEAU_DECIMALS = 2
#: Largest accepted truncation (decimals): finer than 10⁻⁶ is below the files' own precision.
MAX_DECIMALS = 6
#: Cordeau-based set names: `pr` and a number (pr01 … pr20), optionally after a prefix and `_`.
_CORDEAU_NAME = re.compile(r"(?:^|_)pr\d+$", re.IGNORECASE)
#: Feasibility slack on times (instance time units): absorbs float sums of truncated distances.
TIME_SLACK = 1e-9
#: Column layout of a vertex line: at least `i x y d S O C`; an 8th column is `f`; from 9 on,
#: `f a list… O C` with exactly `a` list entries (Cordeau-based sets).
_SOLOMON_COLUMNS = 7
_CORDEAU_MIN_COLUMNS = 9
_FIELDS = ("i", "x", "y", "d (service)", "S (profit)")


class OptwFormatError(ValueError):
    """A malformed OPTW file: `path`, 1-based `line` and `column` (0: whole line), `field`."""

    def __init__(self, path: str | Path, line: int, field: str, reason: str, column: int = 0):
        where = f"{path}:{line}" + (f":{column}" if column else "")
        super().__init__(f"{where}: {field}: {reason}")
        self.path, self.line, self.column, self.field, self.reason = (
            str(path), line, column, field, reason)


def family_decimals(name: str) -> int:
    """Travel-time decimals of an instance's family from its name: 2 for `pr…`, else 1."""
    return CORDEAU_DECIMALS if _CORDEAU_NAME.search(name) else SOLOMON_DECIMALS


def check_decimals(decimals: int) -> int:
    """The truncation if it is an integer in 0…MAX_DECIMALS, else ValueError naming it."""
    if isinstance(decimals, bool) or not isinstance(decimals, int | np.integer) or not (
            0 <= decimals <= MAX_DECIMALS):
        raise ValueError(f"decimals must be an integer in 0..{MAX_DECIMALS}, got {decimals!r}")
    return int(decimals)


@dataclass(frozen=True)
class OptwInstance:
    """Vertices (depot at index 0): positions, service durations, profits, service windows."""

    name: str
    xy: np.ndarray  # (N+1, 2)
    service: np.ndarray  # (N+1,)
    profit: np.ndarray  # (N+1,)
    open_t: np.ndarray  # (N+1,)
    close_t: np.ndarray  # (N+1,)
    decimals: int = SOLOMON_DECIMALS  # the family's travel-time truncation (family_decimals)

    @property
    def time_budget(self) -> float:
        """The depot's closing time: the route must end by it."""
        return float(self.close_t[0])

    def travel_times(self, *, decimals: int | None = None) -> np.ndarray:
        """Euclidean distances truncated (not rounded) to `decimals` (default: the family's)."""
        dec = check_decimals(self.decimals if decimals is None else decimals)
        d = np.linalg.norm(self.xy[:, None, :] - self.xy[None, :, :], axis=2)
        scale = 10.0**dec
        return np.floor(d * scale) / scale

    def route_score(self, route: list[int], *, decimals: int | None = None) -> tuple[float, bool]:
        """(profit collected, feasible) for depot → route → depot, waiting allowed."""
        tt = self.travel_times(decimals=decimals)
        n = len(self.profit)
        if any(not 0 < v < n for v in route) or len(set(route)) != len(route):
            return float(sum(self.profit[v] for v in route if 0 <= v < n)), False
        t, prev, ok = 0.0, 0, True
        for v in route:
            t = max(t + self.service[prev] + tt[prev, v], self.open_t[v])
            ok &= t <= self.close_t[v] + TIME_SLACK
            prev = v
        t += self.service[prev] + tt[prev, 0]
        ok &= t <= self.time_budget + TIME_SLACK
        return float(sum(self.profit[v] for v in route)), bool(ok)


def _number(path: Path, line: int, col: int, field: str, text: str, *,
            integer: bool = False) -> float:
    """One finite number (an integer when asked) of the file, else OptwFormatError."""
    try:
        x = float(text)
    except ValueError:
        raise OptwFormatError(path, line, field, f"not a number: {text!r}", col) from None
    if not math.isfinite(x):
        raise OptwFormatError(path, line, field, f"must be finite, got {text!r}", col)
    if integer and x != int(x):
        raise OptwFormatError(path, line, field, f"must be an integer, got {text!r}", col)
    return x


def _count(path: Path, line: int, col: int, field: str, text: str) -> int:
    """A non-negative integer field, else OptwFormatError."""
    v = _number(path, line, col, field, text, integer=True)
    if v < 0:
        raise OptwFormatError(path, line, field, f"must be >= 0, got {text}", col)
    return int(v)


def _vertex(path: Path, line: int, k: int, tok: list[str]) -> tuple[float, ...]:
    """(x, y, d, S, O, C) of vertex line `tok`, which must be vertex k."""
    if len(tok) < _SOLOMON_COLUMNS:
        raise OptwFormatError(path, line, "vertex line", f"{len(tok)} columns, need at least "
                              f"{_SOLOMON_COLUMNS} (i x y d S [f a list…] O C)")
    vals = [_number(path, line, c + 1, f, tok[c], integer=c == 0) for c, f in enumerate(_FIELDS)]
    if len(tok) > _SOLOMON_COLUMNS:
        _count(path, line, 6, "f (frequency)", tok[5])
    if len(tok) >= _CORDEAU_MIN_COLUMNS:
        a = _count(path, line, 7, "a (combinations)", tok[6])
        if len(tok) != _CORDEAU_MIN_COLUMNS + a:
            raise OptwFormatError(path, line, "vertex line", f"a = {a} combinations means "
                                  f"{_CORDEAU_MIN_COLUMNS + a} columns, found {len(tok)}")
        for c in range(8, 8 + a):
            _number(path, line, c, "list (combination)", tok[c - 1], integer=True)
    nc = len(tok)
    o = _number(path, line, nc - 1, "O (window open)", tok[-2])
    c = _number(path, line, nc, "C (window close)", tok[-1])
    if int(vals[0]) != k:
        raise OptwFormatError(path, line, "i", f"vertex {k} expected here (vertices 0…N in "
                              f"order), got {tok[0]}", 1)
    for col, f in ((4, "d (service)"), (5, "S (profit)")):
        if vals[col - 1] < 0:
            raise OptwFormatError(path, line, f, f"must be >= 0, got {tok[col - 1]}", col)
    if o < 0:
        raise OptwFormatError(path, line, "O (window open)", f"must be >= 0, got {tok[-2]}",
                              nc - 1)
    if c < o:
        raise OptwFormatError(path, line, "C (window close)", f"window [{tok[-2]}, {tok[-1]}] "
                              "is reversed (close before open)", nc)
    return (vals[1], vals[2], vals[3], vals[4], o, c)


def read_optw(path: str | Path) -> OptwInstance:
    """Parse an OPTW instance file strictly; any defect raises OptwFormatError (file, line)."""
    path = Path(path)
    try:
        text = path.read_text()
    except UnicodeDecodeError as exc:
        raise OptwFormatError(path, 1, "file", f"not a text file ({exc.reason})") from None
    numbered = [(i + 1, ln.split()) for i, ln in enumerate(text.splitlines()) if ln.strip()]
    if not numbered:
        raise OptwFormatError(path, 1, "file", "empty (need 'k v N t', 'D Q' and the vertices)")
    line, head = numbered[0]
    if len(head) != 4:
        raise OptwFormatError(path, line, "header", f"need 4 numbers 'k v N t', got "
                              f"{len(head)}: {' '.join(head)!r}")
    for c, (f, tok) in enumerate(zip(("k", "v", "N (customers)", "t"), head, strict=True)):
        _number(path, line, c + 1, f, tok, integer=c == 2)
    n = int(float(head[2]))
    if n < 1:
        raise OptwFormatError(path, line, "N (customers)", f"must be >= 1, got {head[2]}", 3)
    if len(numbered) < 2:
        raise OptwFormatError(path, line, "file", "ends after the header (need 'D Q' and the "
                              "vertices)")
    line, dq = numbered[1]
    if not 1 <= len(dq) <= 2:
        raise OptwFormatError(path, line, "D Q", f"need 1 or 2 numbers, got {len(dq)}")
    for c, tok in enumerate(dq):
        _number(path, line, c + 1, "D Q", tok)
    rows = numbered[2:]
    if len(rows) < n + 1:
        last = numbered[-1][0]
        raise OptwFormatError(path, last, "N (customers)", f"header (line {numbered[0][0]}) "
                              f"says {n} customers, the file has {max(len(rows) - 1, 0)}")
    if len(rows) > n + 1:
        raise OptwFormatError(path, rows[n + 1][0], "N (customers)", f"header (line "
                              f"{numbered[0][0]}) says {n} customers, the file has "
                              f"{len(rows) - 1}: extra vertex line")
    vals = np.array([_vertex(path, ln, k, tok) for k, (ln, tok) in enumerate(rows)])
    depot_line, depot = rows[0]
    if not vals[0, 5] > 0:
        raise OptwFormatError(path, depot_line, "C (window close)", "the depot's closing time "
                              f"is the time budget and must be > 0, got {depot[-1]}",
                              len(depot))
    return OptwInstance(path.stem, vals[:, 0:2].copy(), vals[:, 2].copy(), vals[:, 3].copy(),
                        vals[:, 4].copy(), vals[:, 5].copy(), family_decimals(path.stem))
