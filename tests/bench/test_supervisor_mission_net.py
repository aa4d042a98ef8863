"""The MISSION net (paper Fig. 2) and its Supervisor: the nominal plan of scenarios/nominal.toml
drives it to END, every replanning reason and the fallback behave as documented, and the net's
state space is safe, deterministic, one token per component and deadlock-free before END."""

from __future__ import annotations

from collections import deque
from itertools import pairwise, product
from pathlib import Path

import pytest

from aircraft.performance import PerformanceTable
from bench.mcaplog.schemas import Topic, validate
from bench.onboard.supervisor.mission_net import (
    DESTINATION,
    FLYING,
    MISSION_NET,
    NODE_TYPES,
    PHASES,
    PLANNING,
    REASONS,
    Supervisor,
    mission_guards,
)
from bench.onboard.supervisor.petri import (
    SupervisorError,
    dead_transitions,
    enabled,
    is_safe,
    reachable,
    token_sum,
)
from bench.scenario import load_scenario
from bench.scenario.mission import build_mission, initial_state
from planner.search import search

NOMINAL = Path(__file__).resolve().parents[2] / "scenarios" / "nominal.toml"

# Phase of a leg by destination type, from section 2.2 of the paper (GO2ENO is our addition).
PHASE_OF = {"ENU": "GO2ENU", "ENO": "GO2ENO", "EXO": "OPE_ENO2EXO", "TW": "TRANS_TW",
            "EXU": "GO2EXU", "LW": "GO2LW"}
MODE_OF = {"threat_far": "best", "objective": "best", "time_window": "best", "weather": "best",
           "threat_close": "fast", "failure": "fast", "estimate_update": "best", "abort": "abort"}


@pytest.fixture(scope="module")
def nominal_types() -> list[str]:
    """Node types along the plan the planner finds for scenarios/nominal.toml."""
    sc = load_scenario(NOMINAL)
    mission = build_mission(sc, PerformanceTable())
    result = search(mission, initial_state(sc), PerformanceTable(), sc.algorithm,
                    budget_nodes=sc.budget_nodes)
    assert result.plan is not None
    kind = {wp.id: wp.type for wp in sc.waypoints}
    return [str(getattr(kind[n], "value", kind[n])) for n in result.plan.node_ids]


class Recorder:
    def __init__(self):
        self.calls = []
        self.sub_phases = []

    def __call__(self, time_s, marking, fired, phase, sub_phase=None):
        self.calls.append((time_s, marking, fired, phase))
        self.sub_phases.append((time_s, phase, sub_phase))


def fly(sup: Supervisor, types: list[str], t0: float = 0.0, legs: int | None = None) -> float:
    """start, plan_ready, then `legs` legs of the path (all by default); returns the time."""
    t = t0
    sup.start(t)
    sup.plan_ready(t)
    pairs = list(pairwise(types))[:legs]
    for a, b in pairs:
        t += 10.0
        sup.leg_started(t, a, b)
        assert sup.phase == PHASE_OF[b]
        t += 100.0
        sup.waypoint_reached(t, b)
    return t


def test_nominal_plan_flies_to_end_and_logs_valid_markings(nominal_types):
    assert nominal_types[0] == "TOW" and nominal_types[-1] == "LW"
    rec = Recorder()
    sup = Supervisor(rec)
    t = fly(sup, nominal_types)
    assert sup.phase == "GO2LW" and sup.planning == "PLAN_OK"
    sup.landed(t + 1.0)
    assert (sup.phase, sup.planning) == ("END", "NO_PLAN")
    # one call at start, one per firing; each is a valid /supervisor message
    assert len(rec.calls) == 1 + len(sup.history)
    assert rec.calls[0][2] is None and rec.calls[0][3] == "INIT_PLANNING"
    assert [c[2] for c in rec.calls[1:]] == [name for _, name in sup.history]
    times = [c[0] for c in rec.calls]
    assert times == sorted(times)
    for time_s, marking, fired, phase in rec.calls:
        validate(Topic.SUPERVISOR, "bench.SupervisorMarking",
                 {"time_s": time_s, "marking": marking, "fired": fired, "phase": phase})
        assert marking[phase] == 1 and sum(marking[p] for p in PHASES) == 1
    visited = {c[3] for c in rec.calls}
    assert {"INIT_PLANNING", "TO", "END"} | {PHASE_OF[k] for k in nominal_types[1:]} == visited


