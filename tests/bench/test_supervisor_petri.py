"""The Petri-net engine: firing rule, guards, determinism, validation, and reachability checked
against nets whose state spaces are known in closed form."""

from __future__ import annotations

import dataclasses
from math import comb

import pytest

from bench.errors import RunError
from bench.onboard.supervisor.petri import (
    Marking,
    PetriNet,
    PetriPlayer,
    SupervisorError,
    Transition,
    dead_transitions,
    enabled,
    fire,
    is_safe,
    reachable,
    token_sum,
)


def ring(n: int, tokens: int) -> PetriNet:
    """p0 -> p1 -> ... -> p(n-1) -> p0, `tokens` tokens in p0."""
    places = tuple(f"p{i}" for i in range(n))
    ts = tuple(Transition(f"t{i}", (places[i],), (places[(i + 1) % n],), "step")
               for i in range(n))
    return PetriNet(places, ts, (("p0", tokens),))


def buffer(capacity: int) -> PetriNet:
    """A bounded buffer: `put` moves a token free -> full, `take` full -> free."""
    return PetriNet(("free", "full"),
                    (Transition("put", ("free",), ("full",), "put"),
                     Transition("take", ("full",), ("free",), "take")),
                    (("free", capacity),))


def toggle() -> PetriNet:
    """off --switch[when_cold]--> on, off --switch[when_hot]--> idle, both --reset--> off."""
    return PetriNet(("off", "on", "idle"),
                    (Transition("heat", ("off",), ("on",), "switch", "when_cold"),
                     Transition("rest", ("off",), ("idle",), "switch", "when_hot"),
                     Transition("stop", ("on",), ("off",), "reset"),
                     Transition("wake", ("idle",), ("off",), "reset")),
                    (("off", 1),))


TOGGLE_GUARDS = {"when_cold": lambda c: c["temp_c"] < 15.0,
                 "when_hot": lambda c: c["temp_c"] >= 15.0}


@pytest.mark.parametrize(("n", "k"), [(1, 1), (4, 1), (5, 2), (3, 3), (6, 2)])
def test_ring_reachability_matches_stars_and_bars(n, k):
    # k indistinguishable tokens moving freely round an n-ring reach every one of the
    # C(n + k - 1, k) distributions; safe only with one token.
    markings, edges = reachable(ring(n, k))
    assert len(markings) == comb(n + k - 1, k)
    assert len(set(markings)) == len(markings)
    assert is_safe(ring(n, k)) == (k == 1)
    assert set(token_sum(markings, [f"p{i}" for i in range(n)])) == {k}
    # every marking with a token in p_i enables t_i: edges = sum over markings of marked places
    assert len(edges) == sum(len(m.marked()) for m in markings)
    assert dead_transitions(ring(n, k)) == set()


@pytest.mark.parametrize("capacity", [0, 1, 2, 7])
def test_buffer_has_capacity_plus_one_markings(capacity):
    markings, _ = reachable(buffer(capacity))
    assert sorted(m.tokens("full") for m in markings) == list(range(capacity + 1))
    assert set(token_sum(markings, ["free", "full"])) == {capacity}
    assert is_safe(buffer(capacity)) == (capacity <= 1)
    assert dead_transitions(buffer(capacity)) == ({"put", "take"} if capacity == 0 else set())


def test_dead_transition_found():
    net = PetriNet(("a", "b", "c"),
                   (Transition("go", ("a",), ("b",), "e"),
                    Transition("never", ("c",), ("a",), "e")),
                   (("a", 1),))
    assert dead_transitions(net) == {"never"}


def test_unbounded_net_hits_the_limit():
    net = PetriNet(("p", "q"), (Transition("grow", ("p",), ("p", "q"), "e"),), (("p", 1),))
    with pytest.raises(SupervisorError, match="more than 50 reachable markings"):
        reachable(net, limit=50)


