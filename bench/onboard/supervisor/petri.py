"""A small place/transition Petri-net engine: plain-data nets, event-labelled guarded firing,
reachability analysis, and a player that holds the current marking (the ProCoSA "Petri player"
role of Chanthery, Barbier & Farges 2005, section 2.1).

Why our own: the supervisor needs ~150 lines (arc weight 1, transitions labelled with an event
and an optional named guard, reachability, safeness, dead transitions, place invariants). The
Python Petri-net packages we know of are either unmaintained, or large modelling suites (PM4Py,
SNAKES) whose nets carry code instead of data and whose guards are not evaluated per event; none
is a better fit than this file. Guards are *names*: the predicates are supplied at firing time,
so a net stays plain, comparable, analysable data.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

from bench.errors import SupervisorError

Guard = Callable[[Mapping], bool]
_NO_GUARDS: Mapping[str, Guard] = {}
_NO_CONTEXT: Mapping = {}


@dataclass(frozen=True)
class Transition:
    """Consumes one token from each input place and produces one in each output place
    when `event` is signalled and the guard named `guard` (if any) holds for the context."""

    name: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    event: str
    guard: str | None = None


@dataclass(frozen=True)
class PetriNet:
    """Places, transitions and the initial marking ((place, tokens) pairs; others hold 0)."""

    places: tuple[str, ...]
    transitions: tuple[Transition, ...]
    initial: tuple[tuple[str, int], ...]

    def __post_init__(self) -> None:
        _first_duplicate(self.places, "place")
        _first_duplicate([t.name for t in self.transitions], "transition")
        known = set(self.places)
        for t in self.transitions:
            for kind, arcs in (("input", t.inputs), ("output", t.outputs)):
                _first_duplicate(arcs, f"{kind} place of transition {t.name!r}")
                for p in arcs:
                    if p not in known:
                        raise ValueError(f"transition {t.name!r}: unknown {kind} place {p!r}")
            if not t.inputs:
                raise ValueError(f"transition {t.name!r}: no input place (it could always fire)")
        _first_duplicate([p for p, _ in self.initial], "place of the initial marking")
        for p, n in self.initial:
            if p not in known:
                raise ValueError(f"initial marking: unknown place {p!r}")
            if n < 0:
                raise ValueError(f"initial marking: place {p!r} has {n} tokens (must be >= 0)")

    def initial_marking(self) -> Marking:
        """The initial marking, every place listed."""
        given = dict(self.initial)
        return Marking(tuple((p, given.get(p, 0)) for p in self.places))

    def transition(self, name: str) -> Transition:
        """The transition called `name` (KeyError if none)."""
        for t in self.transitions:
            if t.name == name:
                return t
        raise KeyError(f"no transition {name!r}")


def _first_duplicate(names: Iterable[str], what: str) -> None:
    seen: set[str] = set()
    for n in names:
        if n in seen:
            raise ValueError(f"duplicate {what} {n!r}")
        seen.add(n)


@dataclass(frozen=True)
class Marking:
    """Tokens per place, in the net's place order; immutable and hashable."""

    counts: tuple[tuple[str, int], ...]

    def tokens(self, place: str) -> int:
        """Tokens in `place` (KeyError for a place not in the net)."""
        for p, n in self.counts:
            if p == place:
                return n
        raise KeyError(f"no place {place!r}")

    def as_dict(self) -> dict[str, int]:
        """Every place -> its token count."""
        return dict(self.counts)

    def marked(self) -> tuple[str, ...]:
        """Places holding at least one token."""
        return tuple(p for p, n in self.counts if n > 0)


def _structurally_enabled(marking: Marking, t: Transition) -> bool:
    have = marking.as_dict()
    return all(have[p] >= 1 for p in t.inputs)


def enabled(net: PetriNet, marking: Marking, event: str,
            guards: Mapping[str, Guard] = _NO_GUARDS,
            context: Mapping = _NO_CONTEXT) -> tuple[Transition, ...]:
    """Transitions labelled `event` whose input places are marked and whose guard holds for
    `context`. A guard name missing from `guards` is an error, never silently true."""
    out = []
    for t in net.transitions:
        if t.event != event or not _structurally_enabled(marking, t):
            continue
        if t.guard is not None:
            if t.guard not in guards:
                raise SupervisorError(f"transition {t.name!r}: no predicate for guard {t.guard!r}")
            if not guards[t.guard](context):
                continue
        out.append(t)
    return tuple(out)


