"""Reader for the standard OPTW benchmark text format (Solomon/Cordeau-based instance sets).

Line 1: `k v N t` (N customers); line 2: `D Q` (unused); then one line per vertex, depot 0
first: `i x y d S f a list… O C` with d the service duration, S the profit and O, C the last two
numbers (window for the start of service; the depot's C is the route's time budget).
Mapping onto the mission model and the search is not done yet (see the closing note).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class OptwInstance:
    """Vertices (depot at index 0): positions, service durations, profits, service windows."""

    name: str
    xy: np.ndarray  # (N+1, 2)
    service: np.ndarray  # (N+1,)
    profit: np.ndarray  # (N+1,)
    open_t: np.ndarray  # (N+1,)
    close_t: np.ndarray  # (N+1,)

    @property
    def time_budget(self) -> float:
        """The depot's closing time: the route must end by it."""
        return float(self.close_t[0])

    def travel_times(self, *, decimals: int = 1) -> np.ndarray:
        """Euclidean distances truncated (not rounded) to `decimals` as the literature does."""
        d = np.linalg.norm(self.xy[:, None, :] - self.xy[None, :, :], axis=2)
        scale = 10.0**decimals
        return np.floor(d * scale) / scale

    def route_score(self, route: list[int], *, decimals: int = 1) -> tuple[float, bool]:
        """(profit collected, feasible) for depot → route → depot, waiting allowed."""
        tt = self.travel_times(decimals=decimals)
        t, prev, ok = 0.0, 0, True
        for v in route:
            t = max(t + self.service[prev] + tt[prev, v], self.open_t[v])
            ok &= t <= self.close_t[v] + 1e-9
            prev = v
        t += self.service[prev] + tt[prev, 0]
        ok &= t <= self.time_budget + 1e-9 and len(set(route)) == len(route) and 0 not in route
        return float(sum(self.profit[v] for v in route)), bool(ok)


def read_optw(path: str | Path) -> OptwInstance:
    """Parse an OPTW instance file; a malformed line raises ValueError naming file and line."""
    path = Path(path)
    lines = [ln.split() for ln in path.read_text().splitlines() if ln.strip()]
    if len(lines) < 3:
        raise ValueError(f"{path}: need at least 3 non-empty lines, got {len(lines)}")
    try:
        n = int(float(lines[0][2]))
    except (IndexError, ValueError) as exc:
        raise ValueError(f"{path}:1: expected 'k v N t', got {' '.join(lines[0])!r}") from exc
    rows = lines[2: 2 + n + 1]
    if len(rows) != n + 1:
        raise ValueError(f"{path}: header says {n} customers, found {len(rows) - 1} vertex lines")
    xy, service, profit, o, c = [], [], [], [], []
    for k, row in enumerate(rows):
        try:
            vals = [float(x) for x in row]
            if len(vals) < 7 or int(vals[0]) != k:
                raise ValueError("short line or vertex out of order")
        except ValueError as exc:
            raise ValueError(f"{path}:{k + 3}: bad vertex line {' '.join(row)!r}: {exc}") from exc
        xy.append(vals[1:3])
        service.append(vals[3])
        profit.append(vals[4])
        o.append(vals[-2])
        c.append(vals[-1])
    inst = OptwInstance(path.stem, np.array(xy), np.array(service), np.array(profit),
                        np.array(o), np.array(c))
    if not math.isfinite(inst.time_budget) or inst.time_budget <= 0:
        raise ValueError(f"{path}: depot closing time must be a positive budget")
    return inst
