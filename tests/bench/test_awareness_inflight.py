"""Awareness that keeps learning, in flight: the 40 kg/h leak of replan_failure (its tank runs dry
before landing) and the 4 kg/h leak of replan_leak_small. Every replan after the alarm is given
the estimate logged at the moment it was computed (so the plan in force always carries the
estimate of its own making), each estimate update is logged with its reason, and at landing the
plan in force agrees with the final estimate within the band (the plan's leak at the mass now:
a plan that bounds the leak by its tank running dry predicts none after it), and that estimate
with the leak JSBSim flew (fuel lost beyond the engine's burn over the last ten minutes) within
2 sigma."""

import re
from pathlib import Path

import numpy as np
import pytest

from bench.mcaplog import read_run, validate
from bench.mcaplog.schemas import DEFAULT_TOPICS
from bench.run import run_scenario
from bench.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
pytestmark = pytest.mark.slow  # two flights of about 1.8 and 2.3 simulated hours


@pytest.fixture(scope="module", params=["replan_failure", "replan_leak_small"])
def flight(request, tmp_path_factory):
    sc = load_scenario(SCENARIOS / f"{request.param}.toml")
    result = run_scenario(sc, seed=0, out_dir=tmp_path_factory.mktemp(request.param))
    with read_run(result.mcap) as run:
        awareness = run.topic("/awareness")
        events = run.topic("/events")
        states = run.topic("/state")
    return sc, result, awareness, events, states


def _estimate_at(awareness, t_s):
    """The last /awareness message at or before t_s."""
    times = np.array([a["time_s"] for a in awareness])
    return awareness[int(np.searchsorted(times, t_s + 1e-9, side="right")) - 1]


def test_every_replan_is_given_the_estimate_of_its_own_moment(flight):
    _, result, awareness, _, _ = flight
    computed = {m.group(1): e["time_s"] for e in result.events if e["type"] == "replan_request"
                for m in [re.search(r"from (IW\d+):", e["message"])]}
    replans = [r for r in result.replans if r["reason"] in ("failure", "estimate_update")]
    assert replans and replans[0]["reason"] == "failure"
    for r in replans:
        est = _estimate_at(awareness, computed[r["start"]["node"]])
        assert r["performance"]["extra_flow_kg_s"] == pytest.approx(
            max(est["leak_est_kg_s"], 0.0), rel=1e-12, abs=1e-15), r["start"]["node"]


def test_each_estimate_update_is_logged_with_its_reason(flight):
    _, result, _, events, _ = flight
    updates = [e for e in result.events if e["type"] == "estimate_update"]
    replans = [r for r in result.replans if r["reason"] == "estimate_update"]
    assert updates, "the alarm's figure was never refined"
    assert [r["request_time_s"] for r in replans] == [e["time_s"] for e in updates]
    assert all(r["source"] == "fuel_leak" for r in replans)
    for e in events:
        validate("/events", DEFAULT_TOPICS["/events"], e)
    assert sum(e["name"] == "estimate_update" for e in events) == len(updates)


def test_at_landing_the_plan_in_force_agrees_with_the_final_estimate(flight):
    _, result, awareness, _, states = flight
    last = [r for r in result.replans if not r.get("superseded")][-1]
    planned = last["performance"]["extra_flow_kg_s"]
    end = awareness[-1]
    stop_mass = last["performance"].get("extra_flow_min_mass_kg", 0.0)
    if stop_mass > 0.0:  # a leak the plan bounds: what it predicts now, at the mass on board
        empty = last["start"]["mass_kg"] - last["start"]["fuel_kg"]
        mass_now = empty + end["fuel_est_kg"] - 2.0 * end["fuel_std_kg"]  # as replans count it
        planned = planned if mass_now > stop_mass else 0.0
    band = max(2.0 * end["leak_std_kg_s"], 0.1 * planned)
    assert abs(max(end["leak_est_kg_s"], 0.0) - planned) <= band, (planned, end)
    t = np.array([s["time_s"] for s in states])
    fuel = np.array([s["fuel_kg"] for s in states])
    flow = np.array([s["fuel_flow_kg_s"] for s in states])
    recent = t >= t[-1] - 600.0
    tr, fr = t[recent], flow[recent]
    burnt = float(np.sum(0.5 * (fr[1:] + fr[:-1]) * np.diff(tr)))  # trapezoids
    true_leak = (fuel[recent][0] - fuel[-1] - burnt) / (t[-1] - t[recent][0])
    assert abs(end["leak_est_kg_s"] - true_leak) <= 2.0 * end["leak_std_kg_s"], (
        end, true_leak * 3600)
    assert {c.name: c.passed for c in result.checks}["fuel_reserve"]
