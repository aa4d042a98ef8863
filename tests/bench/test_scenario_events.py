"""The `[[events]]` timeline: every event type parses into plain data with SI units, and every
defect (trigger, reference, value) names the key path and the reason."""

import dataclasses
from pathlib import Path

import pytest

from aircraft.units import MPS_PER_KT
from bench.errors import ScenarioError
from bench.scenario import (
    AbortEvent,
    EngineStopEvent,
    EventKind,
    FuelLeakEvent,
    ObjectiveEvent,
    PowerLossEvent,
    ThreatEvent,
    TimeWindowEvent,
    Trigger,
    WindEvent,
    load_scenario,
)

SMOKE = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.toml"

EVENTS = """
[[events]]
id = "T1"
type = "threat"
detect_km = 20.0
lat_deg = 43.7
lon_deg = 2.0
radius_km = 5.0
kill_rate_per_h = 3.6

[[events]]
id = "O3"
type = "objective"
after = "EXO11"
profit = 1000.0
window_s = [0.0, 7200.0]
entry = [{ id = "ENO31", lat_deg = 43.8, lon_deg = 2.0, alt_m = 3000.0 }]
exit = [{ id = "EXO32", lat_deg = 43.9, lon_deg = 2.0, alt_m = 3000.0, in_station_range = true }]
reachable_from = ["W_EXO1"]
leads_to = ["W_EXU"]

[[events]]
id = "LATE"
type = "time_window"
after = "ENO31"
waypoint = "LW1"
window_s = [0.0, 5000.0]

[[events]]
id = "WX"
type = "wind"
at_s = 600.0
wind_from_deg = 270.0
wind_kt = 20.0

[[events]]
id = "LEAK"
type = "fuel_leak"
at_s = 900.0
delay_s = 30.0
rate_kg_h = 36.0
tank = 1

[[events]]
id = "PWR"
type = "power_loss"
after = "ENU1"
power_fraction = 0.5

[[events]]
id = "STOP"
type = "engine_stop"
at_s = 2000.0

[[events]]
id = "ABORT"
type = "abort"
at_s = 2100.0
"""


def _with(tmp_path, extra: str, old: str = "", new: str = ""):
    text = SMOKE.read_text()
    if old:
        assert old in text
        text = text.replace(old, new, 1)
    path = tmp_path / "events.toml"
    path.write_text(text + extra)
    return path


def test_every_event_type_parses_with_si_units(tmp_path):
    sc = load_scenario(_with(tmp_path, EVENTS))
    by_id = {e.id: e for e in sc.events}
    assert [e.type for e in sc.events] == ["threat", "objective", "time_window", "wind",
                                          "fuel_leak", "power_loss", "engine_stop", "abort"]
    t1 = by_id["T1"]
    assert t1.trigger.detect_m == 20000.0 and t1.radius_m == 5000.0
    assert t1.kill_rate_per_s == pytest.approx(1e-3)
    o3 = by_id["O3"]
    assert o3.trigger.after == "EXO11" and [w.id for w in o3.entry] == ["ENO31"]
    assert o3.exit[0].in_station_range and o3.window_s == (0.0, 7200.0)
    assert by_id["LATE"].trigger.after == "ENO31"  # a waypoint that an earlier event adds
    assert by_id["WX"].wind_mps == pytest.approx(20 * 1852 / 3600)
    assert by_id["WX"].forecast is True  # the default: weather data the planner gets
    quiet = load_scenario(_with(tmp_path, EVENTS.replace("wind_kt = 20.0",
                                                         "wind_kt = 20.0\nforecast = false")))
    assert next(e for e in quiet.events if e.id == "WX").forecast is False
    leak = by_id["LEAK"]
    assert leak.rate_kg_s == pytest.approx(0.01) and leak.tank == 1
    assert leak.trigger.at_s == 900.0 and leak.trigger.delay_s == 30.0 and leak.is_failure
    assert by_id["PWR"].power_fraction == 0.5 and not by_id["ABORT"].is_failure


