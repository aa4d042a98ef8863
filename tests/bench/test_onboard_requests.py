"""The on-board replan requests: one decision point for mode and latency (the supervisor's net),
and a queue that serves the most urgent request and never drops an abort or a failure."""

from __future__ import annotations

import itertools

import pytest

from bench.onboard.records import ReplanMode, ReplanReason, ReplanRequest
from bench.onboard.requests import RequestQueue
from bench.onboard.settings import ReplanSettings
from bench.onboard.supervisor import Supervisor
from bench.onboard.supervisor.mission_net import REASONS


def _req(t: float, reason: ReplanReason, source: str = "x") -> ReplanRequest:
    return ReplanRequest(t, reason, source)


def test_an_abort_queued_first_is_served_before_a_later_ordinary_request():
    q = RequestQueue()
    q.push(_req(10.0, ReplanReason.ABORT, "abort1"))
    q.push(_req(11.0, ReplanReason.OBJECTIVE, "OBJ3"))
    assert q.take().source == "abort1"
    assert not q


@pytest.mark.parametrize("order", list(itertools.permutations(
    [ReplanReason.FAILURE, ReplanReason.THREAT_CLOSE, ReplanReason.WEATHER])))
def test_the_most_urgent_request_is_served_whatever_the_arrival_order(order):
    q = RequestQueue()
    for k, reason in enumerate(order):
        q.push(_req(float(k), reason))
    assert q.peek().reason is ReplanReason.FAILURE
    assert q.take().reason is ReplanReason.FAILURE


def test_among_equals_the_latest_request_is_served():
    q = RequestQueue()
    q.push(_req(1.0, ReplanReason.WEATHER, "w1"))
    q.push(_req(2.0, ReplanReason.THREAT_FAR, "t1"))
    assert q.take().source == "t1"
    with pytest.raises(IndexError):
        q.take()


def _supervisor_in(planning: str) -> Supervisor:
    sv = Supervisor()
    sv.start(0.0)
    sv.plan_ready(0.0)
    sv.leg_started(1.0, "TOW", "ENU")
    if planning == "REPLANNING":
        sv.replanning_request(2.0, "weather")
    elif planning == "REPLANNING_FAST":
        sv.replanning_request(2.0, "threat_close")
    elif planning == "FALLBACK":
        sv.replanning_request(2.0, "abort")
    assert sv.planning == planning
    return sv


@pytest.mark.parametrize("planning", ["PLAN_OK", "REPLANNING", "REPLANNING_FAST", "FALLBACK"])
@pytest.mark.parametrize("reason", REASONS)
def test_mode_for_is_the_mode_the_request_then_gets(planning, reason):
    sv = _supervisor_in(planning)
    before = (sv.marking, len(sv.history))
    predicted = sv.mode_for(reason)
    assert (sv.marking, len(sv.history)) == before  # asking fires nothing
    assert sv.replanning_request(3.0, reason) == predicted


def test_a_failure_is_fast_and_waits_only_the_fast_latency():
    sv = _supervisor_in("PLAN_OK")
    settings = ReplanSettings(algorithm="FH2E1R4", budget_nodes=2000, close_budget_nodes=40,
                              replan_latency_s=20.0, close_latency_s=2.0)
    mode = ReplanMode(sv.mode_for(ReplanReason.FAILURE))
    assert mode is ReplanMode.FAST
    assert settings.latency_s(mode) == 2.0
    assert settings.budget(mode) == 40
    assert settings.latency_s(ReplanMode(sv.mode_for(ReplanReason.WEATHER))) == 20.0
    assert settings.latency_s(ReplanMode.ABORT) == 2.0
    assert settings.budget(ReplanMode.ABORT) == 2000
