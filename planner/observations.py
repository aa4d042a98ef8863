"""The observation and transmission rule of the criterion, written once.

An observation is the leg ENO → EXO of one objective area (inside its window: the planner's
windows are hard constraints, the bench checks the flown arrivals); its profit is earned at
transmission, on arrival at an EXO in ground-station range or at a later TW. A start node (IW)
that split an observation leg carries the objective being observed (`PlanState.observing`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from planner.mission import Mission, Objective


@dataclass(frozen=True)
class Ledger:
    """Observations so far: pending (made, not transmitted; in the order they were made) and
    observed (every objective made, transmitted or not, or settled before the start)."""

    pending: tuple[str, ...] = ()
    observed: frozenset[str] = frozenset()

    @classmethod
    def start(cls, pending: frozenset[str], done: frozenset[str]) -> Ledger:
        """The ledger of a planning state: its pending and transmitted (done) objectives."""
        return cls(tuple(sorted(pending)), frozenset(pending) | frozenset(done))


def observation(objectives: Sequence[Objective], from_subset: str | None, to_subset: str,
                observing: str | None = None) -> str | None:
    """Id of the objective a leg between nodes of these subsets observes (first match): from
    its entry subset to its exit subset, or, from a start node that split the observation leg
    of `observing`, to that objective's exit subset; None for any other leg."""
    for ob in objectives:
        if ob.exit_subset == to_subset and (ob.entry_subset == from_subset
                                            or (observing is not None and ob.id == observing)):
            return ob.id
    return None


def advance(ledger: Ledger, observed: str | None, transmits: bool
            ) -> tuple[Ledger, tuple[str, ...]]:
    """The ledger after arriving at a node: the observation just completed (`observed`, if not
    made before) becomes pending; a transmitting node sends every pending one. Returns the new
    ledger and what got transmitted (in the order observed)."""
    if observed is not None and observed not in ledger.observed:
        ledger = Ledger((*ledger.pending, observed), ledger.observed | {observed})
    if transmits and ledger.pending:
        return Ledger((), ledger.observed), ledger.pending
    return ledger, ()


def visit(ledger: Ledger, mission: Mission, i: int, j: int, *, observing: str | None = None
          ) -> tuple[Ledger, tuple[str, ...]]:
    """`advance` for the leg i → j of `mission` (node indices) flown as planned; `observing` is
    the objective whose observation leg the start node i split (first leg of a replan only)."""
    subsets = mission.subsets
    ob = observation(mission.objectives, subsets[mission.subset_of[i]].id,
                     subsets[mission.subset_of[j]].id, observing)
    return advance(ledger, ob, mission.transmits(j))