def test_no_events_is_an_empty_timeline():
    assert load_scenario(SMOKE).events == ()


@pytest.mark.parametrize(
    ("old", "new", "key", "reason"),
    [
        ('type = "threat"', 'type = "meteor"', "events[0].type", "not one of"),
        ("detect_km = 20.0", "", "events[0]", "needs exactly one trigger"),
        ("detect_km = 20.0", "detect_km = 20.0\nat_s = 5.0", "events[0]",
         "needs exactly one trigger of at_s, after, detect_km (got at_s, detect_km)"),
        ('after = "EXO11"', 'after = "NOWHERE"', "events[1].after", "'NOWHERE' names no waypoint"),
        ('reachable_from = ["W_EXO1"]', 'reachable_from = ["W_MOON"]', "events[1].reachable_from",
         "'W_MOON' names no subset"),
        ('id = "ENO31"', 'id = "ENU1"', "events[1]", "waypoint id 'ENU1' already exists"),
        ('waypoint = "LW1"', 'waypoint = "LW9"', "events[2].waypoint", "names no waypoint"),
        ("window_s = [0.0, 5000.0]", "window_s = [5000.0, 10.0]", "events[2].window_s",
         "closes"),
        ("wind_kt = 20.0", "wind_kt = 80.0", "events[3].wind_kt", "outside 0..60 kt"),
        ("wind_kt = 20.0", 'wind_kt = 20.0\nforecast = "no"', "events[3].forecast",
         "expected"),
        ("rate_kg_h = 36.0", "rate_kg_h = -1.0", "events[4].rate_kg_h", "must be positive"),
        ("tank = 1", "tank = 2", "events[4].tank", "tank is 0 or 1"),
        ("power_fraction = 0.5", "power_fraction = 1.5", "events[5].power_fraction",
         "strictly between 0 and 1"),
        ('id = "ABORT"', 'id = "STOP"', "events[7].id", "duplicate event id 'STOP'"),
        ('id = "ABORT"\ntype = "abort"', 'id = "ABORT"\ntype = "abort"\ndetect_km = 3.0',
         "events[7]", "needs exactly one trigger"),
        ('type = "engine_stop"', 'type = "engine_stop"\ncolour = 1', "events[6].colour",
         "unknown key"),
        ("{ id = \"ENO31\", lat_deg = 43.8,", "{ id = \"ENO31\", lat_deg = 143.8,",
         "events[1].entry[0].lat_deg", "latitude outside"),
    ],
)
def test_event_defects_name_key_and_reason(tmp_path, old, new, key, reason):
    events = EVENTS
    assert old in events
    path = _with(tmp_path, events.replace(old, new, 1))
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert info.value.key == key
    assert reason in info.value.reason


def test_detection_range_only_for_threats(tmp_path):
    bad = EVENTS.replace('id = "WX"\ntype = "wind"\nat_s = 600.0',
                         'id = "WX"\ntype = "wind"\ndetect_km = 6.0')
    with pytest.raises(ScenarioError) as info:
        load_scenario(_with(tmp_path, bad))
    assert info.value.key == "events[3].detect_km"


def test_expectations_are_checked(tmp_path):
    path = _with(tmp_path, "\n[checks]\nreplans_min = 2\nreplans_max = 1\n")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert info.value.key == "checks.replans_max"


