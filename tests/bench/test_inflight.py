"""In flight, end to end on the smoke mission (about 40 min of flight each): a failure is
detected, replanned for and survived; an operator's abort falls back to the nearest landing
waypoint; a threat fires at its detection range. Every logged message fits its schema and the
supervisor's log shows the phases the paper's net goes through."""

import math
from pathlib import Path

import pytest
from shared_flights import raw_messages

from bench.mcaplog import read_run, validate
from bench.mcaplog.schemas import DEFAULT_TOPICS
from bench.run import run_scenario
from bench.scenario import load_scenario
from bench.scenario.mission import origin_frame

SMOKE = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.toml"
pytestmark = pytest.mark.slow  # five flights of about 40 simulated minutes


ABORT_AT_700_S = """
[[events]]
id = "ABORT"
type = "abort"
at_s = 700.0
"""  # an operator's abort 700 s into the mission


def _scenario(tmp_path, extra: str, fuel_kg: float = 250.0):
    text = SMOKE.read_text().replace("fuel_kg = 250.0", f"fuel_kg = {fuel_kg}")
    path = tmp_path / "inflight.toml"
    path.write_text(text + extra)
    return load_scenario(path)


def _log(result):
    with read_run(result.mcap) as run:
        return [(m.topic, m.data) for m in run.messages()]


def _check(result, name):
    return next(c for c in result.checks if c.name == name)


@pytest.fixture(scope="module")
def leak(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("leak")
    sc = _scenario(tmp, """
[[events]]
id = "LEAK"
type = "fuel_leak"
at_s = 600.0
rate_kg_h = 40.0
""", fuel_kg=80.0)
    return sc, run_scenario(sc, seed=3, out_dir=tmp)


def test_a_leak_is_detected_replanned_for_and_survived(leak):
    sc, result = leak
    alarms = [e for e in result.events if e["type"] == "alarm"]
    assert alarms and alarms[0]["alarm"] == "fuel_leak"
    assert 600.0 < alarms[0]["time_s"] <= 600.0 + sc.expect.detection_delay_max_s
    replans = [r for r in result.replans if not r.get("superseded")]
    assert replans and replans[0]["reason"] == "failure"
    assert replans[0]["request_time_s"] >= alarms[0]["time_s"]
    assert replans[0]["performance"]["extra_flow_kg_s"] > 0  # the estimated leak is planned for
    for name in ("landing_reached", "fuel_reserve", "plan_verified"):
        assert _check(result, name).passed, _check(result, name)
    assert result.path[0].startswith("IW") and result.path[-1] == "LW1"


def test_every_logged_message_fits_its_schema_and_the_net_ends(leak):
    _, result = leak
    messages = _log(result)
    for topic, data in messages:
        validate(topic, DEFAULT_TOPICS[topic], data)
    marks = [d for t, d in messages if t == "/supervisor"]
    assert marks[0]["fired"] is None and marks[0]["phase"] == "INIT_PLANNING"
    assert marks[-1]["phase"] == "END"
    for m in marks:  # one token in each component of the net, at every change
        assert sum(m["marking"].values()) == 2
    planning = [p for m in marks for p, n in m["marking"].items() if n and p.startswith("REPLAN")]
    assert planning  # the alarm moved the planning component
    plans = [d for t, d in messages if t == "/plan"]
    assert [p["plan_index"] for p in plans] == list(range(len(plans))) and len(plans) >= 2
    assert any(d["name"] == "alarm" for t, d in messages if t == "/events")


def test_abort_falls_back_to_the_nearest_landing_waypoint(tmp_path):
    sc = _scenario(tmp_path, ABORT_AT_700_S)
    result = run_scenario(sc, seed=0, out_dir=tmp_path)
    (rec,) = result.replans
    assert rec["mode"] == "abort" and rec["fallback"]
    assert rec["new_path"] == [rec["start"]["node"], "LW1"]  # straight home, the objective left
    assert _check(result, "landing_reached").passed
    marks = [d for t, d in _log(result) if t == "/supervisor"]
    assert any(m["marking"]["FALLBACK"] for m in marks)
    assert marks[-1]["phase"] == "END"


def test_an_unflyable_replan_leaves_the_flight_as_it_was(tmp_path, monkeypatch, smoke_run):
    # guidance refuses every replan's flight plan: the plan in force goes on where it is, so
    # the flight is the one without the abort (it used to restart the plan's guidance)
    import bench.onboard.system as system
    from guidance.flight_plan import FlightPlanError

    def refuse(*args, **kwargs):
        raise FlightPlanError("refused by the test")

    monkeypatch.setattr(system, "flight_plan_of", refuse)
    sc = _scenario(tmp_path, ABORT_AT_700_S)
    result = run_scenario(sc, seed=0, out_dir=tmp_path)
    (rec,) = result.replans
    assert rec["status"].startswith("unflyable: refused by the test")
    assert not _check(result, "safe_plan_held").passed  # said, not hidden
    plain = smoke_run.result
    assert result.path == plain["path"]
    assert result.duration_flown_s == plain["duration_flown_s"]
    assert result.fuel_flown_kg == plain["fuel_flown_kg"]


def test_a_threat_fires_at_its_detection_range(tmp_path):
    # on the ENU1 -> ENO11 leg, 30 km ahead: detected at 20 km from its centre
    sc = _scenario(tmp_path, """
[[events]]
id = "POP_UP"
type = "threat"
detect_km = 20.0
lat_deg = 43.64
lon_deg = 1.90
radius_km = 3.0
kill_rate_per_h = 3.0
""")
    result = run_scenario(sc, seed=0, out_dir=tmp_path)
    (event,) = [e for e in result.events if e["type"] == "threat"]
    states = [d for t, d in _log(result) if t == "/state"]
    at = min(states, key=lambda d: abs(d["time_s"] - event["time_s"]))
    frame = origin_frame(sc)
    e, n, _ = frame.to_enu(at["lat_deg"], at["lon_deg"], 0.0)
    ze, zn, _ = frame.to_enu(43.64, 1.90, 0.0)
    # the guidance tick (0.2 s) and the 10 Hz state bound how far past the range it can fire
    assert 20000.0 - 50.0 <= math.hypot(e - ze, n - zn) <= 20000.0
    (rec,) = result.replans
    assert rec["reason"] == "threat_far" and rec["mode"] == "best"
    assert _check(result, "danger_exposure").passed


def test_a_replanning_run_is_reproducible(leak, tmp_path):
    # same scenario and seed: the same messages, alarms and replans included (the planner's
    # wall time is kept out of the log for this reason)
    sc, first = leak
    second = run_scenario(sc, seed=3, out_dir=tmp_path)
    first_log, second_log = raw_messages(first.mcap), raw_messages(second.mcap)
    assert len(first_log) > 1000 and first_log == second_log
    assert [r["new_path"] for r in first.replans] == [r["new_path"] for r in second.replans]