def fire(net: PetriNet, marking: Marking, transition: Transition) -> Marking:
    """The marking after firing `transition` (guards are the caller's business, see `enabled`)."""
    if transition not in net.transitions:
        raise SupervisorError(f"transition {transition.name!r} is not in this net")
    if not _structurally_enabled(marking, transition):
        missing = [p for p in transition.inputs if marking.tokens(p) < 1]
        raise SupervisorError(f"transition {transition.name!r} is not enabled: "
                              f"no token in {', '.join(missing)}")
    delta = dict.fromkeys(net.places, 0)
    for p in transition.inputs:
        delta[p] -= 1
    for p in transition.outputs:
        delta[p] += 1
    return Marking(tuple((p, n + delta[p]) for p, n in marking.counts))


def reachable(net: PetriNet, guards_assumed_true: bool = True, limit: int = 10000
              ) -> tuple[tuple[Marking, ...], tuple[tuple[int, str, int], ...]]:
    """Breadth-first reachability graph from the initial marking, every guard taken as true
    (an over-approximation of what the player can do). Returns the markings (index 0 is the
    initial one) and the edges (from index, transition name, to index). More than `limit`
    markings raises (the net is probably unbounded)."""
    if not guards_assumed_true:
        raise NotImplementedError("reachability with evaluated guards needs a context model")
    start = net.initial_marking()
    index = {start: 0}
    markings = [start]
    edges: list[tuple[int, str, int]] = []
    k = 0
    while k < len(markings):
        m = markings[k]
        for t in net.transitions:
            if not _structurally_enabled(m, t):
                continue
            m2 = fire(net, m, t)
            if m2 not in index:
                if len(markings) >= limit:
                    raise SupervisorError(f"more than {limit} reachable markings")
                index[m2] = len(markings)
                markings.append(m2)
            edges.append((k, t.name, index[m2]))
        k += 1
    return tuple(markings), tuple(edges)


def dead_transitions(net: PetriNet) -> set[str]:
    """Names of transitions that fire on no edge of the reachability graph."""
    _, edges = reachable(net)
    return {t.name for t in net.transitions} - {name for _, name, _ in edges}


def is_safe(net: PetriNet) -> bool:
    """True when no reachable marking puts more than one token in a place (1-bounded)."""
    markings, _ = reachable(net)
    return all(n <= 1 for m in markings for _, n in m.counts)


def token_sum(markings: Iterable[Marking], places: Iterable[str]) -> tuple[int, ...]:
    """Per marking, the tokens summed over `places` (a place invariant is a constant sum)."""
    ps = tuple(places)
    return tuple(sum(m.tokens(p) for p in ps) for m in markings)


class PetriPlayer:
    """The current marking of a net and its history; fires the one transition an event enables."""

    def __init__(self, net: PetriNet, guards: Mapping[str, Guard] = _NO_GUARDS):
        missing = sorted({t.guard for t in net.transitions if t.guard} - set(guards))
        if missing:
            raise SupervisorError(f"no predicate for guard(s) {', '.join(missing)}")
        self.net = net
        self.guards = dict(guards)
        self.marking = net.initial_marking()
        self.history: list[str] = []

    def accepted_events(self) -> tuple[str, ...]:
        """Events with at least one structurally enabled transition (guards not evaluated)."""
        return tuple(sorted({t.event for t in self.net.transitions
                             if _structurally_enabled(self.marking, t)}))

    def signal(self, event: str, context: Mapping = _NO_CONTEXT) -> Transition | None:
        """Fire the single transition enabled by `event` under `context`; None if none is.
        Two enabled transitions mean the net is not deterministic: SupervisorError."""
        ts = enabled(self.net, self.marking, event, self.guards, context)
        if not ts:
            return None
        if len(ts) > 1:
            names = ", ".join(t.name for t in ts)
            raise SupervisorError(f"event {event!r} with context {dict(context)} enables "
                                  f"{len(ts)} transitions ({names}): the net is not deterministic")
        self.marking = fire(self.net, self.marking, ts[0])
        self.history.append(ts[0].name)
        return ts[0]