def test_one_class_per_type_and_log_dicts_unchanged(tmp_path):
    # the dicts written into run logs under `events`: literal, as before the per-type classes
    sc = load_scenario(_with(tmp_path, EVENTS))
    by_id = {e.id: e for e in sc.events}
    expected_classes = {"T1": ThreatEvent, "O3": ObjectiveEvent, "LATE": TimeWindowEvent,
                        "WX": WindEvent, "LEAK": FuelLeakEvent, "PWR": PowerLossEvent,
                        "STOP": EngineStopEvent, "ABORT": AbortEvent}
    assert {k: type(v) for k, v in by_id.items()} == expected_classes
    assert [e.as_dict() for e in sc.events] == [
        {"id": "T1", "type": "threat", "trigger": "within 20.0 km", "lat_deg": 43.7,
         "lon_deg": 2.0, "radius_m": 5000.0, "kill_rate_per_s": 3.6 / 3600.0},
        {"id": "O3", "type": "objective", "trigger": "after EXO11", "profit": 1000.0,
         "entry": ["ENO31"], "exit": ["EXO32"], "window_s": [0.0, 7200.0]},
        {"id": "LATE", "type": "time_window", "trigger": "after ENO31",
         "window_s": [0.0, 5000.0], "waypoint": "LW1"},
        {"id": "WX", "type": "wind", "trigger": "at 600 s", "wind_from_deg": 270.0,
         "wind_mps": 20.0 * MPS_PER_KT},
        {"id": "LEAK", "type": "fuel_leak", "trigger": "at 900 s + 30 s",
         "rate_kg_s": 36.0 / 3600.0, "tank": 1},
        {"id": "PWR", "type": "power_loss", "trigger": "after ENU1", "power_fraction": 0.5},
        {"id": "STOP", "type": "engine_stop", "trigger": "at 2000 s"},
        {"id": "ABORT", "type": "abort", "trigger": "at 2100 s"},
    ]
    # key order is part of the dict as logged
    assert list(by_id["LATE"].as_dict()) == ["id", "type", "trigger", "window_s", "waypoint"]


def test_objective_without_window_logs_no_window(tmp_path):
    sc = load_scenario(_with(tmp_path, EVENTS.replace("window_s = [0.0, 7200.0]\n", "")))
    assert sc.events[1].as_dict() == {"id": "O3", "type": "objective", "trigger": "after EXO11",
                                      "profit": 1000.0, "entry": ["ENO31"], "exit": ["EXO32"]}


def test_kind_type_and_failure_flags():
    trigger = Trigger(at_s=1.0)
    assert [k.value for k in EventKind] == ["threat", "objective", "time_window", "wind",
                                            "abort", "fuel_leak", "power_loss", "engine_stop"]
    stop, abort = EngineStopEvent("S", trigger), AbortEvent("A", trigger)
    assert stop.type == "engine_stop" and stop.kind is EventKind.ENGINE_STOP and stop.is_failure
    assert abort.type == "abort" and not abort.is_failure
    assert FuelLeakEvent("L", trigger, 0.01, 0).is_failure
    assert PowerLossEvent("P", trigger, 0.5).is_failure
    assert not WindEvent("W", trigger, 270.0, 10.0).is_failure
    with pytest.raises(dataclasses.FrozenInstanceError):
        stop.id = "X"  # type: ignore[misc]
    with pytest.raises(AttributeError):
        stop.type = "abort"  # type: ignore[misc]
    assert not hasattr(stop, "lat_deg") and not hasattr(abort, "tank")


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [  # a field of another type is an unknown key of this one
        ("power_fraction = 0.5", "power_fraction = 0.5\ntank = 1", "events[5].tank"),
        ("tank = 1", "tank = 1\nradius_km = 3.0", "events[4].radius_km"),
        ('type = "engine_stop"', 'type = "engine_stop"\nrate_kg_h = 2.0', "events[6].rate_kg_h"),
        ('type = "abort"', 'type = "abort"\nwind_kt = 5.0', "events[7].wind_kt"),
        ("wind_kt = 20.0", "wind_kt = 20.0\nprofit = 5.0", "events[3].profit"),
        ('waypoint = "LW1"', 'waypoint = "LW1"\nlat_deg = 43.0', "events[2].lat_deg"),
        ("kill_rate_per_h = 3.6", "kill_rate_per_h = 3.6\nwindow_s = [0.0, 10.0]",
         "events[0].window_s"),
    ],
)
def test_a_field_of_another_type_is_rejected(tmp_path, old, new, key):
    assert old in EVENTS
    with pytest.raises(ScenarioError) as info:
        load_scenario(_with(tmp_path, EVENTS.replace(old, new, 1)))
    assert (info.value.key, info.value.reason) == (key, "unknown key")
