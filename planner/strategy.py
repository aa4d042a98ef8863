"""Search variants by name: F, B, H1–H4, E1/E2, R1–R4 parsed into one Strategy (paper §3.3)."""

from __future__ import annotations

import re
from dataclasses import dataclass

_NAME = re.compile(r"^(?P<f>F)?(?P<b>B)?(?:H(?P<h>[1-4]))?E(?P<e>[12])R(?P<r>[1-4])$")

PAPER_VARIANTS = ("FH3E2R2", "FBH3E2R2", "H3E2R2", "FH1E1R2", "FH2E1R2", "FH4E1R2",
                  "FH3E2R1", "FH3E2R3", "FH3E2R4", "FH2E1R4")


@dataclass(frozen=True)
class Strategy:
    """Parts of a search variant; gamma is E2's tolerance, f_max_developments F's node limit."""

    name: str
    fast_first: bool
    bypass: bool
    heuristic: int  # 0 (h = 0), 1..4
    pruning: int  # 1: g + h > BOUND ; 2: (g + h) − γ|g + h| > BOUND
    ordering: int  # 1: children by g on top; 2: by g+h on top; 3: all P by g; 4: all P by g+h
    gamma: float = 0.1
    f_max_developments: int = 50

    def prunes(self, g: float, h: float, bound: float) -> bool:
        """Whether a node of cost g and estimate h is cut given the incumbent BOUND."""
        f = g + h
        tol = 1e-9 * max(1.0, abs(bound))
        if self.pruning == 1:
            return f > bound + tol
        return f - self.gamma * abs(f) > bound + tol

    def key(self, g: float, h: float) -> float:
        """Ordering key: g for R1/R3, g + h for R2/R4."""
        return g if self.ordering in (1, 3) else g + h


def parse_strategy(name: str, *, gamma: float = 0.1, f_max_developments: int = 50) -> Strategy:
    """Parse a variant name such as 'FBH3E2R2'; unknown names raise ValueError with the grammar."""
    m = _NAME.match(name)
    if m is None:
        raise ValueError(f"bad algorithm name {name!r}: expected [F][B][H1-4]E1|E2 R1-4, "
                         f"e.g. {', '.join(PAPER_VARIANTS)}")
    if not gamma >= 0:
        raise ValueError(f"gamma must be >= 0, got {gamma}")
    return Strategy(name, m["f"] is not None, m["b"] is not None, int(m["h"] or 0),
                    int(m["e"]), int(m["r"]), gamma, f_max_developments)
