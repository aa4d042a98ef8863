"""The observation and transmission rule against an independent statement of it, and its three
users (evaluate, path_data, method F's estimate) against each other on one mission."""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from planner_fixtures import two_area_mission

from planner import fixed_speed
from planner.analytic_performance import AnalyticPerformance
from planner.evaluate import evaluate
from planner.mission import Objective
from planner.observations import Ledger, advance, observation, visit
from planner.path_problem import path_data
from planner.plan import Leg, Plan, PlanState

PERF = AnalyticPerformance()
OBJECTIVES = (Objective("A", 1.0, "EA", "XA"), Objective("B", 2.0, "EB", "XB"))
SUBSETS = ("EA", "XA", "EB", "XB", "TW", "S")  # TW and XB transmit (XB: an exit in range)
TRANSMITS = {"TW", "XB"}


def reference_transmission_index(seq: list[str], ob: Objective) -> int | None:
    """Index of the node at which `ob` is transmitted along a subset sequence, or None: its
    observation is the first adjacent pair entry → exit, it goes down at the first transmitting
    node from that exit on (written as a search over the sequence, not as a state machine)."""
    obs = next((k for k in range(1, len(seq))
                if seq[k - 1] == ob.entry_subset and seq[k] == ob.exit_subset), None)
    if obs is None:
        return None
    return next((k for k in range(obs, len(seq)) if seq[k] in TRANSMITS), None)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(SUBSETS), min_size=1, max_size=14))
def test_ledger_transmits_where_the_reference_says(seq):
    ledger, sent_at = Ledger(), {}
    for k in range(1, len(seq)):
        ob = observation(OBJECTIVES, seq[k - 1], seq[k])
        ledger, sent = advance(ledger, ob, seq[k] in TRANSMITS)
        for o in sent:
            assert o not in sent_at  # transmitted once
            sent_at[o] = k
    for ob in OBJECTIVES:
        assert sent_at.get(ob.id) == reference_transmission_index(seq, ob), (seq, ob.id)
        made = reference_transmission_index([*seq, "TW"], ob) is not None
        assert (ob.id in ledger.observed) == made
        assert (ob.id in ledger.pending) == (made and ob.id not in sent_at)


def test_split_observation_counts_on_the_first_leg_only():
    assert observation(OBJECTIVES, "W_IW", "XA", observing="A") == "A"
    assert observation(OBJECTIVES, "W_IW", "XA") is None  # no split: an IW is no entry
    assert observation(OBJECTIVES, "W_IW", "XB", observing="A") is None  # not A's exit
    ledger, sent = advance(Ledger.start(frozenset(), frozenset({"A"})), "A", True)
    assert sent == () and ledger.observed == {"A"}  # already done before the state: not again


def test_pending_observations_of_the_state_go_down_at_the_first_transmission():
    start = Ledger.start(frozenset({"B", "A"}), frozenset())
    assert start.pending == ("A", "B")
    ledger, sent = advance(start, None, False)
    assert ledger == start and sent == ()
    ledger, sent = advance(ledger, None, True)
    assert set(sent) == {"A", "B"} and ledger.pending == ()


def test_visit_on_the_mission_follows_subsets_and_station_range():
    m = two_area_mission()
    ix = m.index
    ledger, sent = visit(Ledger(), m, ix["ENO11"], ix["EXO12"])  # EXO12 in station range
    assert sent == ("O1",) and ledger.pending == ()
    ledger, sent = visit(Ledger(), m, ix["ENO21"], ix["EXO21"])  # out of range: pending
    assert sent == () and ledger.pending == ("O2",)
    ledger, sent = visit(ledger, m, ix["EXO21"], ix["TW1"])
    assert sent == ("O2",)
    assert visit(Ledger(), m, ix["ENU1"], ix["EXO11"]) == (Ledger(), ())


PATH = ("TOW", "ENU2", "ENO21", "EXO21", "TW1", "ENO11", "EXO11", "EXU1", "LW1")


def test_evaluate_path_data_and_fixed_speed_transmit_the_same():
    m = two_area_mission()
    state = PlanState("TOW", fuel_kg=250.0, mass_kg=900.0)
    legs = tuple(Leg(m.index[n]) for n in PATH[1:])
    data = path_data(m, state, legs)
    # O2 observed ENO21→EXO21 (out of range) goes down at TW1; O1 at EXO11 (in range)
    expected_tx = np.zeros(len(legs))
    expected_tx[PATH.index("TW1") - 1] = 40_000.0
    expected_tx[PATH.index("EXO11") - 1] = 30_000.0
    np.testing.assert_array_equal(data.tx_profit, expected_tx)
    assert data.untransmitted == frozenset() and data.observed == {"O1", "O2"}
    fx, cache = fixed_speed.root(state), {}
    for a, b in pairwise(PATH):
        fx = fixed_speed.extend(m, state, PERF, cache, 45.0, fx, m.index[a], m.index[b], False)
    ev = evaluate(m, PERF, state, Plan(PATH, (False,) * len(legs), fx.durations_s, 0.0, 0.0))
    assert ev.transmitted == {"O1", "O2"} and ev.profit == 70_000.0
    # F's g counts the profits at the survival of their transmission, as evaluate does
    assert math.isclose(fx.g, ev.g, rel_tol=1e-3)
