"""Ranges for the Monte Carlo: an event's `at_s` / `delay_s` and a wind (of `[environment]` or a
wind event) may be `[min, max]`; `realise(sc, seed)` draws each uniformly from its own stream
(seed, stable hash of the key), and a scenario with ranges never reaches the planner undrawn."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from aircraft.performance import PerformanceTable
from aircraft.units import MPS_PER_KT
from bench.errors import ScenarioError
from bench.scenario import load_scenario
from bench.scenario.draw import realise, stream_key, unrealised
from bench.scenario.mission import build_mission
from bench.scenario.ranges import Uniform

ROOT = Path(__file__).resolve().parents[2] / "scenarios"
RANGES = """
[environment]
wind_kt = [5.0, 15.0]
wind_from_deg = [250.0, 290.0]

[[events]]
id = "LEAK"
type = "fuel_leak"
at_s = [600.0, 900.0]
delay_s = [0.0, 30.0]
rate_kg_h = 3.0

[[events]]
id = "WX"
type = "wind"
after = "ENO11"
wind_kt = [10.0, 20.0]
wind_from_deg = 180.0
"""
BOUNDS = {"environment.wind_kt": (5.0, 15.0), "environment.wind_from_deg": (250.0, 290.0),
          "events.LEAK.at_s": (600.0, 900.0), "events.LEAK.delay_s": (0.0, 30.0),
          "events.WX.wind_kt": (10.0, 20.0)}


def _load(tmp_path: Path, body: str = RANGES):
    p = tmp_path / "s.toml"
    p.write_text(f'extends = "{ROOT / "smoke.toml"}"\nname = "x"\n{body}')
    return load_scenario(p)


def test_the_spec_keeps_the_ranges(tmp_path):
    sc = _load(tmp_path)
    assert sc.wind_mps == Uniform("environment.wind_kt", 5 * MPS_PER_KT, 15 * MPS_PER_KT,
                                  1 / MPS_PER_KT)
    assert sc.events[0].trigger.at_s == Uniform("events.LEAK.at_s", 600.0, 900.0)
    assert sc.events[1].wind_from_deg == 180.0  # a number stays a number
    assert {u.key for u in unrealised(sc)} == set(BOUNDS)
    assert sc.events[0].trigger.describe() == "at 600-900 s + 0-30 s"


def test_same_seed_same_draw_inside_the_ranges(tmp_path):
    sc = _load(tmp_path)
    a, b = realise(sc, 7), realise(sc, 7)
    assert a == b and unrealised(a) == []
    drawn = dict(a.drawn)
    assert set(drawn) == set(BOUNDS)
    for key, (lo, hi) in BOUNDS.items():
        assert lo <= drawn[key] <= hi
    # the drawn values are the ones the spec now holds, in SI
    assert a.wind_mps == pytest.approx(drawn["environment.wind_kt"] * MPS_PER_KT)
    assert a.wind_from_deg == drawn["environment.wind_from_deg"]
    assert a.events[0].trigger.at_s == drawn["events.LEAK.at_s"]
    assert a.events[0].trigger.delay_s == drawn["events.LEAK.delay_s"]
    assert a.events[1].wind_mps == pytest.approx(drawn["events.WX.wind_kt"] * MPS_PER_KT)


def test_the_draw_is_numpys_default_rng_of_seed_and_key(tmp_path):
    # the reference, written out: default_rng([seed, sha256(key)[:8] little-endian])
    import hashlib
    key = "events.LEAK.at_s"
    assert stream_key(key) == int.from_bytes(hashlib.sha256(key.encode()).digest()[:8], "little")
    u = np.random.default_rng([3, stream_key(key)]).random()
    assert dict(realise(_load(tmp_path), 3).drawn)[key] == pytest.approx(600.0 + 300.0 * u)


def test_different_seeds_draw_differently(tmp_path):
    sc = _load(tmp_path)
    draws = [dict(realise(sc, s).drawn) for s in range(20)]
    for key in BOUNDS:
        assert len({d[key] for d in draws}) == 20


def test_another_range_does_not_change_a_keys_draw(tmp_path):
    full = dict(realise(_load(tmp_path), 5).drawn)
    only_leak = RANGES.replace("wind_kt = [5.0, 15.0]", "wind_kt = 5.0").replace(
        "wind_kt = [10.0, 20.0]", "wind_kt = 10.0")
    fewer = dict(realise(_load(tmp_path, only_leak), 5).drawn)
    assert "environment.wind_kt" not in fewer
    assert fewer["events.LEAK.at_s"] == full["events.LEAK.at_s"]


def test_no_ranges_is_the_identity(tmp_path):
    sc = load_scenario(ROOT / "smoke.toml")
    assert realise(sc, 4) is sc and sc.drawn == ()


@pytest.mark.parametrize(("old", "new", "key", "why"), [
    ("at_s = [600.0, 900.0]", "at_s = [900.0, 600.0]", "events[0].at_s",
     "[900, 600]: the range's max is below its min"),
    ("wind_kt = [5.0, 15.0]", "wind_kt = [15.0, 5.0]", "environment.wind_kt", "max is below"),
    ("wind_kt = [10.0, 20.0]", "wind_kt = [20.0, 10.0]", "events[1].wind_kt", "max is below"),
    ("delay_s = [0.0, 30.0]", "delay_s = [-1.0, 30.0]", "events[0].delay_s[0]", "must be >= 0"),
    ("wind_kt = [5.0, 15.0]", "wind_kt = [5.0, 65.0]", "environment.wind_kt[1]", "0..60 kt"),
    ("at_s = [600.0, 900.0]", "at_s = [600.0]", "events[0].at_s", "a range [min, max]"),
    ("at_s = [600.0, 900.0]", 'at_s = [600.0, "x"]', "events[0].at_s", "a range [min, max]"),
])
def test_a_bad_range_names_the_key(tmp_path, old, new, key, why):
    with pytest.raises(ScenarioError) as info:
        _load(tmp_path, RANGES.replace(old, new, 1))
    assert info.value.key == key and why in info.value.reason


def test_an_undrawn_scenario_never_reaches_the_planner(tmp_path):
    sc = _load(tmp_path)
    table = PerformanceTable(payload_kg=sc.payload_kg)
    with pytest.raises(ScenarioError, match=r"environment\.wind_from_deg: a range"):
        build_mission(sc, table)
    build_mission(realise(sc, 0), table)  # drawn: plans


def test_run_scenario_flies_the_drawn_values(tmp_path, monkeypatch):
    # bench run draws right after resolving the seed: the scenario the planner gets is drawn,
    # with the scenario's own seed when the command line gives none
    import bench.run as run

    class Seen(Exception):
        pass

    got = {}

    def build(sc, perf, table):
        got["sc"] = sc
        raise Seen

    monkeypatch.setattr(run, "planning_start", build)
    sc = dataclasses.replace(_load(tmp_path), seed=9)
    with pytest.raises(Seen):
        run.run_scenario(sc, out_dir=tmp_path)
    assert got["sc"] == realise(sc, 9) and unrealised(got["sc"]) == []
    assert run.RunResult("x", 9, drawn=dict(got["sc"].drawn)).as_dict()["drawn"] == dict(
        realise(sc, 9).drawn)
    assert run.RunResult("x", 0).as_dict()["drawn"] == {}


def test_the_log_keeps_what_the_seed_drew(tmp_path, monkeypatch):
    # the draw is in the log's metadata (`drawn`: key -> JSON number), so that a log says which
    # wind and event times its flight had without the command line that made it
    import json

    import bench.run as run

    class Seen(Exception):
        pass

    got = {}

    def writer(path, **kwargs):
        got.update(kwargs["metadata"])
        raise Seen

    monkeypatch.setattr(run, "RunLogWriter", writer)
    sc = _load(tmp_path)
    with pytest.raises(Seen):
        run.run_scenario(sc, seed=4, out_dir=tmp_path)
    drawn = dict(realise(sc, 4).drawn)
    assert drawn and {k: json.loads(v) for k, v in got["drawn"].items()} == drawn