@pytest.mark.parametrize("reason", REASONS)
def test_every_reason_in_every_phase_of_the_nominal_plan(nominal_types, reason):
    for legs in range(len(nominal_types)):
        sup = Supervisor()
        t = fly(sup, nominal_types, legs=legs)
        phase = sup.phase
        mode = sup.replanning_request(t + 1.0, reason)
        assert mode == MODE_OF[reason]
        if mode == "abort":
            assert (sup.phase, sup.planning) == ("GO2LW", "FALLBACK")
        else:
            assert sup.phase == phase
            assert sup.planning == {"best": "REPLANNING", "fast": "REPLANNING_FAST"}[mode]
            sup.replan_done(t + 2.0, found=True)
            assert (sup.phase, sup.planning) == (phase, "PLAN_OK")
            sup.replanning_request(t + 3.0, reason)
            sup.replan_done(t + 4.0, found=False)
            assert (sup.phase, sup.planning) == ("GO2LW", "FALLBACK")
        sup.leg_started(t + 5.0, "IW", "LW")
        sup.waypoint_reached(t + 6.0, "LW")
        sup.landed(t + 7.0)
        assert (sup.phase, sup.planning) == ("END", "NO_PLAN")


def test_requests_while_replanning_keep_the_most_urgent_mode(nominal_types):
    sup = Supervisor()
    t = fly(sup, nominal_types, legs=3)
    assert sup.replanning_request(t, "weather") == "best"
    assert sup.replanning_request(t, "objective") == "best"  # latest request, same mode
    assert sup.replanning_request(t, "threat_close") == "fast"
    assert sup.replanning_request(t, "threat_far") == "fast"  # a close threat stays close
    assert sup.planning == "REPLANNING_FAST"
    assert sup.replanning_request(t, "abort") == "abort"
    assert (sup.phase, sup.planning) == ("GO2LW", "FALLBACK")
    before = sup.marking
    for reason in REASONS:  # in fallback every request is accepted and changes nothing
        assert sup.replanning_request(t, reason) == "abort"
    assert sup.marking == before


def test_mid_observation_replan_continues_from_iw():
    sup = Supervisor()
    fly(sup, ["TOW", "ENU", "ENO", "EXO"], legs=3)
    sup.replanning_request(400.0, "threat_far")
    sup.leg_started(401.0, "ENO", "EXO")  # the old plan goes on while the planner works
    sup.replan_done(402.0, found=True)
    sup.leg_started(403.0, "IW", "EXO")
    assert sup.phase == "OPE_ENO2EXO"
    with pytest.raises(SupervisorError, match="does not accept leg_started"):
        sup.leg_started(404.0, "ENU", "EXO")  # an observation begins at ENO


def test_fast_reasons_are_configurable():
    sup = Supervisor(fast_reasons={"threat_close"})
    fly(sup, ["TOW", "ENU"])
    assert sup.replanning_request(500.0, "failure") == "best"
    with pytest.raises(ValueError, match="abort"):
        Supervisor(fast_reasons={"abort"})


def test_initial_plan_rejected_ends_the_mission():
    sup = Supervisor()
    sup.start(0.0)
    sup.plan_rejected(5.0)
    assert (sup.phase, sup.planning) == ("END", "NO_PLAN")


@pytest.mark.parametrize(("drive", "message"), [
    (lambda s: s.plan_ready(0.0), "before start"),
    (lambda s: (s.start(0.0), s.start(1.0)), "started twice"),
    (lambda s: (s.start(0.0), s.replanning_request(1.0, "threat_far")),
     r"phase INIT_PLANNING \(planning NO_PLAN\) does not accept replanning_request"),
    (lambda s: (s.start(0.0), s.plan_ready(1.0), s.landed(2.0)),
     "phase TO .* does not accept landed .*accepted now: .*leg_started"),
    (lambda s: (s.start(0.0), s.plan_ready(1.0), s.waypoint_reached(2.0, "ENU")),
     "accepted now: .*waypoint_reached\\(node_type=TOW\\)"),
    (lambda s: (s.start(0.0), s.plan_ready(1.0), s.replan_done(2.0, True)),
     "does not accept replan_done"),
    (lambda s: (s.start(0.0), s.plan_rejected(1.0), s.plan_ready(2.0)),
     r"accepted now: nothing \(mission over\)"),
    (lambda s: (s.start(5.0), s.plan_ready(4.0)), "time goes backwards"),
    (lambda s: (s.start(0.0), s.replanning_request(1.0, "boredom")), "reason 'boredom'"),
    (lambda s: (s.start(0.0), s.plan_ready(0.0), s.leg_started(1.0, "TOW", "XX")), "'XX'"),
])
def test_signals_the_net_refuses_raise(drive, message):
    with pytest.raises(SupervisorError, match=message):
        drive(Supervisor())


def test_refused_signal_changes_nothing():
    rec = Recorder()
    sup = Supervisor(rec)
    sup.start(0.0)
    with pytest.raises(SupervisorError):
        sup.landed(1.0)
    assert sup.phase == "INIT_PLANNING" and len(rec.calls) == 1 and sup.history == []