def test_fire_moves_tokens_and_leaves_the_old_marking_alone():
    net = buffer(2)
    m0 = net.initial_marking()
    m1 = fire(net, m0, net.transition("put"))
    assert m0.as_dict() == {"free": 2, "full": 0}
    assert m1.as_dict() == {"free": 1, "full": 1}
    with pytest.raises(dataclasses.FrozenInstanceError):
        m1.counts = ()  # type: ignore[misc]


def test_fire_not_enabled_raises_naming_the_empty_place():
    net = buffer(1)
    with pytest.raises(SupervisorError, match="'take' is not enabled: no token in full"):
        fire(net, net.initial_marking(), net.transition("take"))
    foreign = Transition("take", ("full",), ("free",), "other")
    with pytest.raises(SupervisorError, match="not in this net"):
        fire(net, net.initial_marking(), foreign)


def test_guards_select_among_transitions_of_one_event():
    net = toggle()
    m0 = net.initial_marking()
    assert [t.name for t in enabled(net, m0, "switch", TOGGLE_GUARDS, {"temp_c": 3.0})] == ["heat"]
    assert [t.name for t in enabled(net, m0, "switch", TOGGLE_GUARDS, {"temp_c": 30.0})] == [
        "rest"]
    assert enabled(net, m0, "reset", TOGGLE_GUARDS, {}) == ()
    with pytest.raises(SupervisorError, match="no predicate for guard 'when_cold'"):
        enabled(net, m0, "switch", {}, {"temp_c": 3.0})


def test_player_fires_one_transition_and_keeps_history():
    player = PetriPlayer(toggle(), TOGGLE_GUARDS)
    assert player.signal("reset") is None  # nothing enabled: no change
    assert player.marking == toggle().initial_marking()
    assert player.signal("switch", {"temp_c": 30.0}).name == "rest"
    assert player.marking.marked() == ("idle",)
    assert player.accepted_events() == ("reset",)
    assert player.signal("reset").name == "wake"
    assert player.history == ["rest", "wake"]


def test_player_refuses_a_nondeterministic_event():
    net = toggle()
    always = {"when_cold": lambda c: True, "when_hot": lambda c: True}
    player = PetriPlayer(net, always)
    with pytest.raises(SupervisorError, match=r"enables 2 transitions .*heat, rest"):
        player.signal("switch", {})
    assert player.marking == net.initial_marking()


def test_player_needs_every_guard():
    with pytest.raises(SupervisorError, match="when_cold, when_hot"):
        PetriPlayer(toggle(), {})


def test_supervisor_error_is_a_run_failure_for_the_cli():
    assert issubclass(SupervisorError, RunError)


@pytest.mark.parametrize(("places", "transitions", "initial", "message"), [
    (("a", "a"), (), (), "duplicate place 'a'"),
    (("a",), (Transition("t", ("a",), ("b",), "e"),), (),
     "transition 't': unknown output place 'b'"),
    (("a",), (Transition("t", ("z",), ("a",), "e"),), (),
     "transition 't': unknown input place 'z'"),
    (("a",), (Transition("t", ("a",), ("a",), "e"), Transition("t", ("a",), ("a",), "f")), (),
     "duplicate transition 't'"),
    (("a",), (Transition("t", ("a", "a"), ("a",), "e"),), (), "duplicate input place"),
    (("a",), (Transition("src", (), ("a",), "e"),), (), "transition 'src': no input place"),
    (("a",), (), (("a", -1),), "place 'a' has -1 tokens"),
    (("a",), (), (("b", 1),), "initial marking: unknown place 'b'"),
    (("a",), (), (("a", 1), ("a", 1)), "duplicate place of the initial marking 'a'"),
])
def test_invalid_nets_are_rejected_by_name(places, transitions, initial, message):
    with pytest.raises(ValueError, match=message):
        PetriNet(places, transitions, initial)


def test_marking_lists_every_place():
    m = PetriNet(("a", "b", "c"), (), (("b", 2),)).initial_marking()
    assert m.as_dict() == {"a": 0, "b": 2, "c": 0}
    assert m.tokens("b") == 2
    with pytest.raises(KeyError):
        m.tokens("nope")
    assert Marking(m.counts) == m and hash(Marking(m.counts)) == hash(m)