def _home(sup: Supervisor, t: float) -> None:
    if sup.phase != "GO2LW":
        sup.leg_started(t, "IW", "LW")
    sup.landed(t)


def test_every_transition_can_be_fired_through_the_supervisor(nominal_types):
    # Reach each flying phase along the nominal plan, then every pair of requests (the second
    # while replanning or in fallback) with every answer (none: land while replanning), and
    # every leg from that phase; the union of what fired must be the whole net.
    prefixes = {}
    for legs in range(len(nominal_types)):
        sup = Supervisor()
        fly(sup, nominal_types, legs=legs)
        prefixes.setdefault(sup.phase, legs)
    assert set(prefixes) == set(FLYING)
    fired = set()
    for phase, legs in prefixes.items():
        for first, second, found in product(REASONS, REASONS, (True, False, None)):
            sup = Supervisor()
            t = fly(sup, nominal_types, legs=legs)
            sup.replanning_request(t, first)
            sup.replanning_request(t, second)
            if found is not None and sup.planning != "FALLBACK":
                sup.replan_done(t, found)
            _home(sup, t)
            fired |= {name for _, name in sup.history}
        for dest in PHASE_OF:
            sup = Supervisor()
            t = fly(sup, nominal_types, legs=legs)
            sup.waypoint_reached(t, DESTINATION[phase])
            sup.leg_started(t, "ENO" if dest == "EXO" else "IW", dest)
            assert sup.phase == PHASE_OF[dest]
            _home(sup, t)
            fired |= {name for _, name in sup.history}
    sup = Supervisor()
    sup.start(0.0)
    sup.plan_rejected(0.0)
    fired |= {name for _, name in sup.history}
    assert {t.name for t in MISSION_NET.transitions} - fired == set()
    assert dead_transitions(MISSION_NET) == set()


def test_state_space_invariants():
    markings, edges = reachable(MISSION_NET)
    assert set(token_sum(markings, PHASES)) == {1}
    assert set(token_sum(markings, PLANNING)) == {1}
    assert is_safe(MISSION_NET)
    # a plan is in force (or being made) exactly while flying
    for m in markings:
        on_ground = m.tokens("INIT_PLANNING") or m.tokens("END")
        assert bool(on_ground) == bool(m.tokens("NO_PLAN"))
    # END is reachable from every reachable marking (backward search from the END markings)
    preds = {k: set() for k in range(len(markings))}
    for a, _, b in edges:
        preds[b].add(a)
    ends = [k for k, m in enumerate(markings) if m.tokens("END")]
    seen, todo = set(ends), deque(ends)
    while todo:
        for a in preds[todo.popleft()] - seen:
            seen.add(a)
            todo.append(a)
    assert seen == set(range(len(markings)))
    # the only markings without a successor are the END markings
    sources = {a for a, _, _ in edges}
    assert {k for k in range(len(markings)) if k not in sources} == set(ends)


def test_net_is_deterministic_over_every_documented_context():
    contexts = {
        "plan_ready": [{}], "plan_rejected": [{}], "landed": [{}],
        "leg_started": [{"from_type": a, "to_type": b} for a, b in product(NODE_TYPES, repeat=2)],
        "waypoint_reached": [{"node_type": n} for n in NODE_TYPES],
        "replanning_request": [{"reason": r} for r in REASONS],
        "replan_done": [{"found": f} for f in (True, False)],
    }
    assert {t.event for t in MISSION_NET.transitions} == set(contexts)
    guards = mission_guards()
    markings, _ = reachable(MISSION_NET)
    for m in markings:
        for event, ctxs in contexts.items():
            for ctx in ctxs:
                assert len(enabled(MISSION_NET, m, event, guards, ctx)) <= 1, (m.marked(), ctx)


def test_take_off_sub_phases_are_logged_in_to_and_refused_elsewhere():
    rec = Recorder()
    sup = Supervisor(on_change=rec)
    sup.start(0.0)
    with pytest.raises(SupervisorError, match="phase INIT_PLANNING has none"):
        sup.enter_sub_phase(0.0, "roll")
    sup.plan_ready(0.0)
    for t, name in ((0.0, "runup"), (3.0, "roll"), (25.0, "rotate"), (30.0, "climb")):
        sup.enter_sub_phase(t, name)
        assert sup.phase == "TO" and sup.sub_phase == name
    with pytest.raises(SupervisorError, match=r"'flare'.*phase TO has"):
        sup.enter_sub_phase(31.0, "flare")
    sup.leg_started(67.0, "TOW", "ENU")
    assert sup.phase == "GO2ENU" and sup.sub_phase is None  # a firing ends the step
    assert [s for _, _, s in rec.sub_phases] == [None, None, "runup", "roll", "rotate", "climb",
                                                 None]
    with pytest.raises(SupervisorError, match="phase GO2ENU has none"):
        sup.enter_sub_phase(70.0, "climb")
